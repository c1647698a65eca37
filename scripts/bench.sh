#!/usr/bin/env bash
# Builds the Release benchmarks and runs every benchmark beside its peer, in one run:
#   bash scripts/bench.sh            (after scripts/install.sh; results also in build/bench/)
# The machine is shared and noisy: every table quotes medians, and peers run interleaved or
# back to back with dbm so that both see the same load.
set -euo pipefail
cd "$(dirname "$0")/.."
py=.venv/bin/python
out=build/bench
mkdir -p "$out"
# The Python comparisons import dynbal from this same build (not .venv's installed copy, which
# may be older), so that C++ and Python numbers come from one build of the working tree.
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DDBM_BUILD_TESTS=OFF -DDBM_BUILD_PYTHON=ON \
  -DPython_EXECUTABLE="$PWD/.venv/bin/python" -Dpybind11_DIR="$(.venv/bin/python -m pybind11 --cmakedir)" >/dev/null
cmake --build build/release -j"${JOBS:-2}"
export PYTHONPATH="$PWD/build/release/python"
bench() { "build/release/benchmarks/$1" --benchmark_repetitions=9 --benchmark_report_aggregates_only=true \
  --benchmark_filter="${2:-.}" 2>/dev/null | grep -E "_median|^Benchmark|^-|^qpOASES" ; }

echo "## DBM construction (C++) and composite assembly"; bench bench_dbm "Qhull|Composite" | tee "$out/bench_dbm.txt"
echo "## DBM: dynbal vs pycddlib";                        $py benchmarks/compare_dbm_cdd.py --repeats 11 | tee "$out/compare_dbm_cdd.md"
# C++ against C++ (bench_dynamics_pinocchio is built when the pin wheel is found), Python against Python.
echo "## Dynamics: dbm vs Pinocchio";                     $py benchmarks/compare_dynamics_pinocchio.py --bench-dir build/release/benchmarks | tee "$out/compare_dynamics.md"
echo "## QP solver (C++)";                                bench bench_qp | tee "$out/bench_qp.txt"
if [ -x build/release/benchmarks/bench_qpoases ]; then  # built only when qpOASES (cmeel-qpoases) is found
  echo "## QP solver vs qpOASES (C++)";                   bench bench_qpoases | tee "$out/bench_qpoases.txt"
fi
echo "## QP solver vs daqp, quadprog, proxsuite";         $py benchmarks/compare_qp.py --repeat 100 | tee "$out/compare_qp.md"
echo "## Motion feasibility (C++)";                       bench bench_feasibility | tee "$out/bench_feasibility.txt"
echo "## Motion feasibility vs double description";       $py benchmarks/compare_feasibility.py --repeats 9 | tee "$out/compare_feasibility.md"
echo "## Whole-body controller tick (C++)";                  bench bench_control | tee "$out/bench_control.txt"
echo "## Controller tick vs daqp's hierarchical mode";       $py benchmarks/compare_control.py | tee "$out/compare_control.md"
echo "## Posture generator and planner (C++)";               bench bench_planning | tee "$out/bench_planning.txt"
echo "## Posture generator vs scipy SLSQP";                  $py benchmarks/compare_planning.py --repeats 3 | tee "$out/compare_planning.md"
echo "## Controller worst case (100k randomised ticks)";     $py benchmarks/control_worst_case.py --out "$out/control_worst_case" | tail -12 | tee "$out/control_worst_case.json"
