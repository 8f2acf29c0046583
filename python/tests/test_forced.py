"""Forced oscillators: the frequency-response curve of the forced Duffing oscillator
(configs/models/duffing_forced.toml) from `stickslip cycles --from-simulation`, its two folds (the
jump frequencies) against an independent harmonic balance written here in numpy (15 harmonics,
alternating frequency-time with 128 samples, the fold as the extended system R = 0, J v = 0,
l.v = 1 solved by Newton with its analytic Jacobian; Krack & Gross, Harmonic Balance for
Nonlinear Vibration Problems, Springer 2019, ch. 2 and 4), started from the one-term harmonic
balance's estimate (Nayfeh & Mook, Nonlinear Oscillations, Sec. 4.1.4)."""
import os

import numpy as np

from conftest import cli_json, cli_error

DUFFING = os.path.join(os.environ.get("STICKSLIP_SOURCE_DIR", "../.."), "configs", "models",
                       "duffing_forced.toml")


def harmonic_balance_folds(c, k, beta, force, harmonics=15, samples=128, offset=0.0, vmax=False):
    """The folds (eta, amplitude) of x'' + c x' + k x + beta x^3 = offset + F cos(eta t), period
    one; with vmax, (eta, amplitude, the largest velocity dx/dt over the period)."""
    th = 2 * np.pi * np.arange(samples) / samples
    h = np.arange(1, harmonics + 1)
    n = 2 * harmonics + 1
    # Coefficients X = (a0, a_1..a_H, b_1..b_H): samples E X, coefficients of samples P g.
    E = np.hstack([np.ones((samples, 1)), np.cos(np.outer(th, h)), np.sin(np.outer(th, h))])
    P = np.vstack([np.ones((1, samples)) / samples, 2 * np.cos(np.outer(h, th)) / samples,
                   2 * np.sin(np.outer(h, th)) / samples])

    def linear(eta, derivative=False):
        M = np.zeros((n, n))
        if not derivative:
            M[0, 0] = k
        for i, hh in enumerate(h):
            a, b = 1 + i, 1 + harmonics + i
            if derivative:
                M[a, a] = M[b, b] = -2 * hh * hh * eta
                M[a, b], M[b, a] = c * hh, -c * hh
            else:
                M[a, a] = M[b, b] = k - hh * hh * eta * eta
                M[a, b], M[b, a] = c * hh * eta, -c * hh * eta
        return M

    f = np.zeros(n)
    f[0], f[1] = offset, force

    def residual(X, eta):
        return linear(eta) @ X + P @ (beta * (E @ X) ** 3) - f

    def jacobian(X, eta):
        return linear(eta) + P @ (3 * beta * (E @ X)[:, None] ** 2 * E)

    # One-term estimates: (q - u)^2 + c^2 u = F^2 / A^2, q = k + 3 beta A^2 / 4, u = eta^2; the
    # upper fold near the tip (the largest eta of the resonant root), the lower one at the
    # smallest eta of the other root below the tip.
    A = np.linspace(0.05, 20, 200000)
    q = k + 0.75 * beta * A * A
    disc = (2 * q - c * c) ** 2 - 4 * (q * q - force * force / (A * A))
    ok = disc >= 0
    root = np.sqrt(np.where(ok, disc, 0))
    up, um = (2 * q - c * c + root) / 2, (2 * q - c * c - root) / 2
    iu = np.argmax(np.where(ok & (um > 0), np.sqrt(np.abs(um)), -1))
    below = ok & (A < 0.9 * A[ok].max()) & (A > 0.2)
    il = np.argmin(np.where(below, np.sqrt(np.abs(up)), np.inf))
    folds = []
    for a_est, eta in [(A[iu], np.sqrt(um[iu])), (A[il], np.sqrt(up[il]))]:
        phase = np.arctan2(c * eta, k + 0.75 * beta * a_est ** 2 - eta ** 2)
        X = np.zeros(n)
        X[1], X[1 + harmonics] = a_est * np.cos(phase), a_est * np.sin(phase)
        v = np.linalg.svd(jacobian(X, eta))[2][-1]
        l = v.copy()
        Z = np.concatenate([X, v, [eta]])
        for _ in range(50):
            X, v, eta = Z[:n], Z[n:2 * n], Z[-1]
            J = jacobian(X, eta)
            G = np.concatenate([residual(X, eta), J @ v, [l @ v - 1]])
            D = np.zeros((2 * n + 1, 2 * n + 1))
            D[:n, :n], D[:n, -1] = J, linear(eta, True) @ X
            D[n:2 * n, :n] = P @ (6 * beta * ((E @ X) * (E @ v))[:, None] * E)
            D[n:2 * n, n:2 * n], D[n:2 * n, -1] = J, linear(eta, True) @ v
            D[-1, n:2 * n] = l
            dz = np.linalg.solve(D, G)
            Z -= dz
            if np.abs(dz).max() < 1e-14:
                break
        X, eta = Z[:n], Z[-1]
        assert np.abs(residual(X, eta)).max() < 1e-12
        t = np.linspace(0, 2 * np.pi, 400001)
        x = X[0] + np.cos(np.outer(t, h)) @ X[1:harmonics + 1] + np.sin(np.outer(t, h)) @ X[harmonics + 1:]
        if not vmax:
            folds.append((eta, 0.5 * (x.max() - x.min())))
            continue
        # dx/dt = eta dx/dtheta at theta = eta t: its maximum on the grid, polished by Newton on
        # d^2x/dtheta^2 = 0 (the series' derivatives).
        a, b = X[1:harmonics + 1], X[harmonics + 1:]
        d1 = lambda th: (-np.sin(h * th) * h) @ a + (np.cos(h * th) * h) @ b
        d2 = lambda th: (-np.cos(h * th) * h * h) @ a + (-np.sin(h * th) * h * h) @ b
        d3 = lambda th: (np.sin(h * th) * h ** 3) @ a + (-np.cos(h * th) * h ** 3) @ b
        th = t[np.argmax((-np.sin(np.outer(t, h)) * h) @ a + (np.cos(np.outer(t, h)) * h) @ b)]
        for _ in range(20):
            th -= d2(th) / d3(th)
        folds.append((eta, 0.5 * (x.max() - x.min()), eta * d1(th)))
    return sorted(folds)


