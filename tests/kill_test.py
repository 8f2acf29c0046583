#!/usr/bin/python3
"""Kill tests of the output transaction (docs/cli.md "The output folder is one
transaction"): run a command with --out again and again, kill it at random moments with SIGKILL or
SIGTERM, and check after every kill that the folder holds the previous complete output or the new
complete one, never a mix.

What is checked (the guarantee of apps/stickslip/staging.hpp):
  - after any kill, --out is absent (no complete run yet), or equal to the reference output of the
    previous complete run, or to that of the killed run;
  - after SIGTERM, the run left nothing beside --out (no staging folder, no .tmp file) and died of
    SIGTERM (or finished); staging folders of earlier SIGKILLed runs may still be there;
  - after SIGKILL a hidden staging folder may remain; the next run into --out removes it, so the
    parent is clean after the final complete run;
  - reproduce killed while plot.py draws: after SIGTERM or SIGKILL no plot.py of that run survives.

Usage: kill_test.py STICKSLIP WORKDIR [--seed N] [--budget SECONDS] [--part simulate|reproduce]
(the seed is printed; without --part, both parts run)
"""
import argparse
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time


def digest(folder):
    """{file: sha256} of a run's output, summary.json without what differs between two runs."""
    out = {}
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        with open(path, "rb") as f:
            data = f.read()
        if name == "summary.json":
            j = json.loads(data)
            for key in ("created_utc", "argv"):
                j["metadata"].pop(key, None)
            data = json.dumps(j, sort_keys=True).encode()
        out[name] = hashlib.sha256(data).hexdigest()
    return out


def plot_processes(marker):
    """Pids of live (not zombie) processes whose command line contains marker."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
            with open(f"/proc/{pid}/stat") as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if marker in cmd and "plot.py" in cmd and state != "Z":
            pids.append(int(pid))
    return pids


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cli")
    ap.add_argument("workdir")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--budget", type=float, default=45.0)
    ap.add_argument("--part", choices=["simulate", "reproduce"], default=None)
    args = ap.parse_args()
    seed = args.seed if args.seed is not None else random.SystemRandom().randrange(2**32)
    print(f"kill_test: seed {seed} (rerun with --seed {seed})", flush=True)
    rng = random.Random(seed)
    work = os.path.abspath(args.workdir)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    failures = []
    if args.part in (None, "simulate"):
        kill_simulate(args, rng, work, failures)
    if args.part in (None, "reproduce"):
        kill_reproduce(args, rng, work, failures)
    for f in failures:
        print("FAIL:", f)
    if failures:
        print(f"kill_test: {len(failures)} failure(s); seed {seed}")
        return 1
    shutil.rmtree(work, ignore_errors=True)
    return 0


def kill_simulate(args, rng, work, failures):
    # Two different outputs of the same command (~11 MB of time series each, so that a kill often
    # lands while files are written), and their reference digests from complete runs.
    commands = {
        "A": ["simulate", "--t-end", "100", "--output-step", "1e-3", "--set", "sigma2=50"],
        "B": ["simulate", "--t-end", "100", "--output-step", "1e-3", "--set", "sigma2=100"],
    }
    refs, seconds = {}, {}
    for key, cmd in commands.items():
        ref = os.path.join(work, "ref_" + key)
        t0 = time.monotonic()
        subprocess.run([args.cli, *cmd, "--quiet", "--out", ref], check=True)
        seconds[key] = time.monotonic() - t0
        refs[key] = digest(ref)
    assert refs["A"] != refs["B"]

    parent = os.path.join(work, "runs")
    os.makedirs(parent)
    target = os.path.join(parent, "out")
    state = None  # key of the complete output in target (None: no target yet)
    kills = {"SIGKILL": 0, "SIGTERM": 0, "finished": 0}
    sigkilled = set()  # staging folder names a SIGKILLed run may have left
    start = time.monotonic()
    i = 0
    while time.monotonic() - start < args.budget * 0.75:
        key = "AB"[i % 2]
        i += 1
        sig = rng.choice([signal.SIGKILL, signal.SIGTERM])
        delay = rng.uniform(0.0, 1.2 * seconds[key])
        p = subprocess.Popen([args.cli, *commands[key], "--quiet", "--out", target])
        time.sleep(delay)
        p.send_signal(sig)
        rc = p.wait()
        if sig == signal.SIGKILL:
            sigkilled.add(f".out.staging-{p.pid}")
        what = f"run {i} ({key}, {sig.name} after {delay:.3f} s, exit {rc})"
        if rc == 0:
            kills["finished"] += 1
        else:
            kills[sig.name] += 1
            if rc != -sig:
                failures.append(f"{what}: expected to die of {sig.name}")
        if os.path.exists(target):
            got = digest(target)
            now = [k for k in "AB" if refs[k] == got]
            if not now:
                failures.append(f"{what}: {target} is neither output: {sorted(got)}")
                break
            allowed = {key} if rc == 0 else {key, state}
            if now[0] not in allowed:
                failures.append(f"{what}: {target} holds {now[0]}, expected one of {allowed}")
            state = now[0]
        elif rc == 0 or state is not None:
            failures.append(f"{what}: {target} is missing (previous output: {state})")
        left = sorted(set(os.listdir(parent)) - {"out"} - sigkilled)
        if sig == signal.SIGTERM and left:
            failures.append(f"{what}: left behind after SIGTERM: {left}")

    # A complete run cleans what SIGKILLed runs left.
    subprocess.run([args.cli, *commands["A"], "--quiet", "--out", target], check=True)
    if digest(target) != refs["A"]:
        failures.append("final run: wrong output")
    if os.listdir(parent) != ["out"]:
        failures.append(f"final run: left behind: {sorted(os.listdir(parent))}")

    print(f"kill_test: {i} runs in {time.monotonic() - start:.1f} s: {kills}")


def kill_reproduce(args, rng, work, failures):
    """reproduce killed while plot.py draws: the child dies with it (process group, PDEATHSIG)."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        out = os.path.join(work, "repro_" + sig.name)
        p = subprocess.Popen([args.cli, "reproduce", "--quiet", "--out", out],
                             env=dict(os.environ, MPLBACKEND="Agg"))
        marker = os.path.join(work, f".repro_{sig.name}.staging-{p.pid}")  # plot.py's argument
        deadline = time.monotonic() + 120
        while not plot_processes(marker) and p.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        if p.poll() is not None:
            failures.append(f"reproduce ({sig.name}): ended before plot.py started (exit {p.returncode})")
            continue
        time.sleep(rng.uniform(0.0, 1.0))
        p.send_signal(sig)
        p.wait()
        deadline = time.monotonic() + 5
        while plot_processes(marker) and time.monotonic() < deadline:
            time.sleep(0.05)
        if plot_processes(marker):
            failures.append(f"reproduce ({sig.name}): plot.py still runs: {plot_processes(marker)}")
        if os.path.exists(out):
            failures.append(f"reproduce ({sig.name}): {out} exists after the kill")
        left = [n for n in os.listdir(work) if n.startswith(".repro_" + sig.name)]
        if sig == signal.SIGTERM and left:
            failures.append(f"reproduce (SIGTERM): left behind: {left}")

    print("kill_test: reproduce killed twice while plot.py drew")


if __name__ == "__main__":
    sys.exit(main())
