#pragma once
// Lawson-Hanson non-negative least squares, used by the tests as an independent oracle:
// a wrench is a sum of forces inside the friction pyramids exactly when min |G a - w| over
// a >= 0 is zero.
#include <Eigen/Dense>
#include <limits>
#include <vector>

namespace dbm::test {

inline Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int maxIterations = 2000) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<char> passive(static_cast<std::size_t>(n), 0), blocked(static_cast<std::size_t>(n), 0);
  const double tol = 1e-14 * std::max(1.0, A.norm()) * std::max(1.0, b.norm());
  for (int it = 0; it < maxIterations; ++it) {
    const Eigen::VectorXd gradient = A.transpose() * (b - A * x);
    Eigen::Index entering = -1;
    double bestValue = tol;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[j] && !blocked[j] && gradient(j) > bestValue) bestValue = gradient(j), entering = j;
    if (entering < 0) break;
    passive[entering] = 1;
    bool first = true;
    for (int inner = 0; inner < maxIterations; ++inner) {
      std::vector<Eigen::Index> idx;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j]) idx.push_back(j);
      Eigen::MatrixXd Ap(A.rows(), static_cast<Eigen::Index>(idx.size()));
      for (std::size_t k = 0; k < idx.size(); ++k) Ap.col(static_cast<Eigen::Index>(k)) = A.col(idx[k]);
      const Eigen::VectorXd z = Ap.colPivHouseholderQr().solve(b);
      if (z.minCoeff() > 0) {
        for (std::size_t k = 0; k < idx.size(); ++k) x(idx[k]) = z(static_cast<Eigen::Index>(k));
        std::fill(blocked.begin(), blocked.end(), 0);
        break;
      }
      // Rounding can make the entering column useless at once; skip it until progress is made.
      const auto pos = std::find(idx.begin(), idx.end(), entering) - idx.begin();
      if (first && z(pos) <= 0) {
        passive[entering] = 0;
        blocked[entering] = 1;
        break;
      }
      first = false;
      double alpha = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const double zk = z(static_cast<Eigen::Index>(k));
        if (zk <= 0) alpha = std::min(alpha, x(idx[k]) / (x(idx[k]) - zk));
      }
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const Eigen::Index j = idx[k];
        x(j) += alpha * (z(static_cast<Eigen::Index>(k)) - x(j));
        if (x(j) <= 1e-300) passive[j] = 0, x(j) = 0.0;
      }
    }
  }
  return x;
}

}  // namespace dbm::test
