#!/usr/bin/python3
"""The 1000 x 1000 region map of the paper's Fig. 4 window written with vectorised numpy from the
closed forms of docs/model.md Eq. 12 (delta = 1): the reference that bench/bench_core.cpp runs side by
side with stickslip::region_map.

Labels as in include/stickslip/bifurcation/chart.hpp: 0 stable, 1 + i when Routh-Hurwitz condition
i fails first (0: l0 > 0, 1: l1 > 0, 2: l2 > 0, 3: Delta_2 = l1 l2 - l0 > 0).

Made as fast as numpy honestly allows: the terms that depend on vb only are 1-D and broadcast; the
2-D work is done in row blocks that fit in the L2 cache, with preallocated output buffers (out=),
so no 8 MB temporaries are created and each pass streams from cache.

Usage: numpy_region_map.py NX NY REPEATS [LABELS_OUT]
Prints one line per repeat, the seconds of one full map, then writes the labels (int8, y-major) of
the last repeat to LABELS_OUT if given."""
import sys
import time

import numpy as np

M, K, S0, S1, FC, FS, VS = 1.0, 100.0, 1e5, np.sqrt(1e5), 1.0, 1.5, 1e-3
X_FROM, X_TO = 0.0, 200.0      # sigma2 [N s/m]
Y_FROM, Y_TO = 1e-3, 3e-3      # vb [m/s]
BLOCK = 32                     # rows per block: 5 float64 buffers of 32 x 1000 = 1.3 MB


def region_map(sigma2, vb, labels, bufs):
    # 1-D terms in vb (Eq. 12): l2 = sigma2/m + a, l1 = b sigma2 + d, l0
    alpha = (FS - FC) / FC
    e = np.exp(-vb / VS)
    g = FC * (1.0 + alpha * e)
    a = (vb / g) * (S0 - S1 * FC * alpha * e / (M * VS))
    b = S0 * vb / (M * g)
    d = K / M - b * (FC * alpha * e / VS)
    l0 = S0 * K * vb / (M * g)
    x = sigma2 / M
    l2, l1, t, c1, c2 = bufs
    ny = vb.size
    for j0 in range(0, ny, BLOCK):
        j1 = min(j0 + BLOCK, ny)
        r = j1 - j0
        L2, L1, T, C1, C2 = l2[:r], l1[:r], t[:r], c1[:r], c2[:r]
        np.add(x, a[j0:j1, None], out=L2)
        np.multiply(b[j0:j1, None], sigma2, out=L1)
        L1 += d[j0:j1, None]
        np.multiply(L1, L2, out=T)
        T -= l0[j0:j1, None]
        out = labels[j0:j1]
        # First failing condition in the order l0, l1, l2, Delta_2 (later overrides earlier).
        np.less_equal(T, 0.0, out=C1)
        np.multiply(C1, 4, out=out, casting="unsafe")
        np.less_equal(L2, 0.0, out=C2)
        np.copyto(out, 3, where=C2)
        np.less_equal(L1, 0.0, out=C1)
        np.copyto(out, 2, where=C1)
        bad0 = l0[j0:j1] <= 0.0
        if bad0.any():
            out[bad0] = 1
    return labels


def main():
    nx, ny, repeats = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
    sigma2 = np.linspace(X_FROM, X_TO, nx)
    vb = np.linspace(Y_FROM, Y_TO, ny)
    labels = np.empty((ny, nx), dtype=np.int8)
    bufs = [np.empty((BLOCK, nx)) for _ in range(3)] + [np.empty((BLOCK, nx), dtype=bool)
                                                         for _ in range(2)]
    for _ in range(repeats):
        t0 = time.perf_counter()
        region_map(sigma2, vb, labels, bufs)
        print(f"{time.perf_counter() - t0:.9f}", flush=True)
    if len(sys.argv) > 4:
        labels.tofile(sys.argv[4])


if __name__ == "__main__":
    main()
