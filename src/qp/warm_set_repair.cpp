// The warm-set shortcut's repair: Goldfarb-Idnani dual steps from the minimiser on the warm
// set W, with every KKT solve done on W's factorisation plus a small bordered system.
//
// The active set S is W with some rows removed and some constraints added. Its KKT system,
// in (x, u, pi) with u W's multipliers and pi the added constraints' multipliers, is
//   [ K0  V ] [x; u]   [a]        K0 = [ H  -W' ]     V: column [-n_j; 0] per added
//   [ U'  0 ] [ pi ] = [beta]          [ W   0  ]        constraint, [0; e_k] per removed row k
// with U' the matching rows [n_j' 0] and [0 e_k'] (a removed row keeps a free slack and a zero
// multiplier). With G = K0^-1 V (one K0 solve per change, kept) and the Schur complement
// S = -U'G (kMaxChanges at most, refactorised whenever it changes), a solve is one K0 solve,
// one small LU solve and one product with G. The minimiser on W itself is v0 = K0^-1 [-g; c],
// so the KKT point of any S costs no K0 solve at all.
#include "warm_set_shortcut.hpp"

#include "goldfarb_idnani.hpp"

#include <dbm/qp/result.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::detail {

namespace {
// A new constraint whose curvature n'z is below this times |n|^2 / max|H_ij| lies (nearly) in
// the span of the active ones: only the multipliers move (a pure dual step).
constexpr double kDependentCurvature = 1e-9;
// Pivots of the Schur complement below this times its largest entry: the bordered system is
// (nearly) singular, so the repair gives up.
constexpr double kSingularPivot = 1e-11;
// Stationarity residual accepted by the certificate, relative to max(1, |g|, |H x|).
constexpr double kStationarity = 1e-9;
}  // namespace

void WarmSetShortcut::solveK0(const DenseProblem& p, const Eigen::VectorXd& a, const Eigen::VectorXd* c,
                              Eigen::VectorXd& x, Eigen::VectorXd& u) {
  const int nr = basis_.nullity();
  if (c != nullptr) {
    basis_.particular(*c, x);
  } else {
    x.setZero();
  }
  if (nr > 0) {
    // The free part: x += Z w with (Z'HZ) w = -Z'(H x - a).
    if (c != nullptr) {
      s_.noalias() = p.H * x;
      s_ -= a;
    } else {
      s_ = -a;
    }
    basis_.applyZt(s_, rw_);
    auto w = w_.head(nr);
    w = -rw_.head(nr);
    const auto L = Hr_.topLeftCorner(nr, nr).triangularView<Eigen::Lower>();
    L.solveInPlace(w);
    L.transpose().solveInPlace(w);
    basis_.addZ(w_, x);
  }
  if (c == nullptr && nr == 0) {
    s_ = -a;  // x = 0
  } else {
    s_.noalias() = p.H * x;
    s_ -= a;
  }
  basis_.solveTransposed(s_, u);  // W' u = H x - a
}

void WarmSetShortcut::loadNormal(const DenseProblem& p, int index, int side, Eigen::VectorXd& out) const {
  const double sign = side == kAtLower ? 1.0 : -1.0;
  if (index < mCap_) {
    out = sign * p.C.row(index).transpose();
  } else {
    out.setZero();
    out(index - mCap_) = sign;
  }
}

double WarmSetShortcut::rhsOf(const DenseProblem& p, int index, int side) const {
  if (index < mCap_) return side == kAtLower ? p.lower(index) : -p.upper(index);
  const int j = index - mCap_;
  return side == kAtLower ? p.lb(j) : -p.ub(j);
}

bool WarmSetShortcut::factorBorder() {
  // LU with partial pivoting of the (at most kMaxChanges square) Schur complement; the inverses
  // of U's diagonal are kept for the solves.
  const int c = changes_;
  if (c == 0) return true;
  auto M = lu_.topLeftCorner(c, c);
  M = S_.topLeftCorner(c, c);
  const double big = M.cwiseAbs().maxCoeff();
  if (!(big > 0) || !std::isfinite(big)) return false;
  for (int k = 0; k < c; ++k) {
    Eigen::Index r = 0;
    const double pivot = M.col(k).tail(c - k).cwiseAbs().maxCoeff(&r);
    if (!(pivot > kSingularPivot * big)) return false;
    piv_(k) = k + static_cast<int>(r);
    if (piv_(k) != k) M.row(k).swap(M.row(piv_(k)));
    inversePivot_(k) = 1.0 / M(k, k);
    const int below = c - k - 1;
    if (below > 0) {
      M.col(k).tail(below) *= inversePivot_(k);
      M.bottomRightCorner(below, below).noalias() -= M.col(k).tail(below) * M.row(k).tail(below);
    }
  }
  return true;
}

