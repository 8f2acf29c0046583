"""A cycle branch: the periodic orbits born at the Hopf point S2 (paper Sec. 4.2), by orthogonal
collocation with Floquet multipliers.

From the Hopf point in sigma2 near 86.76 (vb = 1.75e-3 m/s) a short way, to sigma2 = 86.85 (before
the fold of cycles near 86.905). Exit status 1 unless the branch reaches its end, its first period
is 2 pi / omega of the Hopf point (Hopf theorem) and the small cycles are stable exactly when the
first Lyapunov coefficient l1 < 0 (supercritical).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cycle_branch.py [--plot branch.png]
"""
import argparse
import math
import sys

import stickslip as ss


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="draw amplitude against sigma2 into this image file")
    args = parser.parse_args()

    b = ss.cycles(ss.Parameters(), "sigma2", from_hopf=86.76, to=86.85, ntst=40,
                  ds=1e-3)  # small first step: see examples/cpp/cycle_branch.cpp
    h = b.hopf
    print(b)
    print(h)
    print(f"{'sigma2':<16} {'period [s]':<14} {'amplitude [m]':<14} {'min v_r [m/s]':<14} stable")
    for mu, t, a, v, s in zip(b.param, b.period, b.amplitude, b.min_vr, b.stable):
        print(f"{mu:<16.10g} {t:<14.8g} {a:<14.6g} {v:<14.6g} {'yes' if s else 'no'}")
    ok = b.status == "reached_end" and len(b) >= 3
    if ok:
        t_hopf = 2 * math.pi / h.omega
        period_ok = abs(b.period[0] - t_hopf) < 1e-2 * t_hopf
        stability_ok = bool(b.stable[1]) == (h.first_lyapunov < 0)
        print("first period = 2 pi / omega:", "ok" if period_ok else "WRONG")
        print(f"small cycles {'stable' if b.stable[1] else 'unstable'}, l1 = {h.first_lyapunov:.6g} "
              f"({h.criticality}):", "ok" if stability_ok else "WRONG")
        ok = period_ok and stability_ok

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 4))
        # The same drawing as reproduce's bifurcation diagram (stickslip.plot): equilibrium solid
        # where stable, dashed where not; cycles likewise.
        ss.plot.bifurcation_diagram(ax, hopf=h.value, param_range=(h.value - 0.02, 86.85),
                                    branches=[(b.param, b.amplitude, b.stable)],
                                    title="cycles from S2")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print("wrote", args.plot)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
