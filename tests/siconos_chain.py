#!/usr/bin/env python3
"""Two blocks of belt_chain with Coulomb friction (static level = kinetic level Fc, v_s = 0, the
viscous term sigma2 v_r) simulated by Siconos (Debian's python3-siconos): the first-order linear
system with a relay (Moreau-Jean time stepping, EulerMoreauOSI theta = 0.5, the relay solved by
Lemke), as in Siconos' relay examples. The reference of tests/test_coulomb_siconos.cpp.

  state x = (x1, y1, x2, y2), v_r,i = vb - y_i
  dx/dt = A x + b + B lambda,  m y_i' = F_i - k x_i - kc (x_i - x_j) + sigma2 (vb - y_i)
  F_i = -Fc lambda_i,  relay: lambda_i = -sgn(v_r,i) for v_r,i != 0, lambda_i in [-1, 1] at 0

Usage: siconos_chain.py H T_END OUT.csv   (rows every 0.01 s: t, x1, y1, x2, y2)
The stored references were made with
  /usr/bin/python3 tests/siconos_chain.py 1e-4 4 tests/data/siconos_chain_h1e-4.csv
  /usr/bin/python3 tests/siconos_chain.py 1e-5 4 tests/data/siconos_chain_h1e-5.csv
"""
import sys

import numpy as np
import siconos.kernel as sk
import siconos.numerics as sn

# belt_chain's defaults (m, k, kc, Fc, sigma2, vb) with Fs = Fc; block 2 starts displaced.
m, k, kc, fc, sigma2, vb = 1.0, 100.0, 20.0, 1.0, 0.4, 1.75e-3
x0 = np.array([0.01, vb, 0.008, vb])


def main():
    h, t_end, out = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3]
    a = np.array([[0, 1, 0, 0],
                  [-(k + kc) / m, -sigma2 / m, kc / m, 0],
                  [0, 0, 0, 1],
                  [kc / m, 0, -(k + kc) / m, -sigma2 / m]], dtype=float)
    b = np.array([0, sigma2 * vb / m, 0, sigma2 * vb / m])
    ds = sk.FirstOrderLinearDS(x0, a, b)
    c = np.array([[0, -1, 0, 0], [0, 0, 0, -1]], dtype=float)
    bb = np.array([[0, 0], [-fc / m, 0], [0, 0], [0, -fc / m]], dtype=float)
    rel = sk.FirstOrderLinearTIR(c, bb)
    rel.setePtr(np.array([vb, vb]))
    inter = sk.Interaction(sk.RelayNSL(2, -1.0, 1.0), rel)
    nsds = sk.NonSmoothDynamicalSystem(0.0, t_end)
    nsds.insertDynamicalSystem(ds)
    nsds.link(inter, ds)
    sim = sk.TimeStepping(nsds, sk.TimeDiscretisation(0.0, h), sk.EulerMoreauOSI(0.5),
                          sk.Relay(sn.SICONOS_RELAY_LEMKE))
    every = max(1, int(round(0.01 / h)))
    rows = [(0.0, *x0)]
    n = 0
    while sim.hasNextEvent():
        sim.computeOneStep()
        n += 1
        if n % every == 0:
            rows.append((sim.nextTime(), *ds.x()))
        sim.nextStep()
    np.savetxt(out, np.array(rows), delimiter=",", fmt="%.15g",
               header="t,x1,y1,x2,y2 (siconos_chain.py h=%g)" % h)


if __name__ == "__main__":
    main()
