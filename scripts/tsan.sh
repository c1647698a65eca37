#!/usr/bin/env bash
# The [threads] test cases (tests/cpp/test_threads.cpp: threads sharing one Model and Stance with
# their own workspaces, and the batch calls' worker threads) under ThreadSanitizer; the last stage
# of scripts/test.sh. It compiles the library once more with -fsanitize=thread: ccache cannot reuse
# the other builds' objects, only this build's from earlier runs.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$PWD" CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}" \
    CCACHE_NOHASHDIR=1  # -g: the objects of a checkout elsewhere are reused (see scripts/test.sh)
fi
cmake -S . -B build/tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDBM_SANITIZE_THREAD=ON -DDBM_BUILD_TESTS=ON \
  -DDBM_BUILD_BENCHMARKS=OFF -DDBM_BUILD_PYTHON=OFF >/dev/null
cmake --build build/tsan -j"$jobs" --target dbm_thread_tests
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build/tsan/tests/dbm_thread_tests "[threads]"
echo "ThreadSanitizer: no data race in the [threads] cases"
