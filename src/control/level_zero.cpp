#include "level_zero.hpp"

#include "householder.hpp"

namespace dbm::control::detail {

void LevelZero::allocate(const Sizes& sizes, bool floating_base) {
  sizes_ = sizes;
  unactuated_ = floating_base ? 6 : 0;
  const int ny = sizes.nv + sizes.nf, rows = unactuated_ + sizes.nf;
  Mt_.setZero(ny, rows);
  m_.setZero(rows);
  qr_ = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(ny, rows);
  c_.setZero(rows);
  s_.setZero(ny, 1);
  y0_.setZero(ny);
  work_.setZero(ny);
  x0_.setZero(sizes.nx());
  // The full-rank shapes; compute() resizes them when the rank says otherwise.
  const int d = ny - rows;
  N_.setZero(ny, d);
  phi_.setZero(sizes.nx(), d);
  normal_.resize(0, 0);
  trapezoid_.resize(0, 0);
}

void LevelZero::compute(const Eigen::MatrixXd& H, const Eigen::VectorXd& h0, const Eigen::MatrixXd& Jbar,
                        const Eigen::VectorXd& jbarDotV, double rankTolerance) {
  const int nv = sizes_.nv, na = sizes_.na, nf = sizes_.nf, ny = nv + nf, u = unactuated_;
  const int rows = u + nf;
  // M' = [H_u'  Jbar'; -Jbar_u  0] (H is symmetric, so H_u' = H's first u columns).
  Mt_.topLeftCorner(nv, u) = H.leftCols(u);
  Mt_.topRightCorner(nv, nf) = Jbar.transpose();
  Mt_.bottomLeftCorner(nf, u) = -Jbar.leftCols(u);
  m_.head(u) = -h0.head(u);
  m_.tail(nf) = -jbarDotV;

  int rank = 0;
  if (rows > 0) {
    qr_.setThreshold(rankTolerance);
    qr_.compute(Mt_);
    rank = static_cast<int>(qr_.rank());
  }
  const int d = ny - rank;
  if (N_.cols() != d) {
    N_.resize(ny, d);
    phi_.resize(sizes_.nx(), d);
  }

  // Particular solution y0 = Q [s; 0].
  s_.setZero();
  if (rank > 0) {
    c_.noalias() = qr_.colsPermutation().transpose() * m_;
    const auto R = qr_.matrixQR().topLeftCorner(rank, rows);
    if (rank == rows) {
      s_.col(0).head(rank) = c_;
      R.leftCols(rank).triangularView<Eigen::Upper>().transpose().solveInPlace(s_.col(0).head(rank));
    } else {
      // min |R' s - c|: R' = [R11'; R12'] has full column rank (normal equations: rare case).
      if (trapezoid_.rows() != rank) {
        trapezoid_.resize(rank, rows);
        normal_.resize(rank, rank);
      }
      trapezoid_ = R.triangularView<Eigen::Upper>();
      normal_.noalias() = trapezoid_ * trapezoid_.transpose();
      s_.col(0).head(rank).noalias() = trapezoid_ * c_;
      llt_.compute(normal_);
      llt_.solveInPlace(s_.col(0).head(rank));
    }
  }
  if (rows > 0) {
    applyQ(qr_, s_, work_);
  }
  y0_ = s_.col(0);

  // Null-space basis: the last d columns of Q.
  N_.setZero();
  N_.bottomRows(d).setIdentity();
  if (rows > 0 && d > 0) applyQ(qr_, N_, work_);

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