void WarmSetShortcut::solveBorder(Eigen::VectorXd& rhs) {
  const int c = changes_;
  if (c == 0) return;
  for (int k = 0; k < c; ++k)
    if (piv_(k) != k) std::swap(rhs(k), rhs(piv_(k)));
  const auto M = lu_.topLeftCorner(c, c);
  // L (unit lower) forward, then U backward by columns, multiplying by U's inverse diagonal.
  for (int k = 0; k < c; ++k)
    if (k + 1 < c) rhs.segment(k + 1, c - k - 1).noalias() -= rhs(k) * M.col(k).tail(c - k - 1);
  for (int k = c - 1; k >= 0; --k) {
    rhs(k) *= inversePivot_(k);
    if (k > 0) rhs.head(k).noalias() -= rhs(k) * M.col(k).head(k);
  }
}

bool WarmSetShortcut::appendChange(const DenseProblem& p, Change type, int index, int side) {
  if (changes_ == kMaxChanges) return false;
  const int j = changes_;
  if (type == Change::Add) {
    // G_j = K0^-1 [-n; 0]: the direction solve of this constraint left K0^-1 [n; 0] in xq_, uq_.
    Gx_.col(j) = -xq_;
    Gu_.col(j).head(held_) = -uq_.head(held_);
    N_.col(j) = np_;
    base_(j) = rhsOf(p, index, side) - np_.dot(x0_);
    active_(index) = side;
  } else {
    // index is a row k of W: G_j = K0^-1 [0; e_k].
    unit_.setZero();
    unit_(index) = 1.0;
    solveK0(p, zero_, &unit_, xe_, ue_);
    Gx_.col(j) = xe_;
    Gu_.col(j).head(held_) = ue_.head(held_);
    N_.col(j).setZero();
    base_(j) = -u0_(index);
    removed_(index) = 1;
    active_(index_(index - ne_)) = kInactive;
    u_(index) = 0.0;
  }
  type_(j) = static_cast<int>(type);
  cIndex_(j) = index;
  cSide_(j) = side;
  pi_(j) = 0.0;
  changes_ = j + 1;
  // S(j, l) = -U_j' G_l and S(l, j) = -U_l' G_j.
  auto uDotG = [&](int row, int col) {
    return type_(row) == static_cast<int>(Change::Add) ? N_.col(row).dot(Gx_.col(col)) : Gu_(cIndex_(row), col);
  };
  for (int l = 0; l <= j; ++l) {
    S_(j, l) = -uDotG(j, l);
    if (l < j) S_(l, j) = -uDotG(l, j);
  }
  return factorBorder();
}

bool WarmSetShortcut::deleteChange(int j) {
  const int last = changes_ - 1;
  if (type_(j) == static_cast<int>(Change::Add)) {
    active_(cIndex_(j)) = kInactive;
  } else {
    const int k = cIndex_(j);
    removed_(k) = 0;
    active_(index_(k - ne_)) = side_(k - ne_);
  }
  if (j != last) {
    const int c = changes_;
    Gx_.col(j).swap(Gx_.col(last));
    Gu_.col(j).head(held_).swap(Gu_.col(last).head(held_));
    N_.col(j).swap(N_.col(last));
    std::swap(base_(j), base_(last));
    std::swap(pi_(j), pi_(last));
    std::swap(type_(j), type_(last));
    std::swap(cIndex_(j), cIndex_(last));
    std::swap(cSide_(j), cSide_(last));
    S_.row(j).head(c).swap(S_.row(last).head(c));
    S_.col(j).head(c).swap(S_.col(last).head(c));
  }
  changes_ = last;
  return factorBorder();
}

void WarmSetShortcut::updateIterate() {
  // The KKT point of the current set: pi = S^-1 (beta - U'v0), then v = v0 - G pi.
  const int c = changes_;
  x_ = x0_;
  u_.head(held_) = u0_.head(held_);
  if (c == 0) return;
  pi_.head(c) = base_.head(c);
  solveBorder(pi_);
  x_.noalias() -= Gx_.leftCols(c) * pi_.head(c);
  u_.head(held_).noalias() -= Gu_.topLeftCorner(held_, c) * pi_.head(c);
  for (int j = 0; j < c; ++j)
    if (type_(j) == static_cast<int>(Change::Remove)) u_(cIndex_(j)) = 0.0;
}

