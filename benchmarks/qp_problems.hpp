#pragma once
// The QPs of bench_qp.cpp and bench_qpoases.cpp (one generator, so that both time the same
// problems): QPs of the whole-body controller's size, and sequences of consecutive, slightly
// changed ones (g and the inequality bounds drift by 1e-3 per tick, as between control ticks).
#include <benchmark/benchmark.h>

#include <dbm/qp/solver.hpp>

#include "test_qp_problem.hpp"  // tests/cpp: the random QPs the solver tests use too

#include <algorithm>
#include <random>
#include <vector>

namespace dbm::bench {

// Strictly convex, feasible around a random x0 with a mix of tight and loose rows, so that about
// a third of the inequalities end up active (as for contact and torque limits).
inline dbm::QPProblem makeProblem(int n, int ne, int m, unsigned seed) {
  std::mt19937 rng(seed);
  dbm::test::RandomQPShape shape;
  shape.perVariable = true;
  shape.gScale = 5.0;
  shape.minWidth = 0.05;
  shape.maxWidth = 1.0;
  shape.box = 2.0;
  return dbm::test::randomQP(rng, n, ne, m, shape);
}

// Ticks per sequence; the benchmarks cycle through it.
constexpr int kSequenceLength = 64;

// A sequence of ticks: each problem is the previous one with g and the bounds nudged (and, with
// newMatrices, also every entry of H, A and C, which makes each warm start re-add its active set
// instead of keeping the previous factorisation).
inline std::vector<dbm::QPProblem> makeSequence(int n, int ne, int m, int length, bool newMatrices = false) {
  std::vector<dbm::QPProblem> seq{makeProblem(n, ne, m, 1234u + n + ne + m)};
  std::mt19937 rng(99);
  std::normal_distribution<double> normal(0.0, 1e-3);
  for (int k = 1; k < length; ++k) {
    dbm::QPProblem p = seq.back();
    for (int i = 0; i < n; ++i) p.g(i) += normal(rng);
    for (int i = 0; i < m; ++i) {
      const double shift = normal(rng);
      p.lower(i) += shift;
      p.upper(i) += shift;
    }
    if (newMatrices) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < m; ++i) p.C(i, j) += normal(rng);
        for (int i = 0; i < ne; ++i) p.A(i, j) += normal(rng);
        for (int i = 0; i <= j; ++i) p.H(i, j) = p.H(j, i) = p.H(j, i) + 0.1 * normal(rng);
      }
      p.H.diagonal().array() += 1e-4;  // stays definite
    }
    seq.push_back(p);
  }
  return seq;
}

// What changes from one tick of makeSequence to the next.
inline dbm::QPChange sequenceChange(bool newMatrices) {
  return newMatrices ? dbm::QPChange::All : dbm::QPChange::G | dbm::QPChange::Bounds;
}

// dbm::QPSolver through a sequence, cold or warm from the previous tick; benchmark arguments
// (n, n_eq, n_ineq).
inline void solveSequence(benchmark::State& state, bool warm, bool newMatrices = false) {
  const int n = static_cast<int>(state.range(0)), ne = static_cast<int>(state.range(1)),
            m = static_cast<int>(state.range(2));
  const std::vector<dbm::QPProblem> seq = makeSequence(n, ne, m, kSequenceLength, newMatrices);
  dbm::QPSolver solver(n, ne, m);
  solver.solve(seq.front(), dbm::QPChange::All);
  const dbm::QPChange changed = sequenceChange(newMatrices);
  std::size_t k = 0;
  long iterations = 0, solves = 0;
  for (auto _ : state) {
    const dbm::QPProblem& p = seq[k];
    k = (k + 1) % seq.size();
    const dbm::QPResult& r = solver.solve(p, changed, warm ? dbm::QPStart::Warm : dbm::QPStart::Cold);
    if (r.status != dbm::QPStatus::Optimal) state.SkipWithError("not optimal");
    benchmark::DoNotOptimize(r.x.data());
    iterations += r.iterations;
    ++solves;
  }
  state.counters["iterations"] = static_cast<double>(iterations) / std::max(1L, solves);
}

// (n, n_eq, n_ineq) of the whole-body controller's QPs.
constexpr int kControllerSizes[][3] = {{33, 6, 40}, {45, 20, 150}, {60, 40, 300}, {60, 18, 200}};

inline void reportSettings(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "n_eq", "n_ineq"});
  b->Repetitions(5)->ReportAggregatesOnly(true);
  b->Unit(benchmark::kMicrosecond);
}

inline void controllerSizes(benchmark::internal::Benchmark* b) {
  for (const auto& s : kControllerSizes) b->Args({s[0], s[1], s[2]});
  reportSettings(b);
}

}  // namespace dbm::bench
