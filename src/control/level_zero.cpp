#include "level_zero.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::control::detail {

void LevelZero::allocate(const Sizes& sizes, bool floating_base) {
  sizes_ = sizes;
  unactuated_ = floating_base ? 6 : 0;
  const int ny = sizes.nv + sizes.nf, rows = unactuated_ + sizes.nf;
  Mt_.setZero(ny, rows);
  m_.setZero(rows);
  tau_.setZero(std::min(rows, ny));
  normsUpdated_.setZero(ny);
  normsDirect_.setZero(ny);
  v_.setZero(std::max(rows, 1));
  w_.setZero(ny);
  perm_.setZero(ny);
  z_.setZero(std::max(rows, ny));
  y0_.setZero(ny);
  x0_.setZero(sizes.nx());
  // The full-rank shapes; compute() resizes them when the rank says otherwise.
  const int d = std::max(ny - rows, 0);
  Xt_.setZero(d, std::min(rows, ny));
  N_.setZero(ny, d);
  phi_.setZero(sizes.nx(), d);
}

void LevelZero::factorize(double rankTolerance) {
  // M is Mt_'s transpose: M's column j is Mt_'s row j, M's row i its column i.
  const int cols = static_cast<int>(Mt_.rows()), rows = static_cast<int>(Mt_.cols());
  const int size = std::min(rows, cols);
  auto& T = Mt_;
  for (int j = 0; j < cols; ++j) perm_[j] = j;
  normsDirect_ = T.rowwise().norm();
  normsUpdated_ = normsDirect_;
  const double eps = std::numeric_limits<double>::epsilon();
  const double helper = std::pow(normsUpdated_.maxCoeff() * eps, 2) / rows;
  const double downdateThreshold = std::sqrt(eps);
  int nonzeroPivots = size;
  double maxPivot = 0.0;
  for (int k = 0; k < size; ++k) {
    Eigen::Index biggest = 0;
    const double biggestNorm = normsUpdated_.tail(cols - k).maxCoeff(&biggest);
    biggest += k;
    if (nonzeroPivots == size && biggestNorm * biggestNorm < helper * (rows - k)) nonzeroPivots = k;
    if (biggest != k) {
      T.row(k).swap(T.row(biggest));
      std::swap(normsUpdated_[k], normsUpdated_[biggest]);
      std::swap(normsDirect_[k], normsDirect_[biggest]);
      std::swap(perm_[k], perm_[biggest]);
    }
    // The reflector of M(k:, k) = T(k, k:) (Eigen's makeHouseholderInPlace), v = [1; essential].
    const int length = rows - k, below = length - 1;
    auto v = v_.head(length);
    v = T.row(k).segment(k, length).transpose();
    const double c0 = v[0];
    const double tailSq = below > 0 ? v.tail(below).squaredNorm() : 0.0;
    double tau = 0.0, beta = c0;
    if (tailSq > std::numeric_limits<double>::min()) {
      beta = std::sqrt(c0 * c0 + tailSq);
      if (c0 >= 0.0) beta = -beta;
      v.tail(below) /= c0 - beta;
      tau = (beta - c0) / beta;
    } else if (below > 0) {
      v.tail(below).setZero();
    }
    v[0] = 1.0;
    tau_[k] = tau;
    T(k, k) = beta;
    if (below > 0) T.row(k).segment(k + 1, below) = v.tail(below).transpose();
    maxPivot = std::max(maxPivot, std::abs(beta));
    const int trailing = cols - k - 1;
    if (trailing == 0) continue;
    // M(k:, k+1:) -= tau v (v' M(k:, k+1:)), on the transpose: w = T(k+1:, k:) v, then
    // T(k+1:, k:) -= tau w v'.
    auto block = T.block(k + 1, k, trailing, length);
    if (tau != 0.0) {
      auto w = w_.head(trailing);
      w.noalias() = block * v;
      w *= tau;
      block.noalias() -= w * v.transpose();
    }
    // Norm downdating (LAPACK's xGEQP3, as Eigen does it), from R's new row M(k, j) = T(j, k).
    for (int j = k + 1; j < cols; ++j) {
      if (normsUpdated_[j] == 0.0) continue;
      double t = std::abs(T(j, k)) / normsUpdated_[j];
      t = std::max(0.0, (1.0 + t) * (1.0 - t));
      const double ratio = normsUpdated_[j] / normsDirect_[j];
      if (t * ratio * ratio <= downdateThreshold) {
        normsDirect_[j] = below > 0 ? T.row(j).segment(k + 1, below).norm() : 0.0;
        normsUpdated_[j] = normsDirect_[j];
      } else {
        normsUpdated_[j] *= std::sqrt(t);
      }
    }
  }
  const double threshold = maxPivot * rankTolerance;
  rank_ = 0;
  for (int i = 0; i < nonzeroPivots; ++i) rank_ += std::abs(T(i, i)) > threshold;
}

