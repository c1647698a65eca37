// The dual method's range-space mode for a diagonal H + reg I = D of large dimension without
// equalities (see goldfarb_idnani.hpp): it works on the Cholesky factor R of M = N' D^-1 N,
// whose size follows the active set, where the null-space mode updates the n x n factor J.
#include "goldfarb_idnani.hpp"

#include <algorithm>
#include <cmath>

namespace dbm::detail {

void GoldfarbIdnani::computeRange(const DenseProblem& p, int id, int sign) {
  // hn = D^-1 n, nhn = n'D^-1 n, b = N' D^-1 n (b_k = U_k'n for an active row, sign_k hn_j for
  // an active bound), l = R^-T b (in d_'s head) and the curvature n'D^-1 n - |l|^2.
  const int q = q_;
  const double s = sign;
  const bool row = isRow(id);
  if (row) {
    rowCopy_ = p.C.row(id - neCap_).transpose();  // contiguous copy of the row
    hn_ = s * dinv_.cwiseProduct(rowCopy_);
    nhn_ = s * rowCopy_.dot(hn_);
  } else {
    const int j = id - neCap_ - mCap_;
    hn_.setZero();
    hn_(j) = s * dinv_(j);
    nhn_ = dinv_(j);
  }
  double squares = 0;
  for (int k = 0; k < q; ++k) {
    const int other = activeId_(k);
    double b;
    if (isRow(other)) {
      // U_k' n: U_k = D^-1 N_k is kept; n is the row (times sign) or e_j.
      b = row ? s * J_.col(k).dot(rowCopy_) : s * J_(id - neCap_ - mCap_, k);
    } else {
      b = activeSign_(k) * hn_(other - neCap_ - mCap_);
    }
    // Forward substitution with R' (column k of R holds row k of R'), by Eigen's vectorised dot
    // products (a plain loop's reduction stays scalar).
    const double lk = (b - R_.col(k).head(k).dot(d_.head(k))) / R_(k, k);
    d_(k) = lk;
    squares += lk * lk;
  }
  curv_ = nhn_ - squares;
}

GoldfarbIdnani::AddResult GoldfarbIdnani::addRange(int id, int sign, double multiplier) {
  if (q_ >= n_) return AddResult::Dependent;
  if (!(curv_ > kRangeDependency * nhn_)) return AddResult::Dependent;
  R_.col(q_).head(q_) = d_.head(q_);
  R_(q_, q_) = std::sqrt(curv_);
  if (isRow(id)) J_.col(q_) = hn_;  // U's column
  activeId_(q_) = id;
  activeSign_(q_) = sign;
  u_(q_) = multiplier;
  status_(id - neCap_) = sign > 0 ? kAtLower : kAtUpper;
  mask_(id - neCap_) = -kInf;
  ++q_;
  return AddResult::Added;
}

void GoldfarbIdnani::rangeDirection() {
  // z = D^-1 n - U r: the active rows' columns of U, and D^-1 e_j for the active bounds.
  z_ = hn_;
  for (int k = 0; k < q_; ++k) {
    const int id = activeId_(k);
    if (isRow(id)) {
      z_.noalias() -= r_(k) * J_.col(k);
    } else {
      const int j = id - neCap_ - mCap_;
      z_(j) -= r_(k) * activeSign_(k) * dinv_(j);
    }
  }
}

void GoldfarbIdnani::recomputeIterateRange(const DenseProblem& p, const Eigen::VectorXd& g) {
  // The KKT point of the active set taken as equalities: D x + g = N u, N'x = rhs, so
  // M u = rhs + N' D^-1 g and x = U u - D^-1 g.
  const int q = q_;
  hn_ = dinv_.cwiseProduct(g);  // D^-1 g (hn_ is free between additions)
  for (int k = 0; k < q; ++k) {
    const int id = activeId_(k);
    double v = rhs(p, id, activeSign_(k));
    if (isRow(id)) {
      v += J_.col(k).dot(g);  // U_k'g = sign_k n_k'D^-1 g
    } else {
      v += activeSign_(k) * hn_(id - neCap_ - mCap_);
    }
    work_(k) = (v - R_.col(k).head(k).dot(work_.head(k))) / R_(k, k);
  }
  // u = R^-1 w, by columns.
  u_.head(q) = work_.head(q);
  for (int c = q - 1; c >= 0; --c) {
    u_(c) /= R_(c, c);
    if (c > 0) u_.head(c) -= u_(c) * R_.col(c).head(c);
  }
  x_ = -hn_;
  for (int k = 0; k < q; ++k) {
    const int id = activeId_(k);
    if (isRow(id)) {
      x_.noalias() += u_(k) * J_.col(k);
    } else {
      const int j = id - neCap_ - mCap_;
      x_(j) += u_(k) * activeSign_(k) * dinv_(j);
    }
  }
}

void GoldfarbIdnani::leaveRangeSpace(const DenseProblem& p) {
  range_ = false;
  J0_.setZero();
  for (int i = 0; i < n_; ++i) J0_(i, i) = 1.0 / std::sqrt(p.H(i, i) + cachedReg_);
}

CoreStatus GoldfarbIdnani::mainLoopRange(const DenseProblem& p, const CoreLimits& limits, int& iterations) {
  int id = -1, sign = 0;
  double slack = 0;  // of the constraint being added: negative while violated
  while (chooseViolated(p, id, sign, slack)) {
    double newMultiplier = 0;
    computeRange(p, id, sign);  // after a removal, dropFromFactorization keeps l and curv_ current
    for (;;) {
      if (++iterations > limits.max_iterations) return CoreStatus::MaxIterations;
      if (limits.has_deadline && std::chrono::steady_clock::now() > limits.deadline) return CoreStatus::TimeLimit;
      const int qi = q_;
      backSubstituteActive(qi);  // r = R^-1 l (as in the null-space mode)
      double partial = kInf;
      const int leaving = leavingConstraint(qi, partial);
      const bool primalStep = qi < n_ && curv_ > kRangeDependency * nhn_;
      if (!primalStep) {
        if (leaving < 0) return CoreStatus::Infeasible;
        if (qi > 0) u_.head(qi) -= partial * r_.head(qi);
        newMultiplier += partial;
        dropFromFactorization(leaving);
        continue;
      }
      rangeDirection();
      const double curvature = curv_;  // n'z in exact arithmetic
      const double full = -slack / curvature;
      const double step = std::min(full, partial);
      x_.noalias() += step * z_;
      slack += step * curvature;
      if (qi > 0) u_.head(qi) -= step * r_.head(qi);
      newMultiplier += step;
      if (full <= partial) {
        addRange(id, sign, newMultiplier);
        break;
      }
      dropFromFactorization(leaving);
    }
  }
  return CoreStatus::Optimal;
}

}  // namespace dbm::detail
