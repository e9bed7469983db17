#!/usr/bin/env bash
# The test command (README, CI): installs what is missing, then
#   1. release build + unit tests (ctest --preset release), then a tiny sweep on a real
#      single-node Slurm (tests/slurm/run_slurm_sweep.sh; installs slurm-wlm and munge);
#   2. sanitize build (ASan + UBSan, GCC) + the same tests;
#   3. fuzz build (clang + libFuzzer) + every fuzz target for a fixed number of inputs from a
#      fixed seed on a copy of its seed corpus (fuzz/corpus/<target>/), failing on any crash or
#      sanitizer report.  Seed and count are fixed so that CI replays exactly the run made
#      before committing (a time limit made each run a different lottery); explore with other
#      seeds locally (SCARP_FUZZ_SEED) and add what they find to the corpus.
# Ends with one line starting "test.sh: PASSED" or "test.sh: FAILED" for CI to read.
#
# Environment (all optional):
#   SCARP_JOBS=2              build and ctest parallelism
#   SCARP_FUZZ_SEED=1         libFuzzer -seed
#   SCARP_FUZZ_RUNS=N         inputs per fuzz target (default: per target, about a minute each)
#   SCARP_FUZZ_SECONDS=180    cap on the time per fuzz target
#   SCARP_SANITIZE_LABEL_EXCLUDE='slow|scheduler'   ctest labels (regex) left out of the sanitize
#                             run: long tests, and the loaded-core test (empty: none)
#   SCARP_SANITIZE_EXCLUDE='Quickly|IsFast'   ctest -E regex left out of the sanitize run: the
#                             timing assertions (a sanitized build is 2-10x slower; empty: none)
#   SCARP_SKIP_SANITIZE=1, SCARP_SKIP_FUZZ=1   skip a stage (local use only; CI runs all)
set -euo pipefail
cd "$(dirname "$0")/.."

jobs=${SCARP_JOBS:-2}
fuzz_seconds=${SCARP_FUZZ_SECONDS:-180}
fuzz_seed=${SCARP_FUZZ_SEED:-1}
san_exclude=${SCARP_SANITIZE_LABEL_EXCLUDE-slow|scheduler}
san_exclude_re=${SCARP_SANITIZE_EXCLUDE-Quickly|IsFast}
t0=$(date +%s)
stage_name="setup"
summary=()

elapsed() { local s=$(( $(date +%s) - t0 )); printf '%dm%02ds' $((s / 60)) $((s % 60)); }
stage() { stage_name=$1; echo "== test.sh: $1 (at $(elapsed))" >&2; }
finish() {
  local rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "test.sh: PASSED in $(elapsed): ${summary[*]}"
  else
    echo "test.sh: FAILED in stage '$stage_name' after $(elapsed) (exit $rc)${summary[*]:+; before it: ${summary[*]}}"
  fi
}
trap finish EXIT

# Number of tests ctest ran, from its summary line ("100% tests passed, 0 tests failed out of 42").
count_tests() { sed -n 's/.*tests failed out of \([0-9]*\).*/\1/p' "$1" | tail -1; }

# 1. release
stage "release build"
scripts/setup.sh release
stage "release tests"
log=$(mktemp)
ctest --preset release -j"$jobs" 2>&1 | tee "$log"
summary+=("release $(count_tests "$log") tests;")

# 1b. a tiny sweep on a real single-node Slurm (installs slurm-wlm and munge when missing)
stage "slurm sweep"
tests/slurm/run_slurm_sweep.sh build/release/scarp
summary+=("slurm sweep;")

# 2. sanitizers
if [ "${SCARP_SKIP_SANITIZE:-0}" != 1 ]; then
  stage "sanitize build"
  cmake --preset sanitize >/dev/null
  cmake --build --preset sanitize -j"$jobs"
  stage "sanitize tests"
  san_args=()
  [ -n "$san_exclude" ] && san_args+=(-LE "$san_exclude")
  [ -n "$san_exclude_re" ] && san_args+=(-E "$san_exclude_re")
  # third-party process-lifetime caches (fontconfig) are not leaks of ours
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
  ctest --preset sanitize -j"$jobs" "${san_args[@]}" 2>&1 | tee "$log"
  summary+=("sanitize $(count_tests "$log") tests;")
fi

# 3. fuzzing
if [ "${SCARP_SKIP_FUZZ:-0}" != 1 ]; then
  stage "fuzz build"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j"$jobs" --target scarp_fuzz  # the fuzz targets only
  stage "fuzzing"
  artifacts=$PWD/build/fuzz/artifacts
  failed=0
  for src in fuzz/*.cpp; do
    name=$(basename "$src" .cpp)
    bin=$PWD/build/fuzz/$name
    work=$(mktemp -d)
    mkdir -p "$work/corpus"
    [ -d "fuzz/corpus/$name" ] && cp -r "fuzz/corpus/$name/." "$work/corpus/"
    case $name in  # about a minute each on the CI machine
      fuzz_csv) runs=400000 ;;
      fuzz_checkpoint) runs=150000 ;;
      *) runs=150000 ;;
    esac
    runs=${SCARP_FUZZ_RUNS:-$runs}
    set +e
    (cd "$work" && "$bin" -seed="$fuzz_seed" -runs="$runs" -max_total_time="$fuzz_seconds" \
                          -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 corpus >fuzz.log 2>&1)
    rc=$?
    set -e
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -1)
    if [ "$rc" -ne 0 ]; then
      failed=1
      mkdir -p "$artifacts"
      cp "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* "$artifacts/" 2>/dev/null || true
      echo "fuzz: $name FAILED (exit $rc) after ${execs:-?} executions; log tail:" >&2
      tail -n 60 "$work/fuzz.log" >&2
      echo "fuzz: reproducer(s) in $artifacts; rerun with: $bin <file>" >&2
      summary+=("$name CRASHED;")
    else
      secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$work/fuzz.log" | tail -1)
      echo "fuzz: $name: ${execs:-?} executions (seed $fuzz_seed) in ${secs:-?} s, no crash" >&2
      summary+=("$name ${execs:-?} execs seed $fuzz_seed;")
    fi
    rm -rf "$work"
  done
  [ "$failed" -eq 0 ]
fi
rm -f "$log"