bool WarmSetShortcut::fullScan(const DenseProblem& p) {
  // The dual method's final-scan test on every constraint outside the set. The kMaxCandidates
  // highest scores, violated or not (worst first), become the next candidates: the violated ones
  // to add, and the nearly violated ones to watch, since the steps that follow (and the next
  // tick's changes) mostly violate constraints that were close to their sides.
  const int m = p.m;
  candidateCount_ = 0;
  auto consider = [&](int index, double s) {
    // Most rows fall below the list's last score: that test first.
    if (candidateCount_ == kMaxCandidates && !(s > score_(candidates_(kMaxCandidates - 1)))) return;
    if (!(s > -kInf) || active_(index) != kInactive) return;
    int k = candidateCount_ < kMaxCandidates ? candidateCount_++ : kMaxCandidates - 1;
    while (k > 0 && score_(candidates_(k - 1)) < s) {
      candidates_(k) = candidates_(k - 1);
      --k;
    }
    candidates_(k) = index;
  };
  if (m > 0) {
    cx_.head(m).noalias() = p.C.topRows(m) * x_;
    const auto cx = cx_.head(m).array();
    const auto inv = p.inverse_row_norm.head(m).array();
    const auto low = (p.lower.head(m).array() - cx - p.lower_threshold.head(m).array()) * inv;
    const auto up = (cx - p.upper.head(m).array() - p.upper_threshold.head(m).array()) * inv;
    score_.head(m) = low.max(up);
    for (int i = 0; i < m; ++i) consider(i, score_(i));
  }
  {
    const auto x = x_.array();
    score_.segment(mCap_, n_) =
        (p.lb.array() - x - p.lb_threshold.array()).max(x - p.ub.array() - p.ub_threshold.array());
    for (int j = 0; j < n_; ++j) consider(mCap_ + j, score_(mCap_ + j));
  }
  loadCandidateRows(p);
  return candidateCount_ > 0 && score_(candidates_(0)) > 0;
}

void WarmSetShortcut::loadCandidateRows(const DenseProblem& p) {
  // The candidates' normals as contiguous columns: evaluating them all is then one product,
  // where a dot product with a row of (column-major) C is a chain of dependent additions.
  for (int k = 0; k < candidateCount_; ++k) {
    const int i = candidates_(k);
    if (i < mCap_) {
      candidateRows_.col(k) = p.C.row(i).transpose();
    } else {
      candidateRows_.col(k).setZero();
      candidateRows_(i - mCap_, k) = 1.0;
    }
  }
}

bool WarmSetShortcut::chooseViolated(const DenseProblem& p, int& index, int& side, double& slack) {
  // The candidates of the last full scan first, each re-evaluated at the current point; a full
  // scan only when none of them is violated any more (so the last one always is).
  for (int attempt = 0; attempt < 2; ++attempt) {
    int best = -1;
    double bestScore = 0;
    const int count = candidateCount_;
    if (count > 0) candidateValues_.head(count).noalias() = candidateRows_.leftCols(count).transpose() * x_;
    for (int k = 0; k < count; ++k) {
      const int i = candidates_(k);
      if (active_(i) != kInactive) continue;
      const double v = candidateValues_(k);
      bool lowerSide = true;
      const double value = p.sideScore(i, v, lowerSide);
      if (value > bestScore) {
        bestScore = value;
        best = k;
        side = lowerSide ? kAtLower : kAtUpper;
        slack = (lowerSide ? v : -v) - rhsOf(p, i, side);
      }
    }
    if (best >= 0) {
      index = candidates_(best);
      const int last = --candidateCount_;
      candidates_(best) = candidates_(last);
      candidateRows_.col(best) = candidateRows_.col(last);
      return true;
    }
    if (attempt == 0 && !fullScan(p)) return false;
  }
  return false;
}

