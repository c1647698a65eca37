#include "goldfarb_idnani.hpp"

#include <dbm/qp/result.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::qp_detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Multiplier-change entries below this are treated as zero in the ratio test: such a constraint
// would only leave after an enormous dual step, and dividing by them amplifies rounding.
constexpr double kRatioThreshold = 1e-14;
}  // namespace

void GoldfarbIdnani::allocate(int n, int neCap, int mCap) {
  n_ = n;
  neCap_ = neCap;
  mCap_ = mCap;
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n);
  factorInput_.setZero(n, n);
  cachedH_.setZero(n, n);
  cacheValid_ = false;
  J0_.setZero(n, n);
  J_.setZero(n, n);
  R_.setZero(n, n);
  x_.setZero(n);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  u_.setZero(n);
  work_.setZero(n);
  work2_.setZero(n);
  cx_.setZero(mCap);
  Jr_.setZero(n, n);
  CZ_.setZero(mCap, n);
  x0_.setZero(n);
  c0_.setZero(mCap);
  w_.setZero(n);
  zr_.setZero(n);
  tmp_.setZero(n);
  v_.setZero(n);
  hv_.setZero(n);
  hw_.setZero(n);
  Linv_.setZero(n, n);
  reduced_ = false;
  Jeq_.setZero(n, n);
  Req_.setZero(n, n);
  eqId_.setZero(n);
  eqCacheValid_ = eqHasCZ_ = false;
  activeId_.setZero(n);
  activeSign_.setZero(n);
  status_.setZero(mCap + n);
  warmCopy_.setZero(mCap + n);
  mask_.setZero(mCap + n);
  score_.setZero(mCap + n);
}

bool GoldfarbIdnani::factorize(const Eigen::MatrixXd& H, double reg, double& smallestPivotRatio) {
  if (cacheValid_ && reg == cachedReg_ && H == cachedH_) {
    smallestPivotRatio = cachedRatio_;
    return cachedOk_;
  }
  cachedH_ = H;
  cachedReg_ = reg;
  cacheValid_ = true;
  factorInput_ = H;
  factorInput_.diagonal().array() += reg;
  llt_.compute(factorInput_);
  cachedOk_ = llt_.info() == Eigen::Success;
  cachedRatio_ = 0;
  eqCacheValid_ = false;
  if (!cachedOk_) {
    smallestPivotRatio = 0;
    return false;
  }
  const Eigen::MatrixXd& LL = llt_.matrixLLT();  // L in the lower triangle
  double maxDiag = 0, minPivot = kInf;
  for (int i = 0; i < n_; ++i) {
    maxDiag = std::max(maxDiag, factorInput_(i, i));
    minPivot = std::min(minPivot, LL(i, i) * LL(i, i));
  }
  cachedRatio_ = n_ == 0 ? 1.0 : (maxDiag > 0 ? minPivot / maxDiag : 0.0);
  smallestPivotRatio = cachedRatio_;
  // J0 = L^-T, the inverse of the upper-triangular U = L', by back substitution per column.
  // L^-1 by right-looking forward substitution (contiguous column updates that vectorise),
  // then J0 = L^-T.
  Linv_.setIdentity();
  for (int i = 0; i < n_; ++i) {
    Linv_.row(i).head(i + 1) /= LL(i, i);
    const int below = n_ - i - 1;
    if (below > 0)
      Linv_.block(i + 1, 0, below, i + 1).noalias() -= LL.col(i).tail(below) * Linv_.row(i).head(i + 1);
  }
  J0_ = Linv_.transpose();
  return true;
}

double GoldfarbIdnani::normalDot(const DenseProblem& p, int id, int sign, const Eigen::VectorXd& v) const {
  if (isEquality(id)) return p.At.col(id).dot(v);
  if (isRow(id)) return sign * p.C.row(id - neCap_).dot(v);
  return sign * v(id - neCap_ - mCap_);
}

