#pragma once
// Shared by the warm-start tests: a random strictly convex QP, a drift of every entry,
// and the check that a warm answer is the cold one (objective, x, active set, KKT).
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "test_qp_problem.hpp"

#include <cmath>
#include <random>

namespace dbm::test {

// A strictly convex QP around a random x0.
inline QPData definiteProblem(std::mt19937& rng, int n, int ne, int m) { return randomProblem(rng, n, ne, m, n); }

// Every entry of H, A, C, g and the bounds nudged by `size` (H kept symmetric and definite).
inline void nudge(std::mt19937& rng, QPData& p, double size) {
  std::normal_distribution<double> normal(0.0, size);
  const int n = p.n();
  for (int j = 0; j < n; ++j) {
    p.g(j) += normal(rng);
    for (int i = 0; i < p.C.rows(); ++i) p.C(i, j) += normal(rng);
    for (int i = 0; i < p.A.rows(); ++i) p.A(i, j) += normal(rng);
    for (int i = 0; i <= j; ++i) p.H(i, j) = p.H(j, i) = p.H(j, i) + 0.1 * normal(rng);
  }
  p.H.diagonal().array() += size;
  for (int i = 0; i < p.C.rows(); ++i) {
    const double shift = normal(rng);
    p.lower(i) += shift;
    p.upper(i) += shift;
  }
}

inline void requireSameAnswer(const dbm::QPResult& warm, const dbm::QPResult& cold, const QPData& p) {
  REQUIRE(warm.status == cold.status);
  CHECK(warm.objective == Approx(cold.objective).epsilon(1e-9).margin(1e-9));
  CHECK((warm.x - cold.x).lpNorm<Eigen::Infinity>() <= 1e-7);
  CHECK((warm.active_set - cold.active_set).cwiseAbs().maxCoeff() == 0);
  // KKT: stationarity with the reported multipliers, their signs, feasibility.
  const Eigen::VectorXd stationarity = p.H * warm.x + p.g + p.A.transpose() * warm.y +
                                       p.C.transpose() * warm.z.head(p.C.rows()) + warm.z_box;
  CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-8 * (1.0 + p.g.lpNorm<Eigen::Infinity>()));
  for (int i = 0; i < p.C.rows(); ++i) {
    if (warm.active_set(i) == toInt(ActiveBound::AtLower)) CHECK(warm.z(i) <= 1e-12);
    if (warm.active_set(i) == toInt(ActiveBound::AtUpper)) CHECK(warm.z(i) >= -1e-12);
    if (warm.active_set(i) == toInt(ActiveBound::Inactive)) CHECK(warm.z(i) == 0.0);
  }
  if (cold.status == dbm::QPStatus::Optimal) CHECK(warm.violation <= 1e-8);
  CHECK(std::abs(warm.violation - cold.violation) <= 1e-9);
}

}  // namespace dbm::test
