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

constexpr double kInf = std::numeric_limits<double>::infinity();

/// H and g of sum_k (R_k x - c_k)^2, the least-squares form of many Hock-Schittkowski objectives;
/// adds c'c to the constant.
inline void setLeastSquares(QPData& p, const Eigen::MatrixXd& R, const Eigen::VectorXd& c) {
  p.H = 2.0 * R.transpose() * R;
  p.g = -2.0 * R.transpose() * c;
  p.constant = c.squaredNorm();
}

}  // namespace dbm::test
