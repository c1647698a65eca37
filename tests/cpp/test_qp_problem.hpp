#pragma once
// A QP held by value for the solver tests (missing parts are empty).
#include <Eigen/Core>
#include <limits>
#include <random>

namespace dbm::test {

struct QPData {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::MatrixXd C;
  Eigen::VectorXd lower, upper, lb, ub;
  double constant = 0;  // objective constant of the published form

  explicit QPData(int n) : H(Eigen::MatrixXd::Zero(n, n)), g(Eigen::VectorXd::Zero(n)), A(0, n), b(0), C(0, n) {}
  int n() const { return static_cast<int>(H.rows()); }
};

/// An r x c matrix of standard normal entries.
inline Eigen::MatrixXd randomNormal(std::mt19937& rng, int r, int c) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd M(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) M(i, j) = normal(rng);
  return M;
}


// A random strictly convex or semi-definite QP that contains the point x0.
inline QPData randomProblem(std::mt19937& rng, int n, int ne, int m, int rankH) {
  std::uniform_real_distribution<double> uniform(0.1, 2.0);
  const auto randn = [&](int r, int c) { return randomNormal(rng, r, c); };
  QPData p(n);
  const Eigen::MatrixXd F = randn(n, rankH);
  p.H = F * F.transpose();
  if (rankH == n) p.H.diagonal().array() += 0.1;
  p.g = randn(n, 1);
  const Eigen::VectorXd x0 = randn(n, 1);
  p.A = randn(ne, n);
  p.b = p.A * x0;
  p.C = randn(m, n);
  p.lower = p.C * x0;
  p.upper = p.lower;
  for (int i = 0; i < m; ++i) {
    p.lower(i) -= uniform(rng);
    p.upper(i) += uniform(rng);
  }
  p.lb = x0.array() - 3.0;
  p.ub = x0.array() + 3.0;
  return p;
}

/// H and g of sum_k (R_k x - c_k)^2, the least-squares form of many Hock-Schittkowski objectives;
/// adds c'c to the constant.
inline void setLeastSquares(QPData& p, const Eigen::MatrixXd& R, const Eigen::VectorXd& c) {
  p.H = 2.0 * R.transpose() * R;
  p.g = -2.0 * R.transpose() * c;
  p.constant = c.squaredNorm();
}

}  // namespace dbm::test