bool WarmSetShortcut::dropNegativeMultipliers(const DenseProblem& p, int limit, int& steps) {
  // Dual feasibility first, as the dual method's warm start: release the most negative
  // multiplier and move to the KKT point of the smaller set, until none is negative.
  for (;;) {
    int worstRow = -1, worstChange = -1;
    double worst = 0, largest = 1.0;
    for (int k = ne_; k < held_; ++k) {
      if (removed_(k)) continue;
      const double lambda = multiplierOfRow(k);
      largest = std::max(largest, std::abs(lambda));
      if (lambda < worst) {
        worst = lambda;
        worstRow = k;
        worstChange = -1;
      }
    }
    for (int j = 0; j < changes_; ++j) {
      if (type_(j) != static_cast<int>(Change::Add)) continue;
      largest = std::max(largest, std::abs(pi_(j)));
      if (pi_(j) < worst) {
        worst = pi_(j);
        worstChange = j;
        worstRow = -1;
      }
    }
    if (worst >= -kNegligibleMultiplier * largest) return true;
    if (++steps > limit) return false;
    const bool ok = worstRow >= 0 ? appendChange(p, Change::Remove, worstRow, 0) : deleteChange(worstChange);
    if (!ok) return false;
    updateIterate();
  }
}

bool WarmSetShortcut::repair(const DenseProblem& p, int maxSteps) {
  const int limit = std::min(maxSteps, kMaxSteps);
  hScale_ = p.h_scale;
  changes_ = 0;
  steps_ = 0;
  // The candidates left by the last full scan (at the previous answer when the last try was
  // certified) are checked before the first full scan: they are the constraints that were
  // closest to their sides, and between ticks the newly violated ones are mostly among them (on
  // bench_qp's (60, 40, 300) sequence this halves the full scans). Only those still outside the
  // set and in the problem stay. They are hints: the repair still ends only at a full scan that
  // finds nothing violated.
  int kept = 0;
  for (int k = 0; k < candidateCount_; ++k) {
    const int i = candidates_(k);
    if ((i >= mCap_ || i < p.m) && active_(i) == kInactive) candidates_(kept++) = i;
  }
  candidateCount_ = kept;
  loadCandidateRows(p);  // from this problem's C
  // From the minimiser on W and its multipliers, v0 = K0^-1 [-g; c] (minimiseOnRows).
  x0_ = x_;
  u_.head(held_) = u0_.head(held_);
  removed_.head(held_).setZero();
  return continueRepair(p, limit);
}

bool WarmSetShortcut::continueRepair(const DenseProblem& p, int limit) {
  int steps = 0;
  if (!dropNegativeMultipliers(p, limit, steps)) return false;
  int index = -1, side = 0;
  double slack = 0;
  while (chooseViolated(p, index, side, slack)) {
    // Add (index, side) as Goldfarb and Idnani do: move along the primal direction z with the
    // multipliers along r, releasing any constraint whose multiplier reaches zero first.
    loadNormal(p, index, side, np_);
    solveK0(p, np_, nullptr, xq_, uq_);  // K0^-1 [n; 0]: the same for every set
    const double normSq = np_.squaredNorm();
    for (;;) {
      if (++steps > limit) return false;
      const int c = changes_;
      // Direction for the current set: pi_q = S^-1 (-U' v0p), v = v0p - G pi_q.
      for (int j = 0; j < c; ++j)
        piq_(j) = type_(j) == static_cast<int>(Change::Add) ? -N_.col(j).dot(xq_) : -uq_(cIndex_(j));
      solveBorder(piq_);
      z_ = xq_;
      ru_.head(held_) = uq_.head(held_);
      if (c > 0) {
        z_.noalias() -= Gx_.leftCols(c) * piq_.head(c);
        ru_.head(held_).noalias() -= Gu_.topLeftCorner(held_, c) * piq_.head(c);
      }
      // n'z = z'Hz; (nearly) 0 when the new normal lies in the span of the active ones (at a
      // vertex, for instance): then only the multipliers move, until one of them reaches 0.
      const double curvature = np_.dot(z_);
      const bool primalStep = curvature > kDependentCurvature * normSq / hScale_;
      // Dual step: the first active inequality whose multiplier reaches zero.
      // The smallest ratio value / rate is kept as the fraction (bestValue, bestRate) and compared
      // by cross-multiplication (rates are positive): one division at the end instead of one per
      // entry.
      double bestValue = kInf, bestRate = 1.0;
      int leavingRow = -1, leavingChange = -1;
      for (int k = ne_; k < held_; ++k) {
        if (removed_(k)) continue;
        const double sign = side_(k - ne_) == kAtLower ? 1.0 : -1.0;
        const double rate = -sign * ru_(k);
        if (rate <= kRatioThreshold) continue;
        const double value = std::max(0.0, sign * u_(k));
        if (value * bestRate < bestValue * rate) {
          bestValue = value;
          bestRate = rate;
          leavingRow = k;
          leavingChange = -1;
        }
      }
      for (int j = 0; j < c; ++j) {
        if (type_(j) != static_cast<int>(Change::Add)) continue;
        const double rate = -piq_(j);
        if (rate <= kRatioThreshold) continue;
        const double value = std::max(0.0, pi_(j));
        if (value * bestRate < bestValue * rate) {
          bestValue = value;
          bestRate = rate;
          leavingChange = j;
          leavingRow = -1;
        }
      }
      const double partial = bestValue == kInf ? kInf : bestValue / bestRate;
      if (!primalStep && partial == kInf) return false;  // infeasible, or degenerate: the dual method decides
      const double full = primalStep ? -slack / curvature : kInf;
      const double step = std::min(full, partial);
      if (primalStep) x_.noalias() += step * z_;
      u_.head(held_).noalias() += step * ru_.head(held_);
      if (c > 0) pi_.head(c).noalias() += step * piq_.head(c);
      if (primalStep) slack += step * curvature;
      if (full <= partial) {
        // A removed row of W coming back at its side leaves the border instead.
        const int k = rowOfW_(index);
        int back = -1;
        if (k >= 0 && removed_(k) && side_(k - ne_) == side)
          for (int j = 0; j < c; ++j)
            if (type_(j) == static_cast<int>(Change::Remove) && cIndex_(j) == k) back = j;
        if (!(back >= 0 ? deleteChange(back) : appendChange(p, Change::Add, index, side))) return false;
        updateIterate();
        break;
      }
      if (!(leavingRow >= 0 ? appendChange(p, Change::Remove, leavingRow, 0) : deleteChange(leavingChange)))
        return false;
    }
  }
  steps_ = steps;
  return certify(p);
}

