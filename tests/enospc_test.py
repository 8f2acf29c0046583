#!/usr/bin/python3
"""A full disk leaves the previous output intact (docs/cli.md, "The output folder is one
transaction"): on a small tmpfs of its own (a private mount namespace: `unshare -m`, or
`unshare -rm` without root), write one output, fill the file system, run again into the same
--out: the run fails with exit 1 naming ENOSPC, the old folder is byte for byte what it was, and
no staging folder is left. Exits 77 (skipped) where no mount namespace can be made.

Usage: enospc_test.py STICKSLIP
"""
import os
import subprocess
import sys
import tempfile

SKIP = 77


def inside(cli, mnt):
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", mnt], check=True)
    target = os.path.join(mnt, "run")
    subprocess.run([cli, "analyze", "--quiet", "--out", target], check=True)
    before = {n: open(os.path.join(target, n), "rb").read() for n in sorted(os.listdir(target))}
    # Fill the file system, then free a little: the staging folder and the small files fit, the
    # ~10 MB time series does not.
    with open(os.path.join(mnt, "filler"), "wb") as f:
        try:
            while True:
                f.write(b"\0" * 65536)
                f.flush()
        except OSError:
            pass
    os.truncate(os.path.join(mnt, "filler"), os.path.getsize(os.path.join(mnt, "filler")) - 65536)
    r = subprocess.run([cli, "simulate", "--t-end", "100", "--output-step", "1e-3", "--quiet",
                        "--out", target], capture_output=True, text=True)
    failures = []
    if r.returncode != 1:
        failures.append(f"exit {r.returncode}, expected 1: {r.stderr}")
    if "No space left on device" not in r.stderr or not r.stderr.startswith("stickslip: failure: --out "):
        failures.append(f"message: {r.stderr!r}")
    if r.stderr.count("\n") != 1:
        failures.append(f"not one line: {r.stderr!r}")
    after = {n: open(os.path.join(target, n), "rb").read() for n in sorted(os.listdir(target))}
    if after != before:
        failures.append(f"the previous output changed: {sorted(before)} -> {sorted(after)}")
    if sorted(os.listdir(mnt)) != ["filler", "run"]:
        failures.append(f"left behind: {sorted(os.listdir(mnt))}")
    # With room again, the same run succeeds and replaces the folder.
    os.remove(os.path.join(mnt, "filler"))
    subprocess.run([cli, "simulate", "--t-end", "10", "--quiet", "--out", target], check=True)
    if sorted(os.listdir(target)) != ["events.csv", "summary.json", "timeseries.csv"]:
        failures.append(f"after freeing space: {sorted(os.listdir(target))}")
    subprocess.run(["umount", mnt], check=False)
    for f in failures:
        print("FAIL:", f)
    print("enospc_test: the failed run said:", r.stderr.strip())
    print("enospc_test:", "failed" if failures else "ok")
    return 1 if failures else 0


def main():
    cli = os.path.abspath(sys.argv[1])
    if len(sys.argv) > 3 and sys.argv[2] == "--inside":
        return inside(cli, sys.argv[3])
    with tempfile.TemporaryDirectory(prefix="stickslip_enospc_") as mnt:
        unshare = ["unshare", "-m"] if os.geteuid() == 0 else ["unshare", "-rm"]
        probe = subprocess.run([*unshare, "true"], capture_output=True)
        if probe.returncode != 0:
            print("enospc_test: skipped: no mount namespace:", probe.stderr.decode().strip())
            return SKIP
        probe = subprocess.run([*unshare, "mount", "-t", "tmpfs", "tmpfs", mnt], capture_output=True)
        if probe.returncode != 0:
            print("enospc_test: skipped: cannot mount a tmpfs:", probe.stderr.decode().strip())
            return SKIP
        return subprocess.run([*unshare, sys.executable, os.path.abspath(__file__), cli,
                               "--inside", mnt]).returncode


if __name__ == "__main__":
    sys.exit(main())
