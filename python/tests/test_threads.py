"""The GIL is released during computation: Python threads run the C++ work concurrently, give the
same results as sequential calls and do not deadlock. (Speed is printed, never asserted.)"""
import concurrent.futures as cf
import time

import numpy as np

import stickslip as ss

TIMEOUT = 60  # seconds: a deadlock fails the test instead of hanging CTest


def scan(sigma0, n=200001):
    return ss.hopf_points(ss.Parameters(sigma0=sigma0), "sigma2", 0, 400, n=n)


def test_threads_match_sequential_and_finish():
    inputs = [5e4, 1e5, 2e5, 4e5]
    t0 = time.perf_counter()
    sequential = [scan(s).to_json()["hopf_points"] for s in inputs]
    t1 = time.perf_counter()
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(scan, s) for s in inputs]
        threaded = [f.result(timeout=TIMEOUT).to_json()["hopf_points"] for f in futures]
    t2 = time.perf_counter()
    assert threaded == sequential
    print(f"sequential {t1 - t0:.3f} s, 2 threads {t2 - t1:.3f} s, speedup {(t1 - t0) / (t2 - t1):.2f}")


def test_gil_is_released():
    # While a worker thread is inside ONE long C++ call, the main thread keeps running Python
    # code. If the call held the GIL, the main thread could not take a single time stamp between
    # the worker's start and end stamps (it needs the GIL to run); released, it takes many.
    span = {}

    def work():
        span["start"] = time.perf_counter()
        r = scan(1e5, n=2_000_001)
        span["end"] = time.perf_counter()
        return r

    stamps = []
    with cf.ThreadPoolExecutor(max_workers=1) as pool:
        future = pool.submit(work)
        while not future.done():
            stamps.append(time.perf_counter())
            time.sleep(0.0005)
        result = future.result(timeout=TIMEOUT)
    inside = [t for t in stamps if span["start"] < t < span["end"]]
    assert len(inside) >= 10, (len(inside), span["end"] - span["start"])
    assert result.values.shape == (1,)


def test_chart_and_analyze_from_threads():
    p = ss.Parameters()
    with cf.ThreadPoolExecutor(max_workers=4) as pool:
        maps = list(pool.map(lambda _: ss.region_map(p, nx=101, ny=101, threads=1), range(4)))
        stable = list(pool.map(lambda s: ss.analyze(p.replace(sigma2=s)).stable, [50.0, 100.0] * 8))
    for m in maps[1:]:
        np.testing.assert_array_equal(m, maps[0])
    assert stable == [False, True] * 8


def test_simulations_and_branches_in_threads_match_sequential():
    # simulate and cycles release the GIL too: the same results from two threads as in sequence.
    def sim(sigma2):
        return ss.simulate(ss.Parameters(sigma2=sigma2), t_end=20).final_state.tolist()

    def branch(to):
        return ss.cycles(ss.Parameters(), "sigma2", from_hopf=86.76, to=to, ntst=20).period.tolist()

    jobs = [(sim, 50.0), (sim, 100.0), (branch, 86.85), (branch, 86.88)]
    sequential = [f(a) for f, a in jobs]
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(f, a) for f, a in jobs]
        threaded = [fu.result(timeout=TIMEOUT) for fu in futures]
    assert threaded == sequential