bool WarmSetShortcut::certify(const DenseProblem& p) {
  // Dual signs of every active inequality.
  double largest = 1.0;
  for (int k = ne_; k < held_; ++k)
    if (!removed_(k)) largest = std::max(largest, std::abs(u_(k)));
  for (int j = 0; j < changes_; ++j)
    if (type_(j) == static_cast<int>(Change::Add)) largest = std::max(largest, std::abs(pi_(j)));
  for (int k = ne_; k < held_; ++k)
    if (!removed_(k) && !(multiplierOfRow(k) >= -kNegligibleMultiplier * largest)) return false;
  for (int j = 0; j < changes_; ++j)
    if (type_(j) == static_cast<int>(Change::Add) && !(pi_(j) >= -kNegligibleMultiplier * largest)) return false;
  // The active constraints hold with equality (the final scan checked the others): equalities
  // and rows of W by W's elimination, the added ones through the border.
  for (int k = 0; k < ne_; ++k) {
    const double r = std::abs(p.At.col(k).dot(x_) - p.b(k));
    if (!(r <= p.tolerance * (p.eq_norm(k) + std::abs(p.b(k))))) return false;
  }
  for (int i = 0; i < mCap_ + n_; ++i) {
    if (i == p.m) i = mCap_;  // past the rows in use (none of the others is active): the bounds
    if (i >= mCap_ + n_) break;
    const int side = active_(i);
    if (side == kInactive) continue;
    const double v = i < mCap_ ? cx_(i) : x_(i - mCap_);
    const double value = i < mCap_ ? (side == kAtLower ? p.lower(i) : p.upper(i))
                                   : (side == kAtLower ? p.lb(i - mCap_) : p.ub(i - mCap_));
    const double threshold = i < mCap_ ? (side == kAtLower ? p.lower_threshold(i) : p.upper_threshold(i))
                                       : (side == kAtLower ? p.lb_threshold(i - mCap_) : p.ub_threshold(i - mCap_));
    if (!(std::abs(v - value) <= threshold)) return false;
  }
  // Stationarity: H x + g = W' u + N pi.
  hx_.noalias() = p.H * x_;
  const double hx = hx_.lpNorm<Eigen::Infinity>();
  res_ = hx_ + p.g;
  res_.noalias() -= Wt_.leftCols(held_) * u_.head(held_);
  if (changes_ > 0) {
    for (int j = 0; j < changes_; ++j)
      if (type_(j) != static_cast<int>(Change::Add)) pi_(j) = 0.0;
    res_.noalias() -= N_.leftCols(changes_) * pi_.head(changes_);
  }
  const double scale = std::max({1.0, hx, p.g.lpNorm<Eigen::Infinity>()});
  return res_.lpNorm<Eigen::Infinity>() <= kStationarity * scale;
}

}  // namespace dbm::detail