void LevelZero::compute(const Eigen::MatrixXd& H, const Eigen::VectorXd& h0, const Eigen::MatrixXd& Jbar,
                        const Eigen::VectorXd& jbarDotV, double rankTolerance) {
  const int nv = sizes_.nv, na = sizes_.na, nf = sizes_.nf, ny = nv + nf, u = unactuated_;
  const int rows = u + nf;
  // M' = [H_u'  Jbar'; -Jbar_u  0] (H is symmetric, so H_u' = H's first u columns).
  Mt_.topLeftCorner(nv, u) = H.leftCols(u);
  Mt_.topRightCorner(nv, nf) = Jbar.transpose();
  Mt_.bottomLeftCorner(nf, u) = -Jbar.leftCols(u);
  Mt_.bottomRightCorner(nf, nf).setZero();
  m_.head(u) = -h0.head(u);
  m_.tail(nf) = -jbarDotV;

  int rank = 0;
  if (rows > 0) {
    factorize(rankTolerance);
    rank = rank_;
  }
  const int d = ny - rank;
  if (N_.cols() != d || Xt_.cols() != rank) {
    Xt_.resize(d, rank);
    N_.resize(ny, d);
    phi_.resize(sizes_.nx(), d);
  }
  const Eigen::MatrixXd& T = Mt_;  // R(i, j) = T(j, i) for i <= j; reflector k's essential part T(k, k+1:)

  // Particular solution: z = [R11^-1 (Q'm)_1..r; 0], y0 = P z.
  z_.setZero();
  if (rank > 0) {
    auto qm = z_.head(rows);
    qm = m_;
    for (int k = 0; k < static_cast<int>(tau_.size()); ++k) {  // Q' m = H_{k} ... H_0 m
      const int below = rows - k - 1;
      const double t = tau_[k];
      if (t == 0.0) continue;
      double w = qm[k];
      if (below > 0) w += T.row(k).segment(k + 1, below).dot(qm.tail(below).transpose());
      w *= t;
      qm[k] -= w;
      if (below > 0) qm.tail(below) -= w * T.row(k).segment(k + 1, below).transpose();
    }
    z_.segment(rank, ny - rank).setZero();
    // R11 z = b by back substitution: z_c = (b_c - R(c, c+1:r) z(c+1:r)) / R(c, c), R's row c
    // being T's contiguous column c.
    for (int c = rank - 1; c >= 0; --c) {
      double s = z_[c];
      if (c + 1 < rank) s -= T.col(c).segment(c + 1, rank - c - 1).dot(z_.segment(c + 1, rank - c - 1));
      z_[c] = s / T(c, c);
    }
  }
  if (rows == 0) {  // a fixed base without contacts: y is free
    y0_.setZero();
    N_.setIdentity();
  } else {
    for (int i = 0; i < ny; ++i) y0_[perm_[i]] = i < rank ? z_[i] : 0.0;
  }

  // Null-space basis N = P [-R11^-1 R12; I]: X' = -(R11^-1 R12)' solves X' R11' = -R12', column
  // by column from the last (R11' is lower triangular; R12's row c is T(r:, c)).
  if (rows > 0 && d > 0) {
    for (int c = rank - 1; c >= 0; --c) {
      auto x = Xt_.col(c);
      x = -T.col(c).tail(d);
      for (int i = c + 1; i < rank; ++i) x -= T(i, c) * Xt_.col(i);
      x /= T(c, c);
    }
    for (int i = 0; i < rank; ++i) N_.row(perm_[i]) = Xt_.col(i).transpose();
    for (int i = rank; i < ny; ++i) {
      N_.row(perm_[i]).setZero();
      N_(perm_[i], i - rank) = 1.0;
    }
  }

  // x = T y + t: qdd = y_q, tau = H_a y_q + h0_a - Jbar_a' y_F, F = y_F.
  const auto Ha = H.bottomRows(na);
  const auto JaT = Jbar.rightCols(na).transpose();
  phi_.topRows(nv) = N_.topRows(nv);
  phi_.bottomRows(nf) = N_.bottomRows(nf);
  phi_.middleRows(nv, na).noalias() = Ha * N_.topRows(nv);
  phi_.middleRows(nv, na).noalias() -= JaT * N_.bottomRows(nf);
  x0_.head(nv) = y0_.head(nv);
  x0_.tail(nf) = y0_.tail(nf);
  x0_.segment(nv, na) = h0.tail(na);
  x0_.segment(nv, na).noalias() += Ha * y0_.head(nv);
  x0_.segment(nv, na).noalias() -= JaT * y0_.tail(nf);
}

}  // namespace dbm::control::detail