double GoldfarbIdnani::rhs(const DenseProblem& p, int id, int sign) const {
  if (isEquality(id)) return p.b(id);
  if (isRow(id)) return sign > 0 ? p.lower(id - neCap_) : -p.upper(id - neCap_);
  const int j = id - neCap_ - mCap_;
  return sign > 0 ? p.lb(j) : -p.ub(j);
}

double GoldfarbIdnani::scale(const DenseProblem& p, int id) const {
  if (isEquality(id)) return p.eqNorm(id);
  if (isRow(id)) return p.rowNorm(id - neCap_);
  return 1.0;
}

void GoldfarbIdnani::computeD(const DenseProblem& p, int id, int sign) {
  if (reduced_ && !isEquality(id)) {
    // d = [Y' n; Jr' (Z' n)], with Z' n a row of C Z (rows of C) or of Z (bounds).
    const int qe = qEq_, nr = nr_;
    if (isRow(id)) {
      const int i = id - neCap_;
      if (qe > 0) {
        v_ = p.C.row(i).transpose();  // contiguous copy of the row
        d_.head(qe).noalias() = J_.leftCols(qe).transpose() * v_;
      }
      tmp_.head(nr) = CZ_.row(i).head(nr).transpose();
    } else {
      const int j = id - neCap_ - mCap_;
      if (qe > 0) d_.head(qe) = J_.row(j).head(qe).transpose();
      tmp_.head(nr) = J_.row(j).tail(nr).transpose();
    }
    d_.tail(nr).noalias() = Jr_.topLeftCorner(nr, nr).transpose() * tmp_.head(nr);
    if (sign < 0) d_ = -d_;
    return;
  }
  if (isEquality(id)) {
    d_.noalias() = J_.transpose() * p.At.col(id);
  } else if (isRow(id)) {
    v_ = p.C.row(id - neCap_).transpose();  // contiguous copy of the row
    d_.noalias() = J_.transpose() * v_;
    if (sign < 0) d_ = -d_;
  } else {
    d_ = J_.row(id - neCap_ - mCap_).transpose();
    if (sign < 0) d_ = -d_;
  }
}

void GoldfarbIdnani::rotateColumnsOfJ(int j, double c, double s) {
  // Columns are contiguous: a plain loop over two arrays vectorises. Once the equalities are
  // eliminated, J's columns from qEq on are Z Jr and only Jr turns (j >= qEq always then).
  double* __restrict a = reduced_ ? Jr_.col(j - qEq_).data() : J_.col(j).data();
  double* __restrict b = reduced_ ? Jr_.col(j + 1 - qEq_).data() : J_.col(j + 1).data();
  const int len = reduced_ ? nr_ : n_;
  for (int i = 0; i < len; ++i) {
    const double ai = a[i], bi = b[i];
    a[i] = c * ai + s * bi;
    b[i] = c * bi - s * ai;
  }
}

