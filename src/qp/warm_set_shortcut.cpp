#include "warm_set_shortcut.hpp"

#include "goldfarb_idnani.hpp"

#include <dbm/qp/result.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::detail {

void WarmSetShortcut::allocate(int n, int mCap, CacheState& cache) {
  cache_ = &cache;
  n_ = n;
  mCap_ = mCap;
  basis_.allocate(n, n);
  // The n x n matrices are written before they are read (loadRows, choleskySucceeds, the
  // reference's copy, factorReducedHessian): allocated, not zeroed, so that a solver that never
  // warm-starts on changed matrices never touches them.
  Wt_.resize(n, n);
  rhs_.setZero(n);
  index_.setZero(n);
  side_.setZero(n);
  L_.resize(n, n);
  Href_.resize(n, n);
  shift_ = 0.0;
  HZ_.resize(n, n);
  Hr_.resize(n, n);
  scratch_.resize(n, n);
  cx_.setZero(mCap);
  for (Eigen::VectorXd* v :
       {&x_, &s_, &u_, &rw_, &w_, &x0_, &u0_, &xq_, &uq_, &xe_, &ue_, &zero_, &unit_, &np_, &z_, &ru_, &res_, &hx_})
    v->setZero(n);
  for (Eigen::VectorXd* v : {&base_, &inversePivot_, &pi_, &piq_}) v->setZero(kMaxChanges);
  N_.setZero(n, kMaxChanges);
  Gx_.setZero(n, kMaxChanges);
  Gu_.setZero(n, kMaxChanges);
  S_.setZero(kMaxChanges, kMaxChanges);
  lu_.setZero(kMaxChanges, kMaxChanges);
  piv_.setZero(kMaxChanges);
  type_.setZero(kMaxChanges);
  cIndex_.setZero(kMaxChanges);
  cSide_.setZero(kMaxChanges);
  active_.setZero(mCap + n);
  rowOfW_.setConstant(mCap + n, -1);
  removed_.setZero(n);
  score_.setZero(mCap + n);
  candidates_.setZero(kMaxCandidates);
  candidateRows_.setZero(n, kMaxCandidates);
  candidateValues_.setZero(kMaxCandidates);
  factoredIndex_.setZero(n);
  factoredSide_.setZero(n);
}

bool WarmSetShortcut::tryWarmSet(const DenseProblem& p, const Eigen::VectorXi& warm, double dependencyTolerance,
                                 double definitenessTolerance, int maxSteps) {
  // The cheap refusals first: the rows, then H's definiteness, then the candidate itself. The
  // factorisations depend on H, A, C and the held set only, so a later call on the same
  // matrices and set (only g, b and the bounds changed) reuses them.
  if (!gatherRows(p, warm)) return false;
  const bool reuse = cache_->shortcut_factor && sameHeldSet();
  if (!reuse) {
    cache_->shortcut_factor = false;
    if (!hIsDefinite(p, definitenessTolerance)) return false;
    loadRows(p);
    basis_.compute(Wt_, held_, dependencyTolerance);
    if (basis_.rank() < held_) return false;  // dependent rows: the dual method sorts them out
    if (!factorReducedHessian(p)) return false;
    cache_->shortcut_factor = true;
    factoredNe_ = ne_;
    factoredHeld_ = held_;
    factoredIndex_.head(held_ - ne_) = index_.head(held_ - ne_);
    factoredSide_.head(held_ - ne_) = side_.head(held_ - ne_);
  }
  if (!minimiseOnRows(p)) return false;
  // The repair starts from the warm set, each of its rows found from its status index.
  active_ = warm;
  for (int k = ne_; k < held_; ++k) rowOfW_(index_(k - ne_)) = k;
  const bool certified = repair(p, maxSteps);
  for (int k = ne_; k < held_; ++k) rowOfW_(index_(k - ne_)) = -1;
  return certified;
}

bool WarmSetShortcut::resolveLinearTerm(const DenseProblem& p, int maxSteps) {
  // Only g changed: W, its factorisations, the border's columns G = K0^-1 V and its Schur
  // complement stay. The new minimiser on W, v0 = K0^-1 [-g; c], changes the border's
  // right-hand sides; the KKT point of the final set follows from them (updateIterate).
  if (!minimiseOnRows(p)) return false;
  x0_ = x_;
  for (int j = 0; j < changes_; ++j)
    base_(j) = type_(j) == static_cast<int>(Change::Add) ? rhsOf(p, cIndex_(j), cSide_(j)) - N_.col(j).dot(x0_)
                                                         : -u0_(cIndex_(j));
  updateIterate();
  // The last full scan's candidates are kept (the repair re-checks them first); those in the set
  // since are dropped.
  int kept = 0;
  for (int k = 0; k < candidateCount_; ++k) {
    const int i = candidates_(k);
    if (active_(i) == kInactive) {
      candidates_(kept) = i;
      candidateRows_.col(kept) = candidateRows_.col(k);
      ++kept;
    }
  }
  candidateCount_ = kept;
  for (int k = ne_; k < held_; ++k) rowOfW_(index_(k - ne_)) = k;
  const bool certified = continueRepair(p, std::min(maxSteps, kMaxSteps));
  for (int k = ne_; k < held_; ++k) rowOfW_(index_(k - ne_)) = -1;
  return certified;
}

bool WarmSetShortcut::sameHeldSet() const {
  const int count = held_ - ne_;
  return factoredNe_ == ne_ && factoredHeld_ == held_ && factoredIndex_.head(count) == index_.head(count) &&
         factoredSide_.head(count) == side_.head(count);
}

