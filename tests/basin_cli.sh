#!/usr/bin/env bash
# stickslip basin and map through the CLI (tests/basin_cli.cmake): the data files are the same
# bytes for 1 and 2 threads and, when MPI is built in, for 1, 2 and 3 MPI processes; a run killed
# with kill -9 and resumed from its checkpoint (by the cluster example's script) writes the same
# files; the figures are drawn; a build without MPI refuses to run as several processes.
# Usage: basin_cli.sh STICKSLIP WORKDIR MPIEXEC|none
set -euo pipefail
trap 'echo "basin_cli.sh: failed at line $LINENO: $BASH_COMMAND" >&2' ERR
cli=$1
dir=$2
mpiexec=$3
rm -rf "$dir"
mkdir -p "$dir"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# The bistable band (sigma2 between the Hopf point 86.757 and the fold 86.905): both attractors.
base=(basin --set sigma2=86.85 --box x:0.01233:0.01245 --box y:-0.0003:0.0003 --chunk 4 --t-end 300 --quiet)
basin=("${base[@]}" --samples 96)
map=(map --x sigma2 --x-range 60:110 --nx 6 --y vb --y-range 0.001:0.003 --ny 4 --t-end 300 --quiet --continue)

"$cli" "${basin[@]}" --threads 1 --no-figures --out "$dir/t1"
"$cli" "${basin[@]}" --threads 2 --out "$dir/t2"
cmp "$dir/t1/samples.csv" "$dir/t2/samples.csv"
for f in basin_fractions basin_plane; do test -s "$dir/t2/$f.png" && test -s "$dir/t2/$f.svg"; done
"$cli" "${map[@]}" --threads 1 --no-figures --out "$dir/m1"
"$cli" "${map[@]}" --threads 2 --out "$dir/m2"
cmp "$dir/m1/map.csv" "$dir/m2/map.csv"
test -s "$dir/m2/attractor_map.png"
# Initial states from a file (any column order), and the options from a config's [basin] table.
printf 'y,x\n0,0.0124\n0.0003,0.01239\n-0.002,0.0124\n' > "$dir/w0.csv"
printf '[parameters]\nsigma2 = 86.85\n[basin]\nt_end = 300\n' > "$dir/run.toml"
"$cli" basin --config "$dir/run.toml" --initial-states "$dir/w0.csv" --no-figures --quiet --out "$dir/file"
test "$(wc -l < "$dir/file/samples.csv")" = 4
# Bad input: exit status 2, one line, nothing written.
rc=0
"$cli" basin --box q:0:1 --out "$dir/bad" 2> "$dir/bad.err" || rc=$?
test "$rc" = 2
grep -q "^stickslip: error: --box q: model belt has no state 'q'" "$dir/bad.err"
test ! -e "$dir/bad"
rc=0
"$cli" "${basin[@]}" --rtol 1 --out "$dir/bad" 2> "$dir/bad.err" || rc=$?
test "$rc" = 2
grep -q "rtol" "$dir/bad.err"
test ! -e "$dir/bad"

if [ "$mpiexec" = none ]; then
  # A build without MPI, started as one of two processes (the launcher's environment): refused.
  rc=0
  OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$cli" "${basin[@]}" --no-figures --out "$dir/nompi" \
    2> "$dir/nompi.err" || rc=$?
  test "$rc" = 2
  grep -q "built without MPI" "$dir/nompi.err"
  test ! -e "$dir/nompi"
  echo "basin_cli: threads and errors ok (no MPI in this build)"
  exit 0
fi

for k in 1 2 3; do
  "$mpiexec" -n "$k" "$cli" "${basin[@]}" --no-figures --out "$dir/mpi$k"
  cmp "$dir/t1/samples.csv" "$dir/mpi$k/samples.csv"
done
"$mpiexec" -n 2 "$cli" "${map[@]}" --no-figures --out "$dir/mmpi2"
cmp "$dir/m1/map.csv" "$dir/mmpi2/map.csv"

# kill -9 in the middle (after a few chunks), then --resume: the same files, and the chunks
# finished before the kill are not recomputed (their files keep their modification times). If
# the kill came after the end (a loaded machine), again with four times the samples.
total=0
before=0
for samples in 2400 9600 38400; do
  rm -rf "$dir/cp" "$dir/killed"
  long=("${base[@]}" --samples "$samples" --no-figures)
  total=$((samples / 4))
  setsid "$mpiexec" -n 2 "$cli" "${long[@]}" --checkpoint "$dir/cp" --out "$dir/killed" &
  pid=$!
  for _ in $(seq 1 3000); do
    n=$( (find "$dir/cp" -name 'chunk-*.bin' 2>/dev/null || true) | wc -l)
    [ "$n" -ge 8 ] && break
    sleep 0.01
  done
  kill -9 -- "-$pid" 2>/dev/null || true
  pkill -9 -f -- "--checkpoint $dir/cp" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  before=$(find "$dir/cp" -name 'chunk-*.bin' | wc -l)
  [ "$before" -lt "$total" ] && break
  echo "basin_cli: the kill came after the end ($before of $total chunks); again with more samples"
done
test ! -e "$dir/killed"
test "$before" -ge 8
test "$before" -lt "$total"  # the kill came before the end
touch -d '2000-01-01' "$dir"/cp/chunk-*.bin
# Resumed by the cluster example (examples/cluster/basin_slurm.sh, outside Slurm): it finds the
# checkpoint's run.key and adds --resume.
CHECKPOINT="$dir/cp" OUT="$dir/resumed" STICKSLIP="$cli" MPIEXEC="$mpiexec" NP=2 \
  bash "$(dirname "$0")/../examples/cluster/basin_slurm.sh" "${long[@]:1}"  # without the word basin
"$cli" "${long[@]}" --threads 2 --out "$dir/long"
cmp "$dir/long/samples.csv" "$dir/resumed/samples.csv"
old=$(find "$dir/cp" -name 'chunk-*.bin' ! -newermt '2001-01-01' | wc -l)
test "$old" = "$before"
echo "basin_cli: threads, MPI 1-3, kill and resume ok ($before of $total chunks survived the kill)"
