"""A forced friction oscillator: the frequency-response curve of the paper's block on the belt
(LuGre friction) under a harmonic force F0 cos(eta t), by collocation with the forcing's period.

The built-in belt with forcing=harmonic (docs/models.md "Forcing") at vb = 0.1 m/s, where the
Stribeck slope has vanished and the sliding equilibrium is stable (viscous damping sigma2 = 0.4
N s/m: a damping ratio 0.02 about the natural frequency sqrt(k/m) = 10 rad/s), F0 = 0.02 N. The
response is simulated at eta = 5 rad/s to its period-one response on the stroboscopic map, then
continued in eta to 15 rad/s (docs/periodic.md "Forced responses"). Exit status 1 unless the
curve reaches its end, its peak is the linear resonance (eta within 1 % of 10 rad/s, amplitude
within 5 % of F0 / (sigma2 eta) = 5 mm: the friction acts as the viscous term there), every
response is stable, and each has three multipliers, one per state x, y, z (the forcing fixes
the phase: no trivial one).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/forced_response.py [--plot frc.png]
"""
import argparse
import sys

import stickslip as ss


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", help="draw amplitude against eta into this image file")
    args = parser.parse_args()

    model = ss.Model("belt", forcing="harmonic")
    p = model.parameters(vb=0.1, F0=0.02, eta=5.0)
    b = ss.cycles(p, "eta", from_simulation=True, to=15.0, ntst=60, t_end=300.0)
    print(b)
    peak = max(range(len(b)), key=lambda i: b.amplitude[i])
    eta_peak, amp_peak = b.param[peak], b.amplitude[peak]
    print(f"peak: eta = {eta_peak:.6g} rad/s, amplitude = {amp_peak:.6g} m "
          f"(linear: 10 rad/s, F0 / (sigma2 eta) = {0.02 / (0.4 * 10):.6g} m)")
    ok = (b.status == "reached_end" and abs(eta_peak - 10) < 0.1
          and abs(amp_peak - 0.005) < 0.05 * 0.005 and all(b.stable)
          and b.multipliers.shape[1] == 3)
    print("frequency response:", "ok" if ok else "WRONG")

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.plot(b.param, [1e3 * a for a in b.amplitude], "-", color="C0")
        ax.set_xlabel("forcing frequency eta [rad/s]")
        ax.set_ylabel("amplitude of x [mm]")
        ax.set_title("forced belt block (LuGre), F0 = 0.02 N")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=100)
        print("wrote", args.plot)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