bool WarmSetShortcut::gatherRows(const DenseProblem& p, const Eigen::VectorXi& warm) {
  ne_ = p.ne;
  m_ = p.m;
  held_ = ne_;
  // W has room for n rows: more equality rows than variables (dependent ones, which the dual
  // method sorts out) cannot be held.
  if (ne_ > n_) return false;
  // A row the problem no longer has cannot be held (one vectorised test; the loop below then
  // visits the rows in use and the bounds only).
  if (m_ < mCap_) {
    int any = 0;  // an OR over the entries (kInactive is 0), which the compiler vectorises
    const int* w = warm.data();
    for (int i = m_; i < mCap_; ++i) any |= w[i];
    if (any != 0) return false;
  }
  if (ne_ > 0) rhs_.head(ne_) = p.b.head(ne_);
  for (int i = 0; i < mCap_ + n_; ++i) {
    if (i == m_) i = mCap_;  // past the rows in use: the bounds
    const int side = warm(i);
    if (side == kInactive) continue;
    if (held_ >= n_) return false;  // more rows than variables: a degenerate vertex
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
  // H must be positive definite: with it the problem is strictly convex, and a KKT point is its
  // unique minimiser whatever the active set that produced it. The test asks for more than the
  // dual method's pivot-ratio test: lambda_min(H) >= definitenessTolerance * max H_ii (every
  // squared Cholesky pivot is at least lambda_min).
  //
  // A factorisation per tick would cost n^3/6 (a third of a warm solve at n = 60), but H drifts
  // slowly between ticks. A successful Cholesky factorisation of H_ref - mu I proves
  // lambda_min(H_ref) >= mu (less rounding), and by Weyl's inequality lambda_min(H) >=
  // lambda_min(H_ref) - |H - H_ref|_F; so while H stays within mu - required of the reference
  // in Frobenius norm, one pass over H settles it. The shift mu adapts: doubled after a
  // successful factorisation, divided by 8 after a failed one.
  const int n = n_;
  const double maxDiag = p.H.diagonal().maxCoeff();
  if (!(maxDiag > 0)) return false;
  const double required = definitenessTolerance * maxDiag;
  if (p.h_min_eigenvalue >= required) return true;  // the caller's proof
  bool& referenceValid = cache_->definite_reference;
  if (referenceValid) {
    double distance2 = 0;
    for (int j = 0; j < n; ++j) distance2 += (p.H.col(j) - Href_.col(j)).squaredNorm();
    const double distance = std::sqrt(distance2);
    if (referenceMargin_ - distance >= required) return true;
  }
  referenceValid = false;
  if (!(shift_ > 0) || !std::isfinite(shift_)) shift_ = 1e-3 * maxDiag;
  if (shift_ > required && choleskySucceeds(p.H, shift_, 0.0)) {
    // Rounding: the factor is exact for H - mu I + E with |E| of order n eps max|H_ij|.
    referenceMargin_ = shift_ - 4.0 * n * n * std::numeric_limits<double>::epsilon() * p.h_scale;
    referenceValid = referenceMargin_ >= required;
    if (referenceValid) Href_ = p.H;
    shift_ *= 2.0;
    if (referenceValid) return true;
  } else {
    shift_ /= 8.0;
  }
  // No useful reference: the plain test on H itself.
  return choleskySucceeds(p.H, 0.0, required);
}

bool WarmSetShortcut::choleskySucceeds(const Eigen::MatrixXd& H, double shift, double smallestPivot) {
  // Right-looking Cholesky of the lower triangle of H - shift I by contiguous column updates
  // (plain loops: at these sizes they beat Eigen's blocked factorisation, and only the verdict
  // is needed, so it stops at the first pivot below smallestPivot, or not above 0).
  const int n = n_;
  L_ = H;
  if (shift != 0.0) L_.diagonal().array() -= shift;
  for (int k = 0; k < n; ++k) {
    double* __restrict ck = L_.col(k).data();
    const double pivot = ck[k];
    if (!(pivot > 0) || !(pivot >= smallestPivot)) return false;  // pivot = L_kk^2; NaN fails too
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
  // The minimiser of the objective on W x = rhs and its multipliers: (x0, u0) = K0^-1 [-g; rhs].
  res_ = -p.g;
  solveK0(p, res_, &rhs_, x_, u0_);
  return x_.allFinite() && u0_.head(held_).allFinite();
}

void WarmSetShortcut::multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const {
  y.setZero();
  z.head(m_).setZero();  // the caller keeps the entries beyond the rows in use zero
  zBox.setZero();
  for (int k = 0; k < ne_ && k < y.size(); ++k) y(k) = -u_(k);
  // Rows of W (a removed one has u = 0), then the constraints the repair added (pi is the
  // multiplier of the signed normal: the raw multiplier is sign * pi).
  auto assign = [&](int i, double value) {
    if (i < mCap_) {
      z(i) = value;
    } else {
      zBox(i - mCap_) = value;
    }
  };
  for (int k = 0; k < held_ - ne_; ++k) assign(index_(k), -u_(ne_ + k));
  for (int j = 0; j < changes_; ++j)
    if (type_(j) == static_cast<int>(Change::Add)) assign(cIndex_(j), -(cSide_(j) == kAtLower ? 1.0 : -1.0) * pi_(j));
}

}  // namespace dbm::detail
