"""Hopf points of the sliding equilibrium against the belt speed (paper Fig. 4, Sec. 4.2).

For belt speeds vb = vs .. 3 vs, every Hopf point in sigma2 on [0, 200] N s/m; then the paper's
point S2 (vb = 1.75e-3 m/s, sigma2 = 86.76) with its first Lyapunov coefficient l1 and
criticality. The paper calls S2 supercritical; l1 > 0 (subcritical) is what this project finds with
three independent methods (README). Exit status 1 if S2 or its criticality is not reproduced.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/hopf_points.py [--plot hopf.png]
"""
import argparse
import sys

import numpy as np

import stickslip as ss


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="draw sigma2_H(vb) into this image file (matplotlib)")
    args = parser.parse_args()

    base = ss.Parameters()  # paper Table 1
    speeds = base.vs * np.linspace(1.0, 3.0, 21)
    curve = []
    print(f"{'vb [m/s]':<12} {'sigma2 [N s/m]':<20} {'omega [rad/s]':<14} dDelta_2/dsigma2")
    for vb in speeds:
        scan = ss.hopf_points(base.replace(vb=vb), "sigma2", 0, 200, n=2001)
        for h in scan.points:
            print(f"{vb:<12.6g} {h.value:<20.15g} {h.omega:<14.8g} {h.transversality:.6g}")
            curve.append((h.value, vb))

    s2 = ss.hopf_points(base.replace(vb=1.75e-3), "sigma2", 0, 200)
    print(s2)
    ok = len(s2) == 1 and abs(s2.values[0] - 86.76) < 5e-3
    print("paper S2: sigma2 = 86.76:", "ok" if ok else "WRONG")
    if ok:
        h = s2.points[0]
        crit_ok = h.first_lyapunov > 0 and h.criticality == "subcritical"
        print(f"S2: first Lyapunov coefficient l1 = {h.first_lyapunov:.6g}, {h.criticality} "
              "(expected subcritical, l1 > 0):", "ok" if crit_ok else "WRONG")
        ok = crit_ok

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        c = np.array(curve)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.plot(c[:, 0], c[:, 1], "o-", ms=3, label="Hopf points (Liu)")
        ax.plot([s2.values[0]], [1.75e-3], "k*", ms=10, label="S2")
        ax.set(xlabel="sigma2 [N s/m]", ylabel="vb [m/s]", title="Hopf boundary (paper Fig. 4)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print("wrote", args.plot)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
