#!/usr/bin/env bash
# Installs everything, lints (scripts/lint.sh: formatting, naming, ruff, stubtest), then runs every
# test: the C++ Catch2 suite, the find_package consumers (shared and static libdbm), the pytest
# suite, the colcon build, the C++ suite again under ASan + UBSan, the libFuzzer harnesses of
# tests/fuzz (scripts/fuzz.sh, a clang-14 build), and the [threads] cases under ThreadSanitizer
# (scripts/tsan.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
root=$PWD
jobs=${JOBS:-2}
# ccache (installed by install.sh) makes a rebuild of unchanged sources cheap: the builds below
# share most translation units with earlier runs on this machine. The sanitizer builds compile
# with -g, for which ccache hashes the working directory unless told not to (CCACHE_NOHASHDIR):
# without it, a checkout in a new place would rebuild them all.
if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_BASEDIR="$root" CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}" \
    CCACHE_NOHASHDIR=1
fi

echo "==> lint"
JOBS=$jobs bash scripts/lint.sh

echo "==> C++ build (Release) and ctest"
# Tests and benchmarks on explicitly: scripts/bench.sh configures the same directory without tests.
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=ON -DDBM_BUILD_BENCHMARKS=ON \
  -DDBM_PYTHON="$root/.venv/bin/python" >/dev/null
cmake --build build/release -j"$jobs"
ctest --test-dir build/release -j"$jobs" --output-on-failure --no-tests=error

echo "==> colcon build in a ROS 2-style workspace"
ws=build/colcon_ws
rm -rf "$ws" && mkdir -p "$ws/src"
ln -s "$root" "$ws/src/dbm"
(cd "$ws" && colcon build --cmake-args -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=Release \
   --event-handlers console_direct- >/dev/null && test -f install/dbm/lib/cmake/dbm/dbmConfig.cmake)
echo "colcon build: ok"

echo "==> C++ tests under AddressSanitizer + UndefinedBehaviorSanitizer"
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DDBM_SANITIZE=ON -DDBM_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-O1" >/dev/null
cmake --build build/asan -j"$jobs" --target dbm_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 build/asan/tests/dbm_tests "~[slow]~[.]"

echo "==> fuzzing (libFuzzer, ASan+UBSan, ${FUZZ_SECONDS:-60} s per harness)"
JOBS=$jobs bash scripts/fuzz.sh

echo "==> the [threads] cases under ThreadSanitizer"
JOBS=$jobs bash scripts/tsan.sh
echo "all test stages passed"