GoldfarbIdnani::AddResult GoldfarbIdnani::addToFactorization(int id, int sign, double multiplier) {
  if (q_ >= n_) return AddResult::Dependent;
  const double outside = d_.tail(n_ - q_).norm();
  if (outside <= dependencyTolerance_ * d_.norm() || outside == 0.0) return AddResult::Dependent;
  // One Householder reflection P maps d's entries q..n-1 onto entry q; J's columns q..n-1 turn
  // by the same P (J <- J P keeps J' H J = I), so that J' n stays equal to d. (A sweep of Givens
  // rotations does the same with 1.5x the flops and a chain of square roots.)
  const int len = n_ - q_;
  if (len > 1) {
    auto essential = hv_.head(len - 1);
    double tau = 0, beta = 0;
    d_.tail(len).makeHouseholder(essential, tau, beta);
    if (tau != 0.0) {
      if (reduced_) {
        Jr_.block(0, q_ - qEq_, nr_, len).applyHouseholderOnTheRight(essential, tau, hw_.data());
      } else {
        J_.rightCols(len).applyHouseholderOnTheRight(essential, tau, hw_.data());
      }
    }
    if (beta < 0) {  // keep R's diagonal positive: turn J's column q around
      beta = -beta;
      if (reduced_) {
        Jr_.col(q_ - qEq_).head(nr_) *= -1.0;
      } else {
        J_.col(q_) *= -1.0;
      }
    }
    d_(q_) = beta;
    d_.tail(len - 1).setZero();
  } else if (d_(q_) < 0) {
    d_(q_) = -d_(q_);
    if (reduced_) {
      Jr_.col(q_ - qEq_).head(nr_) *= -1.0;
    } else {
      J_.col(q_) *= -1.0;
    }
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  activeId_(q_) = id;
  activeSign_(q_) = sign;
  u_(q_) = multiplier;
  if (!isEquality(id)) {
    status_(id - neCap_) = sign > 0 ? kAtLower : kAtUpper;
    mask_(id - neCap_) = -kInf;
  }
  ++q_;
  return AddResult::Added;
}

void GoldfarbIdnani::dropFromFactorization(int position) {
  const int id = activeId_(position);
  if (!isEquality(id)) {
    status_(id - neCap_) = kInactive;
    mask_(id - neCap_) = 0.0;
  }
  for (int k = position; k < q_ - 1; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    activeId_(k) = activeId_(k + 1);
    activeSign_(k) = activeSign_(k + 1);
    u_(k) = u_(k + 1);
  }
  // R is now upper Hessenberg from column `position` on; Givens rotations of rows j, j+1 (and
  // the matching columns of J) restore its triangular shape.
  for (int j = position; j < q_ - 1; ++j) {
    const double b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double a = R_(j, j);
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h, s = b / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int k = j + 1; k < q_ - 1; ++k) {
      const double ra = R_(j, k), rb = R_(j + 1, k);
      R_(j, k) = c * ra + s * rb;
      R_(j + 1, k) = -s * ra + c * rb;
    }
    rotateColumnsOfJ(j, c, s);
    // d = J' n for the constraint being added turns with J's columns: keep it current.
    const double dj = d_(j), dj1 = d_(j + 1);
    d_(j) = c * dj + s * dj1;
    d_(j + 1) = c * dj1 - s * dj;
  }
  --q_;
  R_.col(q_).setZero();
}

void GoldfarbIdnani::recomputeIterate(const DenseProblem& p, const Eigen::VectorXd& g) {
  // With b_A the right-hand sides of the active set: x = J1 R^-T b_A - J2 J2' g and
  // u = R^-1 (R^-T b_A + J1' g) (the KKT point of the active set taken as equalities).
  for (int i = 0; i < q_; ++i) {
    double s = rhs(p, activeId_(i), activeSign_(i));
    for (int k = 0; k < i; ++k) s -= R_(k, i) * work_(k);
    work_(i) = s / R_(i, i);
  }
  const int free = n_ - q_;
  if (reduced_) {
    // J = [Y, Z Jr]: J' g = [Y' g; Jr' Z' g] and x = J v = Y v1 + Z (Jr v2), v = [work; -work2].
    const int qe = qEq_, nr = nr_;
    if (qe > 0) work2_.head(qe).noalias() = J_.leftCols(qe).transpose() * g;
    tmp_.head(nr).noalias() = J_.rightCols(nr).transpose() * g;
    work2_.tail(nr).noalias() = Jr_.topLeftCorner(nr, nr).transpose() * tmp_.head(nr);
    v_.head(q_) = work_.head(q_);
    v_.tail(free) = -work2_.tail(free);
    tmp_.head(nr).noalias() = Jr_.topLeftCorner(nr, nr) * v_.tail(nr);
    x_.noalias() = J_.rightCols(nr) * tmp_.head(nr);
    if (qe > 0) x_.noalias() += J_.leftCols(qe) * v_.head(qe);
    x0_ = x_;
    w_.head(nr).setZero();
    c0Dirty_ = true;
  } else {
    work2_.noalias() = J_.transpose() * g;
    x_.setZero();
    if (q_ > 0) x_.noalias() += J_.leftCols(q_) * work_.head(q_);
    if (free > 0) x_.noalias() -= J_.rightCols(free) * work2_.tail(free);
  }
  for (int i = q_ - 1; i >= 0; --i) {
    double s = work_(i) + work2_(i);
    for (int k = i + 1; k < q_; ++k) s -= R_(i, k) * u_(k);
    u_(i) = s / R_(i, i);
  }
}