def test_the_duffing_folds_are_the_harmonic_balance_folds(tmp_path):
    hb = harmonic_balance_folds(0.1, 1.0, 0.1, 0.5)
    r = cli_json("cycles", "--model", DUFFING, "--param", "eta", "--from-simulation", "--to", "2.5",
                 "--out", str(tmp_path))
    assert r["status"] == "reached_end"
    folds = sorted((s["value"], s["amplitude"]) for s in r["special_points"] if s["type"] == "fold")
    assert len(folds) == 2
    for (eta, amp), (eta_hb, amp_hb) in zip(folds, hb):
        assert abs(eta - eta_hb) < 1e-11 * eta_hb  # measured: 5e-14 (upper), 2e-14 (lower)
        # The series' amplitude on a grid of 4e5 points over the period: 1e-10 resolution.
        assert abs(amp - amp_hb) < 1e-9 * amp_hb
    # Along the branch (from eta = 0.5 up the resonant branch, back along the middle one, on along
    # the lower one): stable before the upper fold and after the lower one, unstable between.
    with open(tmp_path / "cycles.csv") as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(tmp_path / "cycles.csv", delimiter=",", skiprows=1)
    eta, stable = table[:, 0], table[:, header.index("stable")]
    turns = np.nonzero(np.diff(np.sign(np.diff(eta))))[0] + 1  # where eta turns back
    assert len(turns) == 2
    i1, i2 = int(turns[0]), int(turns[1])
    assert abs(eta[i1] - folds[1][0]) < 0.05 and abs(eta[i2] - folds[0][0]) < 0.05
    assert stable[:i1].all() and stable[i2 + 1:].all()
    assert not stable[i1 + 1:i2].any()
    # No trivial multiplier for a forced response: two per point (the time adds none).
    assert "multiplier2_abs" in header and "multiplier3_abs" not in header


def test_the_duffing_fold_curve_is_the_harmonic_balance_folds_at_other_forcings(tmp_path):
    # The lower fold (the jump up) continued in the forcing amplitude F from the seed at F = 0.5 to
    # both edges of the window: at the marked F it is the harmonic balance's lower fold there.
    r = cli_json("cycle-curve", "--model", DUFFING, "--type", "fold", "--x", "eta", "--y", "F",
                 "--seed-x", "1.2", "--seed-y", "0.5", "--x-range", "0.5:2.5", "--y-range", "0.3:0.7",
                 "--y-mark", "0.35", "--y-mark", "0.4", "--y-mark", "0.6", "--out", str(tmp_path))
    curve = r["curves"][0]
    assert curve["end"] == "edge/edge"
    assert not curve["special_points"]  # no cusp between F = 0.3 and 0.7, and no contact
    for F in (0.35, 0.4, 0.6):
        at = [p for p in curve["points"] if p["y"] == F]
        assert len(at) == 1, (F, [p["y"] for p in curve["points"]])
        eta_hb, amp_hb = harmonic_balance_folds(0.1, 1.0, 0.1, F)[0]  # the lower fold
        assert abs(at[0]["x"] - eta_hb) < 1e-9 * eta_hb, (F, at[0]["x"], eta_hb)
        assert abs(at[0]["amplitude"] - amp_hb) < 1e-8 * amp_hb, (F, at[0]["amplitude"], amp_hb)


