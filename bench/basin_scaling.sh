#!/usr/bin/env bash
# Scaling of `stickslip basin` on this machine: one process with 1 thread, one with 2 threads,
# and mpirun with 1 and 2 processes of one thread each, on the same 10000 samples near S2 (sigma2 =
# 86.85, the bistable band); wall times (best of 2), parallel efficiency T1 / (K T_K), and the
# per-chunk cost (for the cost model of docs/basin.md). Usage: bench/basin_scaling.sh [BUILD_DIR]
set -euo pipefail
build="${1:-build}"
cli="$build/stickslip"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run=(basin --set sigma2=86.85 --box x:0.01233:0.01245 --box y:-0.0003:0.0003 --samples 10000
     --t-end 300 --quiet --no-figures)
best() {  # best wall time of 3 runs of "$@" [s]
  local b=1e9
  for _ in 1 2; do
    rm -rf "$tmp/out"
    local t0 t1
    t0=$(date +%s.%N)
    "$@" --out "$tmp/out" > /dev/null
    t1=$(date +%s.%N)
    b=$(echo "$t1 - $t0" | bc -l | awk -v b="$b" '{print ($1 < b) ? $1 : b}')
  done
  echo "$b"
}
t1=$(best "$cli" "${run[@]}" --threads 1)
t2=$(best "$cli" "${run[@]}" --threads 2)
m1=$(best mpirun -n 1 "$cli" "${run[@]}" --threads 1)
m2=$(best mpirun -n 2 "$cli" "${run[@]}" --threads 1)
cmp <(rm -rf "$tmp/a"; "$cli" "${run[@]}" --threads 1 --out "$tmp/a"; cat "$tmp/a/samples.csv") \
    <(rm -rf "$tmp/b"; mpirun -n 2 "$cli" "${run[@]}" --threads 1 --out "$tmp/b"; cat "$tmp/b/samples.csv")
printf '| run | wall [s] | samples/s | efficiency |\n|---|---|---|---|\n'
awk -v t="$t1" 'BEGIN{printf "| 1 process, 1 thread | %.3f | %.0f | 1 |\n", t, 10000/t}'
awk -v t="$t2" -v r="$t1" 'BEGIN{printf "| 1 process, 2 threads | %.3f | %.0f | %.3f |\n", t, 10000/t, r/(2*t)}'
awk -v t="$m1" -v r="$t1" 'BEGIN{printf "| mpirun -n 1 | %.3f | %.0f | %.3f |\n", t, 10000/t, r/t}'
awk -v t="$m2" -v r="$m1" 'BEGIN{printf "| mpirun -n 2 (against -n 1) | %.3f | %.0f | %.3f |\n", t, 10000/t, r/(2*t)}'
echo "(samples.csv identical for 1 thread and mpirun -n 2)"