bool GoldfarbIdnani::dropNegativeMultipliers(const DenseProblem& p, const Eigen::VectorXd& g, int& iterations) {
  for (;;) {
    int worst = -1;
    double worstValue = 0, largest = 1.0;
    for (int k = qEq_; k < q_; ++k) largest = std::max(largest, std::abs(u_(k)));
    for (int k = qEq_; k < q_; ++k)
      if (u_(k) < worstValue) {
        worstValue = u_(k);
        worst = k;
      }
    if (worst < 0 || worstValue >= -1e-13 * largest) return true;
    dropFromFactorization(worst);
    ++iterations;
    recomputeIterate(p, g);
  }
}

bool GoldfarbIdnani::addEqualities(const DenseProblem& p, const Eigen::VectorXd& g) {
  // The factorisation of the equalities depends on H, reg and A only: reuse the last one when
  // none of them changed (p.version and the factor are the same).
  eqReused_ = eqCacheValid_ && eqVersion_ == p.version;
  if (eqReused_) {
    J_ = Jeq_;
    q_ = qEq_ = eqCount_;
    if (q_ > 0) R_.topLeftCorner(q_, q_) = Req_.topLeftCorner(q_, q_);
    activeId_.head(q_) = eqId_.head(q_);
    activeSign_.head(q_).setOnes();
    u_.head(q_).setZero();
  } else {
    J_ = J0_;
    for (int k = 0; k < p.ne; ++k) {
      computeD(p, k, +1);
      addToFactorization(k, +1, 0.0);  // a dependent equality is checked for consistency below
    }
    qEq_ = q_;
    Jeq_ = J_;
    eqCount_ = q_;
    if (q_ > 0) Req_.topLeftCorner(q_, q_) = R_.topLeftCorner(q_, q_);
    eqId_.head(q_) = activeId_.head(q_);
    eqVersion_ = p.version;
    eqCacheValid_ = true;
    eqHasCZ_ = false;
  }
  recomputeIterate(p, g);
  for (int k = 0; k < p.ne; ++k) {
    const double residual = std::abs(p.At.col(k).dot(x_) - p.b(k)) / p.eqNorm(k);
    if (residual > feasibilityTolerance_ * (1.0 + std::abs(p.b(k)) / p.eqNorm(k))) return false;
  }
  return true;
}

CoreStatus GoldfarbIdnani::solve(const DenseProblem& p, const Eigen::VectorXd& g, const Eigen::VectorXi* warm,
                                 const CoreLimits& limits, int& iterations) {
  feasibilityTolerance_ = limits.feasibilityTolerance;
  dependencyTolerance_ = limits.dependencyTolerance;
  g_ = &g;
  reduced_ = false;
  R_.setZero();
  q_ = qEq_ = 0;
  status_.setZero();
  mask_.setZero();
  if (!addEqualities(p, g)) return CoreStatus::Infeasible;
  reduce(p, warm != nullptr);
  if (warm != nullptr) {
    bool added = false;
    for (int i = 0; i < p.m; ++i) {
      const int w = (*warm)(i);
      if (w == kInactive) continue;
      const int sign = w == kAtLower ? +1 : -1;
      if (!std::isfinite(sign > 0 ? p.lower(i) : p.upper(i))) continue;
      computeD(p, neCap_ + i, sign);
      added |= addToFactorization(neCap_ + i, sign, 0.0) == AddResult::Added;
    }
    for (int j = 0; j < p.n; ++j) {
      const int w = (*warm)(mCap_ + j);
      if (w == kInactive) continue;
      const int sign = w == kAtLower ? +1 : -1;
      if (!std::isfinite(sign > 0 ? p.lb(j) : p.ub(j))) continue;
      computeD(p, neCap_ + mCap_ + j, sign);
      added |= addToFactorization(neCap_ + mCap_ + j, sign, 0.0) == AddResult::Added;
    }
    if (added) {
      recomputeIterate(p, g);
      dropNegativeMultipliers(p, g, iterations);
    }
  }
  return mainLoop(p, limits, iterations);
}

