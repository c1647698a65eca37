#include "warm_set_shortcut.hpp"

#include "goldfarb_idnani.hpp"

#include <dbm/qp/result.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace dbm::qp_detail {

void WarmSetShortcut::allocate(int n, int mCap) {
  n_ = n;
  mCap_ = mCap;
  basis_.allocate(n, n);
  Wt_.setZero(n, n);
  rhs_.setZero(n);
  index_.setZero(n);
  side_.setZero(n);
  L_.setZero(n, n);
  HZ_.setZero(n, n);
  Hr_.setZero(n, n);
  scratch_.setZero(n, n);
  xp_.setZero(n);
  x_.setZero(n);
  s_.setZero(n);
  u_.setZero(n);
  rw_.setZero(n);
  w_.setZero(n);
  cx_.setZero(mCap);
  factoredIndex_.setZero(n);
  factoredSide_.setZero(n);
  factorValid_ = false;
}

bool WarmSetShortcut::tryWarmSet(const DenseProblem& p, const Eigen::VectorXi& warm, double dependencyTolerance,
                                 double definitenessTolerance) {
  // The cheap refusals first: the rows, then H's definiteness, then the candidate itself. The
  // factorisations depend on H, A, C (p.version) and the held set only, so a later call on the
  // same matrices and set (only g, b and the bounds changed) reuses them.
  if (!gatherRows(p, warm)) return false;
  const bool reuse = factorValid_ && factoredVersion_ == p.version && sameHeldSet();
  if (!reuse) {
    factorValid_ = false;
    if (!hIsDefinite(p, definitenessTolerance)) return false;
    loadRows(p);
    basis_.compute(Wt_, held_, dependencyTolerance);
    if (basis_.rank() < held_) return false;  // dependent rows: the dual method sorts them out
    if (!factorReducedHessian(p)) return false;
    factorValid_ = true;
    factoredVersion_ = p.version;
    factoredNe_ = ne_;
    factoredHeld_ = held_;
    factoredIndex_.head(held_ - ne_) = index_.head(held_ - ne_);
    factoredSide_.head(held_ - ne_) = side_.head(held_ - ne_);
  }
  if (!minimiseOnRows(p)) return false;
  return isPrimalFeasible(p, warm) && hasDualSigns(p);
}

bool WarmSetShortcut::sameHeldSet() const {
  const int count = held_ - ne_;
  return factoredNe_ == ne_ && factoredHeld_ == held_ && factoredIndex_.head(count) == index_.head(count) &&
         factoredSide_.head(count) == side_.head(count);
}

bool WarmSetShortcut::gatherRows(const DenseProblem& p, const Eigen::VectorXi& warm) {
  ne_ = p.ne;
  held_ = ne_;
  if (ne_ > 0) rhs_.head(ne_) = p.b.head(ne_);
  for (int i = 0; i < mCap_ + n_; ++i) {
    const int side = warm(i);
    if (side == kInactive) continue;
    if (held_ == n_) return false;  // more rows than variables: a degenerate vertex
    if (i < mCap_ && i >= p.m) return false;  // a row the problem no longer has
    const double value = i < mCap_ ? (side == kAtLower ? p.lower(i) : p.upper(i))
                                   : (side == kAtLower ? p.lb(i - mCap_) : p.ub(i - mCap_));
    if (!std::isfinite(value)) return false;  // the active side has gone
    index_(held_ - ne_) = i;
    side_(held_ - ne_) = side;
    rhs_(held_) = value;
    ++held_;
  }
  return true;
}

void WarmSetShortcut::loadRows(const DenseProblem& p) {
  if (ne_ > 0) Wt_.leftCols(ne_) = p.At.leftCols(ne_);
  for (int k = ne_; k < held_; ++k) {
    const int i = index_(k - ne_);
    if (i < mCap_) {
      Wt_.col(k) = p.C.row(i).transpose();
    } else {
      Wt_.col(k).setZero();
      Wt_(i - mCap_, k) = 1.0;
    }
  }
}

bool WarmSetShortcut::hIsDefinite(const DenseProblem& p, double definitenessTolerance) {
  // The dual method's test (smallest squared pivot relative to the largest diagonal entry), on
  // H itself: with H positive definite the problem is strictly convex, and a KKT point is its
  // unique minimiser whatever the active set that produced it.
  // Right-looking Cholesky of the lower triangle by contiguous column updates (plain loops:
  // at these sizes they beat Eigen's blocked factorisation, and only the verdict is needed, so
  // it stops at the first pivot that fails).
  const int n = n_;
  L_ = p.H;
  const double maxDiag = p.H.diagonal().maxCoeff();
  if (!(maxDiag > 0)) return false;
  const double smallest = definitenessTolerance * maxDiag;
  for (int k = 0; k < n; ++k) {
    double* __restrict ck = L_.col(k).data();
    const double pivot = ck[k];
    if (!(pivot >= smallest)) return false;  // pivot = L_kk^2; NaN fails too
    const double inverse = 1.0 / std::sqrt(pivot);
    for (int i = k + 1; i < n; ++i) ck[i] *= inverse;
    for (int j = k + 1; j < n; ++j) {
      double* __restrict cj = L_.col(j).data();
      const double ljk = ck[j];
      for (int i = j; i < n; ++i) cj[i] -= ljk * ck[i];
    }
  }
  return true;
}