# The forced Duffing oscillator on a belt moving at vb, with viscous friction c (vb - v): the
# Duffing equation with the static force c vb, and a contact v_r = vb - v. Along the lower fold
# curve in F the fold's cycle grows until its largest velocity reaches vb: there the fold curve
# meets the grazing curve (fold_grazing).
DUFFING_ON_A_BELT = """
[model]
name = "duffing_belt"
description = "the forced Duffing oscillator on a belt, viscous friction (dimensionless)"
states = ["x", "v"]

[model.parameters]
c = {value = 0.1, min = 0.0}
k = 1.0
beta = 0.1
F = 0.5
eta = {value = 0.5, min = 0.0, min_open = true}
vb = 1.7

[model.definitions]
vr = "vb - v"

[model.equations]
x = "v"
v = "F*cos(eta*t) + c*vr - k*x - beta*x^3"

[model.switching]
v_r = "vr"

[model.forcing]
period = "2*pi/eta"

[model.scales]
x = "1"
v = "1"
"""


def test_the_fold_curve_meets_the_grazing_curve_where_the_fold_cycle_reaches_the_belt_speed(tmp_path):
    model = tmp_path / "duffing_belt.toml"
    model.write_text(DUFFING_ON_A_BELT)
    r = cli_json("cycle-curve", "--model", str(model), "--type", "fold", "--x", "eta", "--y", "F",
                 "--seed-x", "1.2", "--seed-y", "0.5", "--x-range", "0.5:2.5", "--y-range", "0.3:0.7",
                 "--out", str(tmp_path / "out"))
    curve = r["curves"][0]
    assert curve["end"] == "edge/edge"
    points = [(p["y"], p["min_vr"]) for p in curve["points"]]
    special = curve["special_points"]
    assert [s["type"] for s in special] == ["fold_grazing"], special
    # The oracle: the harmonic balance's lower fold at F, with its largest velocity v_max(F);
    # the secant on v_max(F) = vb from F = 0.40, 0.41.
    c, vb = 0.1, 1.7
    def excess(F):
        return harmonic_balance_folds(c, 1.0, 0.1, F, offset=c * vb, vmax=True)[0][2] - vb
    f0, f1 = 0.40, 0.41
    g0, g1 = excess(f0), excess(f1)
    for _ in range(12):
        if g1 == g0:
            break
        f0, f1, g0 = f1, f1 - g1 * (f1 - f0) / (g1 - g0), g1
        g1 = excess(f1)
    assert abs(g1) < 1e-13
    eta_hb = harmonic_balance_folds(c, 1.0, 0.1, f1, offset=c * vb, vmax=True)[0][0]
    # measured: 1.4e-12 (F) and 1.6e-13 (eta) relative
    assert abs(special[0]["y"] - f1) < 1e-9 * f1, (special[0], f1)
    assert abs(special[0]["x"] - eta_hb) < 1e-9 * eta_hb, (special[0], eta_hb)
    # min v_r changes sign once along the curve, at the special point.
    ys = sorted(points)
    assert ys[0][1] > 0 and ys[-1][1] < 0
    assert all((y < special[0]["y"]) == (m > 0) for y, m in ys)