CoreStatus GoldfarbIdnani::resolveLinearTerm(const DenseProblem& p, const Eigen::VectorXd& g,
                                             const CoreLimits& limits, int& iterations) {
  feasibilityTolerance_ = limits.feasibilityTolerance;
  dependencyTolerance_ = limits.dependencyTolerance;
  g_ = &g;
  for (int k = qEq_; k < q_; ++k)
    if (!std::isfinite(rhs(p, activeId_(k), activeSign_(k)))) {
      warmCopy_ = status_;
      return solve(p, g, &warmCopy_, limits, iterations);
    }
  recomputeIterate(p, g);
  // Equalities skipped as dependent must still hold with the new b.
  for (int k = 0; k < p.ne; ++k) {
    const double residual = std::abs(p.At.col(k).dot(x_) - p.b(k)) / p.eqNorm(k);
    if (residual > feasibilityTolerance_ * (1.0 + std::abs(p.b(k)) / p.eqNorm(k))) return CoreStatus::Infeasible;
  }
  dropNegativeMultipliers(p, g, iterations);
  return mainLoop(p, limits, iterations);
}

void GoldfarbIdnani::reduce(const DenseProblem& p, bool warm) {
  reduced_ = false;
  nr_ = n_ - qEq_;
  if (qEq_ == 0 || p.m == 0) return;
  const int nr = nr_;
  if (!eqHasCZ_) computeCZ(p, warm);
  if (!eqHasCZ_) return;
  Jr_.topLeftCorner(nr, nr).setIdentity();
  x0_ = x_;
  w_.head(nr).setZero();
  c0Dirty_ = true;
  reduced_ = true;
}

void GoldfarbIdnani::computeCZ(const DenseProblem& p, bool warm) {
  // Forming C Z costs m n nr once; each scan then saves m qEq (and each addition about n qEq),
  // so it pays after about n nr / qEq scans. A cold solve of controller-sized problems takes
  // about 1.5 n scans, a warm one a few; matrices that stay the same between solves amortise
  // C Z over all of them.
  const long expectedScans = eqReused_ ? 1000L * n_ : (warm ? 10 : (3L * n_) / 2);
  if (expectedScans * qEq_ <= static_cast<long>(n_) * nr_) return;
  const int nr = nr_;
  // In blocks of at most 64 in every dimension, so that the product's packing buffers stay
  // within Eigen's stack allocation limit (no heap).
  constexpr int kBlock = 64;
  for (int r0 = 0; r0 < p.m; r0 += kBlock) {
    const int rows = std::min(kBlock, p.m - r0);
    for (int c0 = 0; c0 < nr; c0 += kBlock) {
      const int cols = std::min(kBlock, nr - c0);
      auto out = CZ_.block(r0, c0, rows, cols);
      for (int k0 = 0; k0 < n_; k0 += kBlock) {
        const int depth = std::min(kBlock, n_ - k0);
        if (k0 == 0) {
          out.noalias() = p.C.block(r0, k0, rows, depth) * J_.block(k0, qEq_ + c0, depth, cols);
        } else {
          out.noalias() += p.C.block(r0, k0, rows, depth) * J_.block(k0, qEq_ + c0, depth, cols);
        }
      }
    }
  }
  eqHasCZ_ = true;
}

void GoldfarbIdnani::syncX() {
  if (!reduced_) return;
  x_ = x0_;
  x_.noalias() += J_.rightCols(nr_) * w_.head(nr_);
}