bool WarmSetShortcut::factorReducedHessian(const DenseProblem& p) {
  // Z'HZ for the free directions W leaves, factorised in place (its lower triangle in Hr_).
  const int free = basis_.nullity();
  if (free == 0) return true;
  basis_.multiplyByZ(p.H, n_, scratch_, HZ_);
  basis_.multiplyZt(HZ_, free, scratch_, Hr_);
  Eigen::Ref<Eigen::MatrixXd> block(Hr_.topLeftCorner(free, free));
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> inPlace(block);
  return inPlace.info() == Eigen::Success;
}

bool WarmSetShortcut::minimiseOnRows(const DenseProblem& p) {
  // x = xp + Z w with W xp = rhs and W Z = 0; w minimises the objective on that affine set:
  // (Z'HZ) w = -Z'(H xp + g), by the two triangular solves with the factor L L'.
  basis_.particular(rhs_, xp_);
  x_ = xp_;
  const int free = basis_.nullity();
  if (free > 0) {
    s_.noalias() = p.H * xp_;
    s_ += p.g;
    basis_.applyZt(s_, rw_);
    auto w = w_.head(free);
    w = -rw_.head(free);
    const auto L = Hr_.topLeftCorner(free, free).triangularView<Eigen::Lower>();
    L.solveInPlace(w);
    L.transpose().solveInPlace(w);
    basis_.addZ(w_, x_);
  }
  return x_.allFinite();
}

bool WarmSetShortcut::isPrimalFeasible(const DenseProblem& p, const Eigen::VectorXi& warm) {
  // The rows held in W hold by construction (to rounding far below the tolerance); every other
  // row and bound gets the dual method's final-scan test.
  const int m = p.m;
  if (m > 0) {
    cx_.head(m).noalias() = p.C.topRows(m) * x_;
    const auto cx = cx_.head(m).array();
    const auto inv = p.inverseRowNorm.head(m).array();
    const double low = ((p.lower.head(m).array() - cx - p.lowerThreshold.head(m).array()) * inv).maxCoeff();
    const double up = ((cx - p.upper.head(m).array() - p.upperThreshold.head(m).array()) * inv).maxCoeff();
    if (!(low <= 0) || !(up <= 0)) {
      // Held rows may score just above 0 only through rounding; look at the others one by one.
      for (int i = 0; i < m; ++i) {
        if (warm(i) != kInactive) continue;
        if ((p.lower(i) - cx_(i)) > p.lowerThreshold(i) || (cx_(i) - p.upper(i)) > p.upperThreshold(i)) return false;
      }
    }
  }
  for (int j = 0; j < n_; ++j) {
    if (warm(mCap_ + j) != kInactive) continue;
    if (p.lb(j) - x_(j) > p.lbThreshold(j) || x_(j) - p.ub(j) > p.ubThreshold(j)) return false;
  }
  return true;
}

bool WarmSetShortcut::hasDualSigns(const DenseProblem& p) {
  // W' u = H x + g on the pivot columns of W's elimination (the others hold because x minimises
  // on the affine set). Convention H x + g + A'y + C'z + z_box = 0, so z = -u: a row at its
  // lower side needs u >= 0, at its upper side u <= 0, up to the rounding the dual method also
  // tolerates (kNegligibleMultiplier).
  s_.noalias() = p.H * x_;
  s_ += p.g;
  basis_.solveTransposed(s_, u_);
  const int held = held_ - ne_;
  double largest = 1.0;
  for (int k = 0; k < held; ++k) largest = std::max(largest, std::abs(u_(ne_ + k)));
  for (int k = 0; k < held; ++k) {
    const double signedValue = (side_(k) == kAtLower ? 1.0 : -1.0) * u_(ne_ + k);
    if (!(signedValue >= -kNegligibleMultiplier * largest)) return false;
  }
  return true;
}

void WarmSetShortcut::multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const {
  y.setZero();
  z.setZero();
  zBox.setZero();
  for (int k = 0; k < ne_ && k < y.size(); ++k) y(k) = -u_(k);
  for (int k = 0; k < held_ - ne_; ++k) {
    const int i = index_(k);
    if (i < mCap_) {
      z(i) = -u_(ne_ + k);
    } else {
      zBox(i - mCap_) = -u_(ne_ + k);
    }
  }
}

}  // namespace dbm::qp_detail