def test_basin_stability_between_the_folds_finds_the_two_stable_responses(tmp_path):
    # At eta = 1.3 (between the folds) the low and the resonant response are both stable: sampled
    # initial states settle on one or the other (the stroboscopic map, integrate/forced.hpp), with
    # the amplitudes of the collocation's responses there: the resonant one where the branch from
    # eta = 0.5 first reaches 1.3, the low one from eta = 2.5 down.
    b = cli_json("basin", "--model", DUFFING, "--set", "eta=1.3", "--box", "x:-4:4", "--box", "v:-4:4",
                 "--samples", "100", "--t-end", "2000", "--no-figures", "--out", str(tmp_path / "b"))
    attractors = sorted(b["points"][0]["attractors"], key=lambda a: a["amplitude"])
    assert [a["kind"] for a in attractors] == ["cycle", "cycle"]
    assert all(abs(a["period"] - 2 * np.pi / 1.3) < 1e-12 for a in attractors)
    assert b["points"][0]["undecided"] == 0 and min(a["fraction"] for a in attractors) > 0.2
    up = cli_json("cycles", "--model", DUFFING, "--param", "eta", "--from-simulation", "--to", "1.3")
    down = cli_json("cycles", "--model", DUFFING, "--set", "eta=2.5", "--param", "eta",
                    "--from-simulation", "--to", "1.3")
    low, high = down["last_point"], up["last_point"]
    assert low["value"] == 1.3 and high["value"] == 1.3 and low["stable"] and high["stable"]
    for a, c in zip(attractors, (low, high)):
        assert abs(a["amplitude"] - c["amplitude"]) < 1e-5 * c["amplitude"], (a, c)


def test_an_attractor_map_of_a_forced_model_reads_the_stroboscopic_map(tmp_path):
    # Each cell's response of one forcing period, with no linear label (no equilibrium: -1).
    cli_json("map", "--model", DUFFING, "--x", "eta", "--x-range", "1.0:1.5", "--y", "F",
             "--y-range", "0.3:0.6", "--nx", "3", "--ny", "2", "--t-end", "1000", "--no-figures",
             "--out", str(tmp_path / "m"))
    with open(tmp_path / "m" / "map.csv") as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(tmp_path / "m" / "map.csv", delimiter=",", skiprows=1)
    assert len(table) == 6
    col = {name.split(" ")[0]: i for i, name in enumerate(header)}
    assert (table[:, col["kind"]] == 1).all() and (table[:, col["linear_label"]] == -1).all()
    assert np.allclose(table[:, col["period"]], 2 * np.pi / table[:, col["eta"]], rtol=1e-14)


def test_a_forced_model_refuses_an_equilibrium_start():
    msg = cli_error("cycles", "--model", DUFFING, "--param", "eta", "--from-hopf", "1.0", "--to", "2")
    assert "is forced" in msg and "--from-simulation" in msg


def test_the_forced_lugre_belt_fold_curve_meets_the_grazing_curve_where_its_branch_has_both(tmp_path):
    # The forced LuGre belt block (forcing=harmonic, vb = 0.1 m/s): its upper resonance fold
    # continued in F0. Past the grazing the fold's min v_r stays within 1e-8 of 0 for a stretch
    # (the bristles nearly hold the block at the belt's speed): the point is found by the secant on
    # the smooth side. The one-parameter branch in eta at the point's F0 has its fold and its
    # grazing point there (two other locators: the fold test and min v_r along the branch).
    r = cli_json("cycle-curve", "--model", "belt", "--model-option", "forcing=harmonic",
                 "--set", "vb=0.1", "--set", "F0=0.05", "--type", "fold", "--x", "eta", "--y", "F0",
                 "--seed-x", "10.218", "--seed-y", "0.05", "--x-range", "5:15", "--y-range", "0.04:0.06",
                 "--out", str(tmp_path / "curve"))
    curve = r["curves"][0]
    assert curve["end"] == "edge/edge"
    special = [s for s in curve["special_points"] if s["type"] == "fold_grazing"]
    assert len(special) == 1, curve["special_points"]
    sp = special[0]
    assert sp["spread"] < 1e-10  # measured: 1.3e-14 (F0 = 0.0524082, eta = 10.2310103)
    b = cli_json("cycles", "--model", "belt", "--model-option", "forcing=harmonic", "--set", "vb=0.1",
                 "--set", "F0=%.17g" % sp["y"], "--set", "eta=5", "--param", "eta", "--from-simulation",
                 "--to", "15", "--out", str(tmp_path / "branch"))
    near = lambda kind: min((s for s in b["special_points"] if s["type"] == kind),
                            key=lambda s: abs(s["value"] - sp["x"]))
    fold, grazing = near("fold"), near("grazing")
    # measured: the curve's x 10.231010271063164, the fold 10.23101027105409, the grazing
    # 10.231010271063152 (its min v_r 1.5e-8 at the fold)
    assert abs(fold["value"] - sp["x"]) < 1e-9 * sp["x"], (fold, sp)
    assert abs(grazing["value"] - sp["x"]) < 1e-9 * sp["x"], (grazing, sp)
    assert abs(fold["min_vr"]) < 1e-6