bool GoldfarbIdnani::mostViolated(const DenseProblem& p, int& id, int& sign) {
  // Score of a side: (violation - threshold) / |row|, branch-free over all rows; an active row's
  // mask entry (-inf) keeps it out. The thresholds are DenseProblem::prepare's, and a missing
  // side scores -inf. The largest positive score wins.
  id = -1;
  double best = 0;
  const int m = p.m;
  syncX();
  if (m > 0) {
    if (reduced_) {
      if (c0Dirty_) {
        c0_.head(m).noalias() = p.C.topRows(m) * x0_;
        c0Dirty_ = false;
      }
      cx_.head(m) = c0_.head(m);
      cx_.head(m).noalias() += CZ_.topLeftCorner(m, nr_) * w_.head(nr_);
    } else {
      cx_.head(m).noalias() = p.C.topRows(m) * x_;
    }
    const auto cx = cx_.head(m).array();
    const auto inv = p.inverseRowNorm.head(m).array();
    const auto low = (p.lower.head(m).array() - cx - p.lowerThreshold.head(m).array()) * inv;
    const auto up = (cx - p.upper.head(m).array() - p.upperThreshold.head(m).array()) * inv;
    score_.head(m) = low.max(up) + mask_.head(m).array();
    // A vectorised maximum, then the first row that attains it (maxCoeff(&i) is a scalar loop).
    const double v = score_.head(m).maxCoeff();
    if (v > best) {
      int i = 0;
      while (score_(i) != v) ++i;
      best = v;
      id = neCap_ + static_cast<int>(i);
      sign = p.lower(i) - cx_(i) - p.lowerThreshold(i) >= cx_(i) - p.upper(i) - p.upperThreshold(i) ? +1 : -1;
    }
  }
  const auto x = x_.array();
  const auto low = p.lb.array() - x - p.lbThreshold.array();
  const auto up = x - p.ub.array() - p.ubThreshold.array();
  score_.segment(mCap_, p.n) = low.max(up) + mask_.segment(mCap_, p.n).array();
  const double v = score_.segment(mCap_, p.n).maxCoeff();
  if (v > best) {
    int j = 0;
    while (score_(mCap_ + j) != v) ++j;
    id = neCap_ + mCap_ + static_cast<int>(j);
    sign = p.lb(j) - x_(j) - p.lbThreshold(j) >= x_(j) - p.ub(j) - p.ubThreshold(j) ? +1 : -1;
  }
  return id >= 0;
}

CoreStatus GoldfarbIdnani::mainLoop(const DenseProblem& p, const CoreLimits& limits, int& iterations) {
  const CoreStatus s = mainLoopImpl(p, limits, iterations);
  syncX();
  equalityMultipliers();
  return s;
}

void GoldfarbIdnani::equalityMultipliers() {
  // At a solution of the active set, (H + reg I) x + g = N u, so J1' ((H + reg I) x + g) = R u;
  // its first qEq rows give R_eq u_eq = Y' ((H + reg I) x + g) - R_eq,ineq u_ineq.
  if (qEq_ == 0 || g_ == nullptr) return;
  const int qe = qEq_, qi = q_ - qEq_;
  work_.noalias() = factorInput_ * x_;
  work_ += *g_;
  work2_.head(qe).noalias() = J_.leftCols(qe).transpose() * work_;
  if (qi > 0) work2_.head(qe).noalias() -= R_.block(0, qe, qe, qi) * u_.segment(qe, qi);
  R_.topLeftCorner(qe, qe).triangularView<Eigen::Upper>().solveInPlace(work2_.head(qe));
  u_.head(qe) = work2_.head(qe);
}

