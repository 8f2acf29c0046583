#!/usr/bin/python3
"""Stored answers for tests/test_cli.cpp: Hopf points from the closed forms of docs/model.md Eq. 12
(delta = 1, Table 1), computed in 50-digit arithmetic with mpmath. Independent of the C++ code.
Run: /usr/bin/python3 tests/data/make_hopf_answers.py > tests/data/hopf_answers.json"""
import json
import mpmath as mp

mp.mp.dps = 50
TABLE1 = dict(m=1, k=100, sigma0=mp.mpf(10) ** 5, sigma1=mp.sqrt(mp.mpf(10) ** 5), Fc=1,
              Fs=mp.mpf("1.5"), vs=mp.mpf("1e-3"))


def coeffs(sigma2, vb, p=TABLE1):
    m, k, s0, s1, fc, fs, vs = (p[n] for n in ("m", "k", "sigma0", "sigma1", "Fc", "Fs", "vs"))
    alpha = (fs - fc) / fc
    e = mp.exp(-vb / vs)
    g = fc * (1 + alpha * e)
    l2 = sigma2 / m + (vb / g) * (s0 - s1 * fc * alpha * e / (m * vs))
    l1 = k / m + (s0 * vb / (m * g)) * (sigma2 - fc * alpha * e / vs)
    l0 = s0 * k * vb / (m * g)
    return l2, l1, l0


def delta2(sigma2, vb):
    l2, l1, l0 = coeffs(sigma2, vb)
    return l1 * l2 - l0


def point(param, f, bracket):
    x = mp.findroot(f, bracket, solver="anderson")
    d = mp.diff(f, x)
    return x, d


answers = []
# hopf --param sigma2 --from 0 --to 200 at vb = 1.75e-3 (paper Sec. 4.2: 86.76)
vb = mp.mpf("1.75e-3")
x, d = point("sigma2", lambda s: delta2(s, vb), (80, 90))
l2, l1, l0 = coeffs(x, vb)
answers.append(dict(args="hopf --param sigma2 --from 0 --to 200", points=[
    dict(value=float(x), omega=float(mp.sqrt(l1)), transversality=float(d))]))
# hopf --param vb --from 1e-6 --to 1e-2 --log at sigma2 = 100: two Hopf points
pts = []
for br in [(mp.mpf("1e-6"), mp.mpf("1e-5")), (mp.mpf("1e-3"), mp.mpf("2e-3"))]:
    x, d = point("vb", lambda v: delta2(100, v), br)
    l2, l1, l0 = coeffs(100, x)
    pts.append(dict(value=float(x), omega=float(mp.sqrt(l1)), transversality=float(d)))
answers.append(dict(args="hopf --param vb --from 1e-6 --to 1e-2 --log --set sigma2=100",
                    points=pts))
print(json.dumps(answers, indent=2))
