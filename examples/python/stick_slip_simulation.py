"""A stick-slip simulation (paper Fig. 7, point S3).

At vb = 1.75e-3 m/s and sigma2 = 50 N s/m (S3, left of the Hopf point S2 = 86.76) the sliding
equilibrium is unstable and the paper's trajectory from (x0, y0, z0) = (0.01 m, vb, 1.1e-5 m)
settles on a stick-slip cycle. Exit status 1 unless it ends on a cycle that sticks (min v_r ~ 0).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/stick_slip_simulation.py [--plot sim.png]
"""
import argparse
import sys

import stickslip as ss


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="draw x(t) and the phase portrait into this image file")
    args = parser.parse_args()

    s3 = ss.Parameters(sigma2=50)
    r = ss.simulate(s3, t_end=200, stop_when_converged=True)  # the paper's initial state
    print(r)
    print("initial state", r.initial_state, "final state", r.final_state)
    print("stats", r.stats)
    ok = r.attractor == "cycle"
    if ok:
        c = r.cycle
        print(c)
        # Sticking: v_r = vb - y comes down to ~0 for part of the period.
        ok = abs(c.min_vr) < 5e-2 * s3.vb and c.stick_fraction > 0
    print("stick-slip cycle:", "ok" if ok else "WRONG")

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.5))
        a1.plot(r.t, r.x, lw=0.8)
        a1.set(xlabel="t [s]", ylabel="x [m]", title="S3: sigma2 = 50")
        # The same drawing as reproduce's Fig. 7 (stickslip.plot), from the result's arrays.
        xe = ss.analyze(s3).equilibrium[0]
        ss.plot.phase_portrait(a2, r.x - xe, r.y, t=r.t, v_belt=s3.vb, tail=5,
                               title="phase portrait")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print("wrote", args.plot)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
