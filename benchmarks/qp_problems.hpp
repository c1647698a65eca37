#pragma once
// The QPs of bench_qp.cpp and bench_qpoases.cpp (one generator, so that both time the same
// problems): QPs of the whole-body controller's size, and sequences of consecutive, slightly
// changed ones (g and the inequality bounds drift by 1e-3 per tick, as between control ticks).
#include <benchmark/benchmark.h>

#include <dbm/qp/solver.hpp>

#include <algorithm>
#include <random>
#include <vector>

namespace dbm::bench {

struct Problem {
  Eigen::MatrixXd H, A, C;
  Eigen::VectorXd g, b, lower, upper, lb, ub;
};

// Strictly convex, feasible around a random x0 with a mix of tight and loose rows, so that about
// a third of the inequalities end up active (as for contact and torque limits).
inline Problem makeProblem(int n, int ne, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> width(0.05, 1.0);
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = normal(rng);
    return M;
  };
  Problem p;
  const Eigen::MatrixXd F = randn(n, n);
  p.H = F * F.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g = 5.0 * randn(n, 1);
  const Eigen::VectorXd x0 = randn(n, 1);
  p.A = randn(ne, n);
  p.b = p.A * x0;
  p.C = randn(m, n);
  p.lower = p.C * x0;
  p.upper = p.lower;
  for (int i = 0; i < m; ++i) {
    p.lower(i) -= width(rng);
    p.upper(i) += width(rng);
  }
  p.lb = x0.array() - 2.0;
  p.ub = x0.array() + 2.0;
  return p;
}

// Ticks per sequence; the benchmarks cycle through it.
constexpr int kSequenceLength = 64;

// A sequence of ticks: each problem is the previous one with g and the bounds nudged (and, with
// newMatrices, also every entry of H, A and C, which makes each warm start re-add its active set
// instead of keeping the previous factorisation).
inline std::vector<Problem> makeSequence(int n, int ne, int m, int length, bool newMatrices = false) {
  std::vector<Problem> seq{makeProblem(n, ne, m, 1234u + n + ne + m)};
  std::mt19937 rng(99);
  std::normal_distribution<double> normal(0.0, 1e-3);
  for (int k = 1; k < length; ++k) {
    Problem p = seq.back();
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

// dbm::QPSolver through a sequence, cold or warm from the previous tick; benchmark arguments
// (n, n_eq, n_ineq).
inline void solveSequence(benchmark::State& state, bool warm, bool newMatrices = false) {
  const int n = static_cast<int>(state.range(0)), ne = static_cast<int>(state.range(1)),
            m = static_cast<int>(state.range(2));
  const std::vector<Problem> seq = makeSequence(n, ne, m, kSequenceLength, newMatrices);
  dbm::QPSolver solver(n, ne, m);
  const Problem& first = seq.front();
  solver.solve(first.H, first.g, first.A, first.b, first.C, first.lower, first.upper, first.lb, first.ub);
  std::size_t k = 0;
  long iterations = 0, solves = 0;
  for (auto _ : state) {
    const Problem& p = seq[k];
    k = (k + 1) % seq.size();
    const dbm::QPResult& r = solver.solve(p.H, p.g, p.A, p.b, p.C, p.lower, p.upper, p.lb, p.ub,
                                          warm ? dbm::QPStart::Warm : dbm::QPStart::Cold);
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
