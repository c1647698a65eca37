#include "equality_basis.hpp"

#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <utility>

namespace dbm::qp_detail {

namespace {
// Applies the reflector I - tau v v' (v = [1; essential]) to each column of B from the left:
// per column one dot product and one axpy over contiguous memory, which at these sizes beats
// Eigen's applyHouseholderOnTheLeft (a gemv into a workspace plus a rank-1 update).
template <typename Block, typename Essential>
void reflectColumns(Block&& B, const Essential& essential, double tau) {
  if (tau == 0.0) return;
  const int len = static_cast<int>(essential.size());
  for (int j = 0; j < B.cols(); ++j) {
    auto col = B.col(j);
    const double t = tau * (col(0) + essential.dot(col.tail(len)));
    col(0) -= t;
    col.tail(len).noalias() -= t * essential;
  }
}
}  // namespace

void EqualityBasis::allocate(int n, int neCap) {
  n_ = n;
  ne_ = rank_ = 0;
  qr_.setZero(n, neCap);
  tau_.setZero(neCap);
  norm0_.setZero(neCap);
  norm2_.setZero(neCap);
  exact2_.setZero(neCap);
  perm_.setZero(neCap);
  work_.setZero(std::max(n, neCap) + 1);
  v_.setZero(n);
  Z_.setZero(n, n);
}

void EqualityBasis::compute(const Eigen::MatrixXd& At, int ne, double dependencyTolerance) {
  const int n = n_;
  ne_ = ne;
  rank_ = 0;
  if (ne > 0) qr_.leftCols(ne) = At.leftCols(ne);
  for (int k = 0; k < ne; ++k) {
    perm_(k) = k;
    norm2_(k) = exact2_(k) = qr_.col(k).squaredNorm();
    norm0_(k) = std::sqrt(norm2_(k));
  }
  const int steps = std::min(n, ne);
  for (int k = 0; k < steps; ++k) {
    // The remaining row furthest from the span of the rows taken, relative to its norm.
    int best = -1;
    double bestRatio = 0;
    for (int j = k; j < ne; ++j) {
      if (!(norm0_(j) > 0)) continue;
      const double ratio = std::sqrt(std::max(norm2_(j), 0.0)) / norm0_(j);
      if (ratio > bestRatio) {
        bestRatio = ratio;
        best = j;
      }
    }
    if (best < 0 || bestRatio <= dependencyTolerance) break;
    if (best != k) {
      qr_.col(k).swap(qr_.col(best));
      std::swap(perm_(k), perm_(best));
      std::swap(norm0_(k), norm0_(best));
      std::swap(norm2_(k), norm2_(best));
      std::swap(exact2_(k), exact2_(best));
    }
    double beta = 0;
    qr_.col(k).tail(n - k).makeHouseholderInPlace(tau_(k), beta);
    qr_(k, k) = beta;
    const int rest = ne - k - 1;
    if (rest > 0) {
      reflectColumns(qr_.block(k, k + 1, n - k, rest), qr_.col(k).tail(n - k - 1), tau_(k));
      // Downdate the distances; recompute one exactly once it has lost most of its digits.
      for (int j = k + 1; j < ne; ++j) {
        norm2_(j) -= qr_(k, j) * qr_(k, j);
        if (norm2_(j) <= 0.01 * exact2_(j)) norm2_(j) = exact2_(j) = qr_.col(j).tail(n - k - 1).squaredNorm();
      }
    }
    ++rank_;
  }
  // Z = Q [0; I]: the reflectors applied, last first, to the trailing columns of the identity.
  const int nr = n - rank_;
  Z_.leftCols(nr).setZero();
  Z_.bottomLeftCorner(nr, nr).setIdentity();
  for (int k = rank_ - 1; k >= 0; --k)
    reflectColumns(Z_.block(k, 0, n - k, nr), qr_.col(k).tail(n - k - 1), tau_(k));
}

void EqualityBasis::applyQ(Eigen::VectorXd& v) {
  for (int k = rank_ - 1; k >= 0; --k)
    reflectColumns(v.tail(n_ - k), qr_.col(k).tail(n_ - k - 1), tau_(k));
}

void EqualityBasis::applyQt(Eigen::VectorXd& v) {
  for (int k = 0; k < rank_; ++k)
    reflectColumns(v.tail(n_ - k), qr_.col(k).tail(n_ - k - 1), tau_(k));
}

void EqualityBasis::particular(const Eigen::VectorXd& b, Eigen::VectorXd& xp) {
  // The independent rows read R11' (Q1' x) = b_P: forward substitution, then x = Q [y; 0].
  xp.setZero();
  for (int i = 0; i < rank_; ++i) {
    double s = b(perm_(i));
    for (int k = 0; k < i; ++k) s -= qr_(k, i) * xp(k);
    xp(i) = s / qr_(i, i);
  }
  applyQ(xp);
}

void EqualityBasis::solveTransposed(const Eigen::VectorXd& s, Eigen::VectorXd& u) {
  // A' P = Q1 R11 on the independent rows: R11 u_P = Q1' s by back substitution.
  v_ = s;
  applyQt(v_);
  u.head(ne_).setZero();
  for (int i = rank_ - 1; i >= 0; --i) {
    double t = v_(i);
    for (int k = i + 1; k < rank_; ++k) t -= qr_(i, k) * v_(k);
    v_(i) = t / qr_(i, i);
    u(perm_(i)) = v_(i);
  }
}

}  // namespace dbm::qp_detail
