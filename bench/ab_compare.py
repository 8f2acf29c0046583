#!/usr/bin/python3
"""Old against new: the same Google Benchmark program of two builds, run alternately in one session.

    /usr/bin/python3 bench/ab_compare.py OLD_BINARY NEW_BINARY [--filter REGEX] [--rounds R]

Each round runs OLD then NEW (then NEW then OLD in the next round, so drift on a shared machine
falls on both), each with --benchmark_format=json; per benchmark the minimum CPU time over the
rounds is kept (wall time for benchmarks that measure it; the fairest reading on a VM whose speed
drifts by 5-20 % over minutes) and the
table prints old, new and new/old. Benchmarks only one side has are listed with the side's time.
Used for refactors that must not cost speed (bench/README.md, "Old against new").
"""
import argparse
import json
import subprocess
import sys


def run(binary, flt):
    cmd = [binary, "--benchmark_format=json"]
    if flt:
        cmd.append("--benchmark_filter=" + flt)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        # Benchmarks measured in wall time (UseRealTime: work on other threads) keep it.
        key = "real_time" if b["name"].endswith("/real_time") else "cpu_time"
        res[b["name"]] = b[key] * scale
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--filter", default="")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    best = {"old": {}, "new": {}}
    for r in range(a.rounds):
        order = [("old", a.old), ("new", a.new)]
        if r % 2:
            order.reverse()
        for side, binary in order:
            for name, t in run(binary, a.filter).items():
                best[side][name] = min(t, best[side].get(name, float("inf")))
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    names = list(dict.fromkeys(list(best["old"]) + list(best["new"])))
    print("| benchmark | old | new | new/old |")
    print("|---|---|---|---|")
    for n in names:
        o, w = best["old"].get(n), best["new"].get(n)
        fmt = lambda t: "-" if t is None else (f"{t * 1e3:.4g} ms" if t >= 1e-3 else f"{t * 1e6:.4g} us")
        ratio = f"{w / o:.3f}" if o and w else ""
        print(f"| {n} | {fmt(o)} | {fmt(w)} | {ratio} |")


if __name__ == "__main__":
    main()
