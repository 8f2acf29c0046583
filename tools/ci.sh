#!/usr/bin/env bash
# CI, the README's test command (and .ci/run): on a fresh Debian 12 machine, as root or with sudo.
#   1. tools/setup.sh: install what is missing, configure and build build/ (GCC, Release) for the
#      user; then the rest of build/ (tests, benchmarks); every test (ctest); the reference site
#      (target docs: Doxygen and Sphinx, no warning allowed).
#   2. The sanitized build build-asan/ (clang, -fsanitize=address,undefined, -O1, assertions on;
#      no benchmarks, no Python module): the whole C++ test suite again, with the CLI runs the
#      tests make (CLI tests, configs x commands, the kill test, the consumer project built with the
#      same flags), except the labels "reproduce" (tests that run reproduce again and again; one
#      reproduce run stays) and "heavy" (convergence studies, the user-model example's build). Any
#      sanitizer report aborts the process that made it: its test fails.
#   3. Each libFuzzer harness (fuzz/, built in build-asan with the same sanitizers) for a bounded
#      time, seeded from configs/ and docs/ and the kept regressions. A crash fails CI and leaves
#      its input in build-asan/fuzz_crashes/: add it to fuzz/regressions/<harness>/.
# Times are printed per stage; budget: < 30 min on 2 cores (README, "Run every test").
# Environment: STICKSLIP_FUZZ_SECONDS (default 20 per harness; the corpus grows across runs).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
stage_start=$SECONDS
stage() {
  printf 'ci: %s: %d s (total %d s)\n' "$1" $((SECONDS - stage_start)) "$SECONDS" >&2
  stage_start=$SECONDS
}

bash tools/setup.sh
stage "normal build: what a user runs"
cmake --build build -j "$(nproc)" >&2  # the tests, benchmarks and fuzz regression drivers
stage "normal build: the rest"
ctest --test-dir build --output-on-failure -j2
stage "normal tests"
# The reference site (docs/CMakeLists.txt): Doxygen with zero warnings on the public headers, then
# Sphinx with warnings as errors.
cmake --build build --target docs >&2
stage "reference site"

asan="$here/build-asan"
# lld: each sanitized test executable (the instrumented library is 460 MB) links in 1.8 s instead of
# GNU ld's 7.5 s; 57 of them.
# Without MPI (-DSTICKSLIP_MPI=OFF): LeakSanitizer reports Open MPI's own allocations at exit, and a
# build without MPI checks that basin refuses to run as several processes (tests/basin_cli.sh);
# the MPI runs are in the normal build's tests (mpirun -n 1, 2, 3, kill and resume).
cmake -S "$here" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g0" \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
  -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld \
  -DSTICKSLIP_BUILD_BENCH=OFF -DSTICKSLIP_BUILD_PYTHON=OFF -DSTICKSLIP_FUZZ=ON \
  -DSTICKSLIP_QUICK_MODEL_TUS=ON -DSTICKSLIP_QUICK_CALLERS=ON -DSTICKSLIP_HEAVY_TESTS=OFF \
  -DSTICKSLIP_COMPILED_TESTS=OFF -DSTICKSLIP_MPI=OFF -DSTICKSLIP_ANSWER_TESTS=OFF \
  -DSTICKSLIP_PYTHON=/usr/bin/python3 >&2
cmake --build "$asan" -j "$(nproc)" >&2
stage "sanitized build"
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:abort_on_error=1"
# Without the labels "reproduce" (tests that run `reproduce` several times, 35x slower here, a
# minute each; one reproduce run, config_table1_reproduce, stays) and "heavy" (the cycle branches'
# convergence study, tests/test_cycle_convergence.cpp, and the user-model example's build: five
# minutes here; their code runs here through the other cycle tests and examples).
# Also without four whole-branch runs (70-85 s each here: the S2 branch's fold and grazing against
# the golden values, the same branch through the CLI, the one-block chain's charts, curves and
# cycles against the belt's, the paper's model file's fold against the built-in's); the cycle code
# runs here in
# PeriodicBelt.StableStickSlipCyclesMatchSimulation, the chain's code in the other BeltChain tests.
# Label "answers": results against the stored answer files (tests/answers/): the normal build's
# arithmetic is the one to check (not built here: -DSTICKSLIP_ANSWER_TESTS=OFF; the config runs
# that produce them still run here).
# Label "compiled": the compiled backend of model files compiles C++ at run time (20-40 s each,
# minutes with the sanitizers); its generator and loader run in the normal build's tests.
# The curves of cycles against their one-parameter references (CycleCurve.TheFoldCurve...,
# .TheGrazingCurve..., .AModelFileAndAChain...: 12, 5 and 10 s in the normal build, two to five
# minutes each with the sanitizers) run in the normal build; the curves' march, plateau test and
# section solves run here through CycleCurveCli and ChartCyclesCli.
# Also without the installed package's consumer build (consumer_*: the normal tests build and run
# it against the same sources).
# -g0: no debug info (16% of the build's time); a report still names the functions, rebuild with
# -gline-tables-only for line numbers.
ctest --test-dir "$asan" --output-on-failure -j2 -LE "reproduce|heavy|compiled|answers" \
  -E "^(CycleCurve\.(TheFoldCurveCrossesTheOneParameterFoldsAndEndsAtTheBautinPoint|TheGrazingCurveCrossesTheOneParameterGrazingPoints|AModelFileAndAChainInPhaseGiveTheBuiltInGrazingCurve)|Golden\.FoldOfCyclesAndGrazing|CliCycles\.BranchFromS2AgreesWithLibrary|BeltChain\.OneBlockIsTheBeltInChartsCurvesTracksAndCycles|ModelFile\.PaperModelMatchesTheBuiltInFoldOfCycles|consumer_.*)$"
stage "sanitized tests"

seconds="${STICKSLIP_FUZZ_SECONDS:-20}"
/usr/bin/python3 fuzz/make_seeds.py "$here" "$asan/fuzz_seeds" >&2
for h in config cli model; do
  corpus="$asan/fuzz_corpus/$h"  # grows across runs; the seeds and regressions are read each time
  mkdir -p "$corpus" "$asan/fuzz_crashes"
  dict=()  # a harness's dictionary of tokens, where it has one (fuzz/<harness>.dict)
  [ -f "fuzz/$h.dict" ] && dict=(-dict="fuzz/$h.dict")
  "$asan/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 -artifact_prefix="$asan/fuzz_crashes/$h-" "${dict[@]}" \
    "$corpus" "$asan/fuzz_seeds/$h" "$here/fuzz/regressions/$h" >&2 || {
    echo "ci: fuzz_$h found a crash: see $asan/fuzz_crashes/; keep the input in fuzz/regressions/$h/" >&2
    exit 1
  }
done
stage "fuzzing"
