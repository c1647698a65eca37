#pragma once
// Random QPs for the solver tests and benchmarks (benchmarks/qp_problems.hpp builds on this
// header), and the tests' QPProblem with the constant of a published objective.
#include <dbm/qp/problem.hpp>
#include <dbm/qp/solver.hpp>

#include <Eigen/Core>
#include <random>
#include <utility>

namespace dbm::test {

/// A QPProblem with the objective constant of a published form (QPProblem(n): no rows, no bounds).
struct QPData : dbm::QPProblem {
  double constant = 0;

  explicit QPData(int n) : QPProblem(n) {}
  QPData(dbm::QPProblem p) : QPProblem(std::move(p)) {}  // NOLINT: implicit, as the generators return one
  int n() const { return variables(); }
};

/// An r x c matrix of entries drawn from `normal`, column by column.
inline Eigen::MatrixXd randomNormal(std::mt19937& rng, std::normal_distribution<double>& normal, int r, int c) {
  Eigen::MatrixXd M(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) M(i, j) = normal(rng);
  return M;
}

/// An r x c matrix of standard normal entries.
inline Eigen::MatrixXd randomNormal(std::mt19937& rng, int r, int c) {
  std::normal_distribution<double> normal;
  return randomNormal(rng, normal, r, c);
}

/// How randomQP draws its problem.
struct RandomQPShape {
  int rankH = -1;            ///< columns of H's factor F (n when negative); at full rank H gains 0.1 I
  bool perVariable = false;  ///< H = F F' / n (eigenvalues of order 1 whatever n) instead of F F'
  double gScale = 1.0;       ///< g = gScale N(0, I)
  double minWidth = 0.1;     ///< each side of a row of C lies U(minWidth, maxWidth) from its value at x0
  double maxWidth = 2.0;
  double box = 3.0;  ///< lb = x0 - box, ub = x0 + box
};

/// A random QP around a random point x0 that satisfies every constraint: H = F F' (+ 0.1 I at
/// full rank), g, A and C standard normal (in that order, one normal stream), b = A x0, and
/// two-sided rows of C and bounds around x0 (shape's widths).
inline dbm::QPProblem randomQP(std::mt19937& rng, int n, int ne, int m, const RandomQPShape& shape = {}) {
  std::normal_distribution<double> normal;  // one stream for all the matrices
  std::uniform_real_distribution<double> width(shape.minWidth, shape.maxWidth);
  auto randn = [&](int r, int c) { return randomNormal(rng, normal, r, c); };
  const int rank = shape.rankH < 0 ? n : shape.rankH;
  dbm::QPProblem p(n, ne, m);
  const Eigen::MatrixXd F = randn(n, rank);
  p.H = F * F.transpose();
  if (shape.perVariable) p.H /= n;
  if (rank == n) p.H.diagonal().array() += 0.1;
  p.g = shape.gScale * randn(n, 1);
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
  p.lb = x0.array() - shape.box;
  p.ub = x0.array() + shape.box;
  return p;
}

/// The tests' random QP: strictly convex (rankH == n) or semi-definite, containing x0.
inline QPData randomProblem(std::mt19937& rng, int n, int ne, int m, int rankH) {
  RandomQPShape shape;
  shape.rankH = rankH;
  return randomQP(rng, n, ne, m, shape);
}

/// The tests' solve: every part of p new unless `changed` says otherwise.
inline const dbm::QPResult& run(dbm::QPSolver& s, const dbm::QPProblem& p, dbm::QPStart start = dbm::QPStart::Cold,
                                dbm::QPChange changed = dbm::QPChange::All) {
  return s.solve(p, changed, start);
}

/// H and g of sum_k (R_k x - c_k)^2, the least-squares form of many Hock-Schittkowski objectives;
/// adds c'c to the constant.
inline void setLeastSquares(QPData& p, const Eigen::MatrixXd& R, const Eigen::VectorXd& c) {
  p.H = 2.0 * R.transpose() * R;
  p.g = -2.0 * R.transpose() * c;
  p.constant = c.squaredNorm();
}

}  // namespace dbm::test