CoreStatus GoldfarbIdnani::mainLoopImpl(const DenseProblem& p, const CoreLimits& limits, int& iterations) {
  int id = -1, sign = 0;
  while (mostViolated(p, id, sign)) {
    double slack = normalDot(p, id, sign, x_) - rhs(p, id, sign);  // negative while violated
    double newMultiplier = 0;
    computeD(p, id, sign);  // after a removal, dropFromFactorization keeps d current
    bool zCurrent = false;  // after a removal z gains one term (see removeAndUpdateZ)
    for (;;) {
      if (++iterations > limits.maxIterations) return CoreStatus::MaxIterations;
      if (limits.hasDeadline && std::chrono::steady_clock::now() > limits.deadline) return CoreStatus::TimeLimit;
      const int free = n_ - q_;
      if (reduced_) {
        if (!zCurrent) {
          if (free > 0) {
            zr_.head(nr_).noalias() = Jr_.block(0, nr_ - free, nr_, free) * d_.tail(free);
          } else {
            zr_.head(nr_).setZero();
          }
        }
      } else if (!zCurrent) {
        if (free > 0) {
          z_.noalias() = J_.rightCols(free) * d_.tail(free);
        } else {
          z_.setZero();
        }
      }
      // Removing the constraint at `position` rotates only J's columns below q, so z = J2 d2
      // just gains the column that moves from J1 to J2.
      auto removeAndUpdateZ = [&](int position) {
        dropFromFactorization(position);
        if (reduced_) {
          zr_.head(nr_).noalias() += d_(q_) * Jr_.col(q_ - qEq_).head(nr_);
        } else {
          z_.noalias() += d_(q_) * J_.col(q_);
        }
        zCurrent = true;
      };
      // Only the inequalities' multipliers take part in the ratio test: solve with R's lower
      // right block (the equalities' multipliers are recovered once at the end, see
      // equalityMultipliers()).
      const int qi = q_ - qEq_;
      if (qi > 0) {
        // Back substitution by columns (contiguous axpys; Eigen's blocked solver has too much
        // overhead at these sizes).
        r_.segment(qEq_, qi) = d_.segment(qEq_, qi);
        for (int i = qi - 1; i >= 0; --i) {
          const int c = qEq_ + i;
          r_(c) /= R_(c, c);
          if (i > 0) r_.segment(qEq_, i).noalias() -= r_(c) * R_.col(c).segment(qEq_, i);
        }
      }
      // Dual (partial) step: the first active inequality whose multiplier would reach zero;
      // ties keep the lowest position.
      double partial = kInf;
      int leaving = -1;
      for (int k = qEq_; k < q_; ++k) {
        if (r_(k) <= kRatioThreshold) continue;
        const double ratio = u_(k) / r_(k);
        if (ratio < partial) {
          partial = ratio;
          leaving = k;
        }
      }
      const double outside = d_.tail(free).norm();
      const bool primalStep = free > 0 && outside > dependencyTolerance_ * d_.norm() && outside > 0.0;
      if (!primalStep) {
        // The new normal lies in the span of the active ones: only the multipliers move, and
        // if none can be released no point satisfies all constraints.
        if (leaving < 0) return CoreStatus::Infeasible;
        if (qi > 0) u_.segment(qEq_, qi) -= partial * r_.segment(qEq_, qi);
        newMultiplier += partial;
        removeAndUpdateZ(leaving);
        continue;
      }
      const double curvature =
          reduced_ ? d_.tail(free).squaredNorm() : normalDot(p, id, sign, z_);  // = |d2|^2 > 0
      const double full = -slack / curvature;
      const double step = std::min(full, partial);
      if (reduced_) {
        w_.head(nr_).noalias() += step * zr_.head(nr_);
      } else {
        x_ += step * z_;
      }
      slack += step * curvature;
      if (qi > 0) u_.segment(qEq_, qi) -= step * r_.segment(qEq_, qi);
      newMultiplier += step;
      if (full <= partial) {
        addToFactorization(id, sign, newMultiplier);
        break;
      }
      removeAndUpdateZ(leaving);
    }
  }
  return CoreStatus::Optimal;
}

void GoldfarbIdnani::multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const {
  y.setZero();
  z.setZero();
  zBox.setZero();
  for (int k = 0; k < q_; ++k) {
    const int id = activeId_(k);
    const double value = -activeSign_(k) * u_(k);
    if (isEquality(id)) {
      if (id < y.size()) y(id) = value;
    } else if (isRow(id)) {
      if (id - neCap_ < z.size()) z(id - neCap_) = value;
    } else {
      zBox(id - neCap_ - mCap_) = value;
    }
  }
}

}  // namespace dbm::qp_detail
