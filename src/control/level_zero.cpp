#include "level_zero.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::control::detail {

void LevelZero::allocate(const Sizes& sizes, bool floating_base) {
  sizes_ = sizes;
  unactuated_ = floating_base ? 6 : 0;
  const int ny = sizes.nv + sizes.nf, rows = unactuated_ + sizes.nf;
  M_.setZero(rows, ny);
  m_.setZero(rows);
  tau_.setZero(std::min(rows, ny));
  normsUpdated_.setZero(ny);
  normsDirect_.setZero(ny);
  perm_.setZero(ny);
  z_.setZero(std::max(rows, ny));
  y0_.setZero(ny);
  x0_.setZero(sizes.nx());
  // The full-rank shapes; compute() resizes them when the rank says otherwise.
  const int d = std::max(ny - rows, 0);
  X_.setZero(std::min(rows, ny), d);
  N_.setZero(ny, d);
  phi_.setZero(sizes.nx(), d);
}

void LevelZero::factorize(double rankTolerance) {
  const int rows = static_cast<int>(M_.rows()), cols = static_cast<int>(M_.cols());
  const int size = std::min(rows, cols);
  auto& A = M_;
  for (int j = 0; j < cols; ++j) {
    perm_[j] = j;
    normsDirect_[j] = A.col(j).norm();
    normsUpdated_[j] = normsDirect_[j];
  }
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
      A.col(k).swap(A.col(biggest));
      std::swap(normsUpdated_[k], normsUpdated_[biggest]);
      std::swap(normsDirect_[k], normsDirect_[biggest]);
      std::swap(perm_[k], perm_[biggest]);
    }
    // The reflector of A(k:, k) (Eigen's makeHouseholderInPlace).
    const int below = rows - k - 1;
    auto essential = A.col(k).tail(below);
    const double c0 = A(k, k);
    const double tailSq = below > 0 ? essential.squaredNorm() : 0.0;
    double tau = 0.0, beta = c0;
    if (tailSq > std::numeric_limits<double>::min()) {
      beta = std::sqrt(c0 * c0 + tailSq);
      if (c0 >= 0.0) beta = -beta;
      essential /= c0 - beta;
      tau = (beta - c0) / beta;
    } else if (below > 0) {
      essential.setZero();
    }
    tau_[k] = tau;
    A(k, k) = beta;
    maxPivot = std::max(maxPivot, std::abs(beta));
    for (int j = k + 1; j < cols; ++j) {
      auto column = A.col(j);
      if (tau != 0.0) {
        double w = column[k];
        if (below > 0) w += essential.dot(column.tail(below));
        w *= tau;
        column[k] -= w;
        if (below > 0) column.tail(below) -= w * essential;
      }
      // Norm downdating (LAPACK's xGEQP3, as Eigen does it).
      if (normsUpdated_[j] != 0.0) {
        double t = std::abs(column[k]) / normsUpdated_[j];
        t = std::max(0.0, (1.0 + t) * (1.0 - t));
        const double ratio = normsUpdated_[j] / normsDirect_[j];
        if (t * ratio * ratio <= downdateThreshold) {
          normsDirect_[j] = below > 0 ? column.tail(below).norm() : 0.0;
          normsUpdated_[j] = normsDirect_[j];
        } else {
          normsUpdated_[j] *= std::sqrt(t);
        }
      }
    }
  }
  const double threshold = maxPivot * rankTolerance;
  rank_ = 0;
  for (int i = 0; i < nonzeroPivots; ++i) rank_ += std::abs(A(i, i)) > threshold;
}

void LevelZero::compute(const Eigen::MatrixXd& H, const Eigen::VectorXd& h0, const Eigen::MatrixXd& Jbar,
                        const Eigen::VectorXd& jbarDotV, double rankTolerance) {
  const int nv = sizes_.nv, na = sizes_.na, nf = sizes_.nf, ny = nv + nf, u = unactuated_;
  const int rows = u + nf;
  // M = [H_u  -Jbar_u'; Jbar  0].
  M_.topLeftCorner(u, nv) = H.topRows(u);
  M_.topRightCorner(u, nf) = -Jbar.leftCols(u).transpose();
  M_.bottomLeftCorner(nf, nv) = Jbar;
  M_.bottomRightCorner(nf, nf).setZero();
  m_.head(u) = -h0.head(u);
  m_.tail(nf) = -jbarDotV;

  int rank = 0;
  if (rows > 0) {
    factorize(rankTolerance);
    rank = rank_;
  }
  const int d = ny - rank;
  if (N_.cols() != d || X_.rows() != rank) {
    X_.resize(rank, d);
    N_.resize(ny, d);
    phi_.resize(sizes_.nx(), d);
  }
  const Eigen::MatrixXd& R = M_;  // R in the upper triangle, the reflectors below
  // R11^-1 applied to the columns of v (rank entries), by back substitution over R's columns.
  auto backSubstitute = [&](auto&& v) {
    for (int c = rank - 1; c >= 0; --c) {
      const double value = v[c] / R(c, c);
      v[c] = value;
      if (c > 0) v.head(c) -= value * R.col(c).head(c);
    }
  };

  // Particular solution: z = [R11^-1 (Q'm)_1..r; 0], y0 = P z.
  z_.setZero();
  if (rank > 0) {
    auto qm = z_.head(rows);
    qm = m_;
    const Eigen::VectorXd& tau = tau_;
    for (int k = 0; k < static_cast<int>(tau.size()); ++k) {  // Q' m = H_{k} ... H_0 m
      const int below = rows - k - 1;
      const double t = tau[k];
      if (t == 0.0) continue;
      double w = qm[k];
      if (below > 0) w += R.col(k).tail(below).dot(qm.tail(below));
      w *= t;
      qm[k] -= w;
      if (below > 0) qm.tail(below) -= w * R.col(k).tail(below);
    }
    z_.segment(rank, ny - rank).setZero();
    backSubstitute(z_.head(rank));
  }
  if (rows == 0) {  // a fixed base without contacts: y is free
    y0_.setZero();
    N_.setIdentity();
  }
  const Eigen::VectorXi& perm = perm_;
  if (rows > 0)
    for (int i = 0; i < ny; ++i) y0_[perm[i]] = i < rank ? z_[i] : 0.0;

  // Null-space basis N = P [-R11^-1 R12; I].
  if (rows > 0 && d > 0) {
    X_ = -R.block(0, rank, rank, d);
    for (int j = 0; j < d; ++j) backSubstitute(X_.col(j));
    for (int i = 0; i < rank; ++i) N_.row(perm[i]) = X_.row(i);
    for (int i = rank; i < ny; ++i) {
      N_.row(perm[i]).setZero();
      N_(perm[i], i - rank) = 1.0;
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
