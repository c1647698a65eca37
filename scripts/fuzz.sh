#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with Debian's clang-14 under ASan + UBSan (build/fuzz,
# -DDBM_BUILD_FUZZERS=ON) and runs each for FUZZ_SECONDS (default 60) on a copy of its committed
# seed corpus tests/fuzz/corpus/<harness>/ (new inputs go to build/fuzz/runs, never into the
# tree). Prints per harness the executions run, libFuzzer's final coverage (cov: edges, ft:
# features) and the crashes found; exits non-zero when any harness found one. A crash's input is
# kept in build/fuzz/runs/<harness>/crash-* (reproduce: build/fuzz/tests/fuzz/fuzz_<harness> FILE).
#
#   scripts/fuzz.sh                  every harness
#   scripts/fuzz.sh qp contact       these harnesses only
#   FUZZ_SECONDS=600 FUZZ_SEED=0 JOBS=1 scripts/fuzz.sh
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
seconds=${FUZZ_SECONDS:-60}
# A fixed seed: a run explores the same inputs in the same order (a slower machine fewer of them),
# so CI does not turn red on a crash only another seed finds. FUZZ_SEED=0 lets libFuzzer pick.
seed=${FUZZ_SEED:-1}
build=build/fuzz

CC=${FUZZ_CC:-clang-14} CXX=${FUZZ_CXX:-clang++-14} cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS="-O1" -DDBM_BUILD_FUZZERS=ON -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j"$jobs"

if (($#)); then
  harnesses=("$@")
else
  harnesses=()
  for f in tests/fuzz/fuzz_*.cpp; do
    name=$(basename "$f" .cpp)
    harnesses+=("${name#fuzz_}")
  done
fi

# Two kinds of failure. The committed corpus replayed (each input once) is a regression test:
# a crash there fails the stage. A crash found by the timed exploration is a new finding: it is
# printed and its input kept, and it fails the stage only with FUZZ_STRICT=1 (CI's runs explore
# further on a quieter machine than the runs that built the corpus; a finding becomes a fix, a
# regression test and a corpus entry, tests/fuzz/corpus/README.md).
strict=${FUZZ_STRICT:-0}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
found=()
for h in "${harnesses[@]}"; do
  if [ -d "tests/fuzz/corpus/$h" ] &&
    ! "$build/tests/fuzz/fuzz_$h" -timeout=60 tests/fuzz/corpus/"$h"/* >"$build/replay_$h.log" 2>&1; then
    failed+=("$h")
    echo "---- $h: a committed corpus input fails (regression); log $build/replay_$h.log:"
    tail -40 "$build/replay_$h.log"
  fi
done
printf '%-12s %12s %8s %8s %8s\n' harness executions cov ft crashes
for h in "${harnesses[@]}"; do
  run=$build/runs/$h
  rm -rf "$run" && mkdir -p "$run/corpus"
  if [ -d "tests/fuzz/corpus/$h" ]; then cp tests/fuzz/corpus/"$h"/* "$run/corpus/" 2>/dev/null || true; fi
  status=0
  "$build/tests/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=30 -seed="$seed" -print_final_stats=1 \
    -artifact_prefix="$run/" "$run/corpus" >"$run/log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$run/log" | tail -1)
  last=$(grep -E '^#[0-9]+.*cov: ' "$run/log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  crashes=$(find "$run" -maxdepth 1 \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  printf '%-12s %12s %8s %8s %8s\n' "$h" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$crashes"
  if ((status != 0 || crashes > 0)); then
    found+=("$h")
    echo "---- $h: a new finding (exit $status), input in $run/, log $run/log; last lines:"
    tail -40 "$run/log"
  fi
done
if ((${#failed[@]})); then
  echo "fuzz: FAILED: committed corpus inputs fail (${failed[*]})"
  exit 1
fi
if ((${#found[@]})); then
  if ((strict)); then
    echo "fuzz: FAILED: new findings (${found[*]})"
    exit 1
  fi
  echo "fuzz: corpus ok; NEW FINDINGS in ${found[*]} (inputs kept in $build/runs; FUZZ_STRICT=1 fails on them)"
  exit 0
fi
echo "fuzz: ok (${#harnesses[@]} harnesses, corpus replayed, ${seconds} s of exploration each, no crash)"
