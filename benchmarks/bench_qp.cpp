// QPSolver on QPs of the whole-body controller's size (33-60 variables, 6-40 equalities,
// 40-300 two-sided inequalities): cold solves, and warm solves of consecutive, slightly changed
// problems (g and the inequality bounds drift by 1e-3 per tick, as between control ticks).
// The problems come from qp_problems.hpp, shared with bench_qpoases.cpp.
#include "qp_problems.hpp"

namespace {

using dbm::bench::controllerSizes;
using dbm::bench::solveSequence;

void BM_QPCold(benchmark::State& state) { solveSequence(state, false); }
void BM_QPWarm(benchmark::State& state) { solveSequence(state, true); }
void BM_QPWarmNewMatrices(benchmark::State& state) { solveSequence(state, true, true); }
void BM_QPColdNewMatrices(benchmark::State& state) { solveSequence(state, false, true); }

}  // namespace

BENCHMARK(BM_QPCold)->Apply(controllerSizes);
BENCHMARK(BM_QPWarm)->Apply(controllerSizes);
BENCHMARK(BM_QPColdNewMatrices)->Apply(controllerSizes);
BENCHMARK(BM_QPWarmNewMatrices)->Apply(controllerSizes);

BENCHMARK_MAIN();
