"""stickslip.basin against the plain Python loop (stickslip.simulate once per initial state, its
defaults: the whole t_end, every step kept) on the same 64 initial states near S2 (sigma2 =
86.85), one thread each; the labels must agree. Usage: PYTHONPATH=build/python /usr/bin/python3
bench/basin_vs_python_loop.py (bench/README.md, "Basin stability")."""
import time

import numpy as np

import stickslip as ss

p = ss.Parameters().replace(sigma2=86.85)
xe = ss.analyze(p).equilibrium[0]
box = {"x": (xe - 6e-5, xe + 6e-5), "y": (-3e-4, 3e-4)}
best_b = best_l = 1e9
for _ in range(3):
    t0 = time.perf_counter()
    b = ss.basin(p, samples=64, seed=11, box=box, t_end=300, chunk=8, threads=1)
    best_b = min(best_b, time.perf_counter() - t0)
    t0 = time.perf_counter()
    kinds = []
    for w in b["initial_states"]:
        s = ss.simulate(p, initial=dict(zip(("x", "y", "z"), w)), t_end=300)
        kinds.append(s.attractor)
    best_l = min(best_l, time.perf_counter() - t0)
loop_cycles = sum(1 for k in kinds if k == "cycle")
basin_cycles = int(np.sum(b["kind"][0] == 1))
print(f"basin {best_b * 1e3:.1f} ms, Python loop {best_l * 1e3:.1f} ms, ratio {best_b / best_l:.3f}; "
      f"cycles: basin {basin_cycles}, loop {loop_cycles}")
assert loop_cycles == basin_cycles
