#include "goldfarb_idnani.hpp"

#include "blocked_product.hpp"

#include <dbm/qp/result.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::detail {

namespace {
// True when every off-diagonal entry of the square H is zero (stops at the first that is not:
// one or two reads for a dense H).
bool isDiagonal(const Eigen::MatrixXd& H) {
  const Eigen::Index n = H.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    if (j > 0 && (H.col(j).head(j).array() != 0.0).any()) return false;
    if (j + 1 < n && (H.col(j).tail(n - j - 1).array() != 0.0).any()) return false;
  }
  return true;
}
}  // namespace

void GoldfarbIdnani::allocate(int n, int neCap, int mCap, CacheState& cache) {
  cache_ = &cache;
  n_ = n;
  neCap_ = neCap;
  mCap_ = mCap;
  dim_ = n;
  eliminated_ = false;
  // The n x n matrices are written (their working blocks) before they are read: factorize()
  // writes factorInput_, Lr_, Linv_ and J0_, solve() J_ and R_'s working block; allocated, not
  // zeroed (construction stays at the cost of the allocation).
  factorInput_.resize(n, n);
  J0_.resize(n, n);
  J_.resize(n, n);
  R_.resize(n, n);
  x_.setZero(n);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n);
  u_.setZero(n);
  work_.setZero(n);
  work2_.setZero(n);
  cx_.setZero(mCap);
  rowCopy_.setZero(n);
  hv_.setZero(n);
  hw_.setZero(n);
  Linv_.resize(n, n);
  basis_.allocate(n, neCap);
  // The elimination's products (H Z, Z'H Z, C Z and their scratch) only with equalities: a
  // solver built for none never eliminates, and skips three n x n and one mCap x n matrices.
  const int ez = neCap > 0 ? n : 0;
  HZ_.resize(ez, ez);
  scratch_.resize(neCap > 0 ? std::max(n, mCap) : 0, ez);
  Hr_.resize(ez, ez);
  Lr_.resize(n, n);
  CZ_.resize(neCap > 0 ? mCap : 0, ez);
  xp_.setZero(n);
  hxp_.setZero(n);
  w_.setZero(n);
  gw_.setZero(n);
  c0_.setZero(mCap);
  znormal_.setZero(n);
  yElim_.setZero(neCap);
  activeId_.setZero(n);
  activeSign_.setZero(n);
  status_.setZero(mCap + n);
  warmCopy_.setZero(mCap + n);
  dinv_.setZero(n);
  hn_.setZero(n);
  mask_.setZero(mCap + n);
  score_.setZero(mCap + n);
}

bool GoldfarbIdnani::holdsFactorOf(const DenseProblem& p, double& reg) const {
  if (!cache_->factor || !cachedOk_ || eliminates(p) != eliminated_) return false;
  reg = cachedReg_;
  return true;
}

bool GoldfarbIdnani::factorize(const DenseProblem& p, double reg, double dependencyTolerance,
                               double& smallestPivotRatio) {
  const bool eliminate = eliminates(p);
  const bool sameMatrices = cache_->factor && eliminate == eliminated_;
  if (sameMatrices && reg == cachedReg_) {
    smallestPivotRatio = cachedRatio_;
    return cachedOk_;
  }
  eliminated_ = eliminate;
  cache_->factor = true;
  cachedReg_ = reg;
  cachedRatio_ = 0;
  range_ = false;
  if (eliminate) {
    if (!sameMatrices) {
      // Z depends on A only; H Z and Z' H Z on H and A only: a new proximal weight reuses them.
      if (!cache_->null_space) {
        basis_.compute(p.At, p.ne, dependencyTolerance);
        cachedNe_ = p.ne;
        cache_->null_space = true;
        cache_->null_space_rows = false;
      }
      dim_ = basis_.nullity();
      basis_.multiplyByZ(p.H, n_, scratch_, HZ_);
      basis_.multiplyZt(HZ_, dim_, scratch_, Hr_);
    }
    const int nr = dim_;
    // Z'(H + reg I)Z = Z'HZ + reg Z'Z.
    factorInput_.topLeftCorner(nr, nr) = Hr_.topLeftCorner(nr, nr);
    if (reg != 0.0) {
      if (basis_.orthonormal()) {
        factorInput_.topLeftCorner(nr, nr).diagonal().array() += reg;
      } else {
        factorInput_.topLeftCorner(nr, nr) += reg * basis_.ZtZ().topLeftCorner(nr, nr);
      }
    }
    Lr_.topLeftCorner(nr, nr) = factorInput_.topLeftCorner(nr, nr);
    Eigen::Ref<Eigen::MatrixXd> block(Lr_.topLeftCorner(nr, nr));
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> inPlace(block);  // factorises Lr_ in place, no heap
    cachedOk_ = nr == 0 || inPlace.info() == Eigen::Success;
  } else if (isDiagonal(p.H)) {
    // A diagonal H (the PRIMAL* problems of Maros-Meszaros: rank n - 1) needs no O(n^3)
    // factorisation: L = diag(sqrt(H_ii + reg)) and J0 = L^-1, the values Eigen's LLT and
    // formInverseFactor give for it.
    dim_ = n_;
    double maxDiag = 0, minPivot = kInf;
    cachedOk_ = true;
    for (int i = 0; i < n_; ++i) {
      const double v = p.H(i, i) + reg;
      if (!(v > 0)) {
        cachedOk_ = false;
        break;
      }
      const double l = std::sqrt(v);
      maxDiag = std::max(maxDiag, v);
      minPivot = std::min(minPivot, l * l);
      hv_(i) = 1.0 / l;
    }
    if (!cachedOk_) {
      smallestPivotRatio = 0;
      return false;
    }
    cachedRatio_ = maxDiag > 0 ? minPivot / maxDiag : 0.0;
    smallestPivotRatio = cachedRatio_;
    range_ = n_ >= kRangeDimension;
    if (range_) {
      for (int i = 0; i < n_; ++i) dinv_(i) = 1.0 / (p.H(i, i) + reg);
    } else {
      J0_.setZero();
      J0_.diagonal() = hv_;
    }
    return true;
  } else {
    dim_ = n_;
    factorInput_ = p.H;
    factorInput_.diagonal().array() += reg;
    // In place in Lr_ (no heap), as above: the constructor then sizes Lr_ only, where an
    // Eigen::LLT member would have to be sized by factorising an n x n matrix (O(n^3)).
    Lr_ = factorInput_;
    Eigen::Ref<Eigen::MatrixXd> whole(Lr_);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> inPlace(whole);
    cachedOk_ = inPlace.info() == Eigen::Success;
  }
  if (!cachedOk_) {
    smallestPivotRatio = 0;
    return false;
  }
  const Eigen::MatrixXd& L = Lr_;  // L in the lower triangle
  double maxDiag = 0, minPivot = kInf;
  for (int i = 0; i < dim_; ++i) {
    maxDiag = std::max(maxDiag, factorInput_(i, i));
    minPivot = std::min(minPivot, L(i, i) * L(i, i));
  }
  cachedRatio_ = dim_ == 0 ? 1.0 : (maxDiag > 0 ? minPivot / maxDiag : 0.0);
  smallestPivotRatio = cachedRatio_;
  formInverseFactor(L);
  return true;
}

void GoldfarbIdnani::formInverseFactor(const Eigen::MatrixXd& L) {
  // L^-1 by right-looking forward substitution (contiguous column updates that vectorise),
  // then J0 = L^-T.
  const int dim = dim_;
  auto Li = Linv_.topLeftCorner(dim, dim);
  Li.setIdentity();
  for (int i = 0; i < dim; ++i) {
    Li.row(i).head(i + 1) /= L(i, i);
    const int below = dim - i - 1;
    if (below > 0) Li.block(i + 1, 0, below, i + 1).noalias() -= L.col(i).segment(i + 1, below) * Li.row(i).head(i + 1);
  }
  J0_.topLeftCorner(dim, dim) = Li.transpose();
}

double GoldfarbIdnani::normalDot(const DenseProblem& p, int id, int sign, const Eigen::VectorXd& v) const {
  if (isRow(id)) return sign * p.C.row(id - neCap_).dot(v);
  return sign * v(id - neCap_ - mCap_);
}

double GoldfarbIdnani::rhs(const DenseProblem& p, int id, int sign) const {
  if (isRow(id)) return sign > 0 ? p.lower(id - neCap_) : -p.upper(id - neCap_);
  const int j = id - neCap_ - mCap_;
  return sign > 0 ? p.lb(j) : -p.ub(j);
}

void GoldfarbIdnani::computeD(const DenseProblem& p, int id, int sign) {
  if (range_) {
    computeRange(p, id, sign);
    return;
  }
  const int dim = dim_;
  if (eliminated_) {
    // The normal in w-space, Z' n: a row of C Z, or computed now; for a bound, a row of Z.
    double rowNorm = 1.0;
    if (isRow(id)) {
      const int i = id - neCap_;
      rowNorm = p.row_norm(i);
      if (cache_->null_space_rows) {
        znormal_.head(dim) = CZ_.row(i).head(dim).transpose();
      } else {
        rowCopy_ = p.C.row(i).transpose();  // contiguous copy of the row
        basis_.applyZt(rowCopy_, znormal_);
      }
    } else {
      basis_.zRow(id - neCap_ - mCap_, znormal_);
    }
    // A row in the span of the equalities' rows (to the dependency tolerance, relative to its
    // own norm) is constant on the affine set: its normal in w-space is rounding noise, which
    // the tests below (relative to d itself) cannot tell from a direction. It is taken as 0:
    // such a row is never added, and a violated one proves infeasibility.
    if (znormal_.head(dim).norm() <= dependencyTolerance_ * rowNorm) znormal_.head(dim).setZero();
    d_.head(dim).noalias() = J_.topLeftCorner(dim, dim).transpose() * znormal_.head(dim);
  } else if (isRow(id)) {
    rowCopy_ = p.C.row(id - neCap_).transpose();  // contiguous copy of the row
    d_.noalias() = J_.transpose() * rowCopy_;
  } else {
    d_ = J_.row(id - neCap_ - mCap_).transpose();
  }
  if (sign < 0) d_.head(dim) = -d_.head(dim);
}

void GoldfarbIdnani::rotateColumnsOfJ(int j, double c, double s) {
  // Columns are contiguous: a plain loop over two arrays vectorises.
  double* __restrict a = J_.col(j).data();
  double* __restrict b = J_.col(j + 1).data();
  const int len = dim_;
  for (int i = 0; i < len; ++i) {
    const double ai = a[i], bi = b[i];
    a[i] = c * ai + s * bi;
    b[i] = c * bi - s * ai;
  }
}

GoldfarbIdnani::AddResult GoldfarbIdnani::addToFactorization(int id, int sign, double multiplier) {
  if (range_) return addRange(id, sign, multiplier);
  const int dim = dim_;
  if (q_ >= dim) return AddResult::Dependent;
  const double outside = d_.segment(q_, dim - q_).norm();
  if (outside <= dependencyTolerance_ * d_.head(dim).norm() || outside == 0.0) return AddResult::Dependent;
  // One Householder reflection P maps d's entries q..dim-1 onto entry q; J's columns q..dim-1
  // turn by the same P (J <- J P keeps J' H J = I), so that J' n stays equal to d. (A sweep of
  // Givens rotations does the same with 1.5x the flops and a chain of square roots.)
  const int len = dim - q_;
  if (len > 1) {
    auto essential = hv_.head(len - 1);
    double tau = 0, beta = 0;
    d_.segment(q_, len).makeHouseholder(essential, tau, beta);
    if (tau != 0.0) J_.block(0, q_, dim, len).applyHouseholderOnTheRight(essential, tau, hw_.data());
    if (beta < 0) {  // keep R's diagonal positive: turn J's column q around
      beta = -beta;
      J_.col(q_).head(dim) *= -1.0;
    }
    d_(q_) = beta;
    d_.segment(q_ + 1, len - 1).setZero();
  } else if (d_(q_) < 0) {
    d_(q_) = -d_(q_);
    J_.col(q_).head(dim) *= -1.0;
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  activeId_(q_) = id;
  activeSign_(q_) = sign;
  u_(q_) = multiplier;
  status_(id - neCap_) = sign > 0 ? kAtLower : kAtUpper;
  mask_(id - neCap_) = -kInf;
  ++q_;
  return AddResult::Added;
}

void GoldfarbIdnani::backSubstituteActive(int active) {
  if (active <= 0) return;
  double* __restrict r = r_.data();
  const double* R = R_.data();
  const Eigen::Index ld = R_.outerStride();
  for (int i = 0; i < active; ++i) r[i] = d_(i);
  for (int c = active - 1; c >= 0; --c) {
    const double* __restrict col = R + c * ld;
    const double rc = r[c] / col[c];
    r[c] = rc;
    for (int i = 0; i < c; ++i) r[i] -= rc * col[i];
  }
}

int GoldfarbIdnani::leavingConstraint(int active, double& partial) const {
  partial = kInf;
  int leaving = -1;
  for (int k = 0; k < active; ++k) {
    if (r_(k) <= kRatioThreshold) continue;
    const double ratio = u_(k) / r_(k);
    if (ratio < partial) {
      partial = ratio;
      leaving = k;
    }
  }
  return leaving;
}

void GoldfarbIdnani::dropFromFactorization(int position) {
  const int id = activeId_(position);
  status_(id - neCap_) = kInactive;
  mask_(id - neCap_) = 0.0;
  for (int k = position; k < q_ - 1; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    activeId_(k) = activeId_(k + 1);
    activeSign_(k) = activeSign_(k + 1);
    u_(k) = u_(k + 1);
    if (range_ && isRow(activeId_(k))) J_.col(k) = J_.col(k + 1);  // U's column moves along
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
    if (!range_) rotateColumnsOfJ(j, c, s);
    // d = J' n for the constraint being added turns with J's columns: keep it current.
    const double dj = d_(j), dj1 = d_(j + 1);
    d_(j) = c * dj + s * dj1;
    d_(j + 1) = c * dj1 - s * dj;
  }
  --q_;
  R_.col(q_).setZero();
  // Range-space mode: the last entry of the rotated l leaves R's span for the entering
  // constraint's curvature.
  if (range_) curv_ += d_(q_) * d_(q_);
}

void GoldfarbIdnani::recomputeIterate(const DenseProblem& p, const Eigen::VectorXd& g) {
  if (range_) {
    recomputeIterateRange(p, g);
    return;
  }
  // With b_A the right-hand sides of the active set: v = J1 R^-T b_A - J2 J2' g and
  // u = R^-1 (R^-T b_A + J1' g) (the KKT point of the active set taken as equalities). When
  // eliminating, v is w, b_A is taken relative to xp and g is the reduced gradient
  // Z'(g + (H + reg I) xp).
  for (int i = 0; i < q_; ++i) {
    double s = rhs(p, activeId_(i), activeSign_(i));
    if (eliminated_) s -= normalDot(p, activeId_(i), activeSign_(i), xp_);
    for (int k = 0; k < i; ++k) s -= R_(k, i) * work_(k);
    work_(i) = s / R_(i, i);
  }
  const int dim = dim_, free = dim - q_;
  const auto J = J_.topLeftCorner(dim, dim);
  if (eliminated_) {
    hw_ = hxp_ + g;
    basis_.applyZt(hw_, gw_);
    work2_.head(dim).noalias() = J.transpose() * gw_.head(dim);
  } else {
    work2_.noalias() = J_.transpose() * g;
  }
  // v = J [work; -work2] from its two parts.
  auto v = eliminated_ ? w_.head(dim) : x_.head(dim);
  v.setZero();
  if (q_ > 0) v.noalias() += J.leftCols(q_) * work_.head(q_);
  if (free > 0) v.noalias() -= J.rightCols(free) * work2_.segment(q_, free);
  for (int i = q_ - 1; i >= 0; --i) {
    double s = work_(i) + work2_(i);
    for (int k = i + 1; k < q_; ++k) s -= R_(i, k) * u_(k);
    u_(i) = s / R_(i, i);
  }
  syncX();
}

bool GoldfarbIdnani::dropNegativeMultipliers(const DenseProblem& p, const Eigen::VectorXd& g, int& iterations) {
  for (;;) {
    int worst = -1;
    double worstValue = 0, largest = 1.0;
    for (int k = 0; k < q_; ++k) largest = std::max(largest, std::abs(u_(k)));
    for (int k = 0; k < q_; ++k)
      if (u_(k) < worstValue) {
        worstValue = u_(k);
        worst = k;
      }
    if (worst < 0 || worstValue >= -kNegligibleMultiplier * largest) return true;
    dropFromFactorization(worst);
    ++iterations;
    recomputeIterate(p, g);
  }
}

bool GoldfarbIdnani::placeEqualities(const DenseProblem& p) {
  basis_.particular(p.b, xp_);
  // Equalities found dependent must hold at xp too.
  for (int k = 0; k < p.ne; ++k) {
    const double residual = std::abs(p.At.col(k).dot(xp_) - p.b(k)) / p.eq_norm(k);
    if (residual > feasibilityTolerance_ * (1.0 + std::abs(p.b(k)) / p.eq_norm(k))) return false;
  }
  hxp_.noalias() = p.H * xp_;
  hxp_ += cachedReg_ * xp_;
  c0Dirty_ = true;
  return true;
}

void GoldfarbIdnani::startEliminated(const DenseProblem& p, bool warm) {
  J_.topLeftCorner(dim_, dim_) = J0_.topLeftCorner(dim_, dim_);
  if (cache_->null_space_rows || p.m == 0) return;
  // Forming C Z costs m n dim once; each scan then costs m dim instead of m n (C x), so it pays
  // after n dim / (n - dim) scans. A cold solve of controller-sized problems takes about 1.5 n
  // scans, a warm one a few; matrices that stay the same between solves amortise C Z over all
  // of them.
  const long expectedScans = cache_->repeated_matrices ? 1000L * n_ : (warm ? 10 : (3L * n_) / 2);
  if (expectedScans * (n_ - dim_) > static_cast<long>(n_) * dim_) formCZ(p);
}

void GoldfarbIdnani::formCZ(const DenseProblem& p) {
  basis_.multiplyByZ(p.C, p.m, scratch_, CZ_);
  cache_->null_space_rows = true;
}

CoreStatus GoldfarbIdnani::solve(const DenseProblem& p, const Eigen::VectorXd& g, const Eigen::VectorXi* warm,
                                 const CoreLimits& limits, int& iterations) {
  feasibilityTolerance_ = limits.feasibility_tolerance;
  dependencyTolerance_ = limits.dependency_tolerance;
  g_ = &g;
  scanAtX_ = false;
  R_.topLeftCorner(dim_, dim_).setZero();  // only the working block is ever read
  q_ = 0;
  shortCount_ = 0;
  status_.setZero();
  mask_.setZero();
  if (eliminated_) {
    if (!placeEqualities(p)) return CoreStatus::Infeasible;
    startEliminated(p, warm != nullptr);
  } else if (!range_) {
    J_ = J0_;
  }
  cache_->repeated_matrices = true;
  // Adding the warm set needs only the normals (not the iterate): one iterate afterwards.
  bool added = false;
  if (warm != nullptr) {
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
  }
  recomputeIterate(p, g);
  if (added) dropNegativeMultipliers(p, g, iterations);
  return mainLoop(p, limits, iterations);
}

CoreStatus GoldfarbIdnani::resolveLinearTerm(const DenseProblem& p, const Eigen::VectorXd& g, const CoreLimits& limits,
                                             int& iterations) {
  feasibilityTolerance_ = limits.feasibility_tolerance;
  dependencyTolerance_ = limits.dependency_tolerance;
  g_ = &g;
  scanAtX_ = false;
  shortCount_ = 0;
  for (int k = 0; k < q_; ++k)
    if (!std::isfinite(rhs(p, activeId_(k), activeSign_(k)))) {
      warmCopy_ = status_;
      return solve(p, g, &warmCopy_, limits, iterations);
    }
  if (eliminated_ && !placeEqualities(p)) return CoreStatus::Infeasible;  // b may have changed
  recomputeIterate(p, g);
  dropNegativeMultipliers(p, g, iterations);
  return mainLoop(p, limits, iterations);
}

void GoldfarbIdnani::syncX() {
  if (!eliminated_) return;
  x_ = xp_;
  basis_.addZ(w_, x_);
}

double GoldfarbIdnani::score(const DenseProblem& p, int index, double v, int& sign, double& slack) const {
  bool lowerSide = true;
  const double value = p.sideScore(index, v, lowerSide);
  sign = lowerSide ? +1 : -1;
  if (index < mCap_) {
    slack = lowerSide ? v - p.lower(index) : p.upper(index) - v;
  } else {
    slack = lowerSide ? v - p.lb(index - mCap_) : p.ub(index - mCap_) - v;
  }
  return value;
}

bool GoldfarbIdnani::chooseViolated(const DenseProblem& p, int& id, int& sign, double& slack) {
  // Shortlisted rows are evaluated from C Z and c0 = C xp, so a stale c0 needs the full scan.
  const bool staleC0 = eliminated_ && cache_->null_space_rows && c0Dirty_;
  if (shortCount_ > 0 && !staleC0 && fromShortlist(p, id, sign, slack)) return true;
  return fullScan(p, id, sign, slack);
}

bool GoldfarbIdnani::fromShortlist(const DenseProblem& p, int& id, int& sign, double& slack) {
  const bool fromCZ = eliminated_ && cache_->null_space_rows;
  if (!fromCZ) syncX();
  int bestK = -1;
  double best = 0;
  for (int k = 0; k < shortCount_; ++k) {
    const int index = shortlist_[k];
    if (status_(index) != kInactive) continue;
    double v;
    if (index < mCap_) {
      v = fromCZ ? c0_(index) + CZ_.row(index).head(dim_).dot(w_.head(dim_)) : p.C.row(index).dot(x_);
    } else {
      const int j = index - mCap_;
      v = fromCZ ? xp_(j) + basis_.zRowDot(j, w_) : x_(j);
    }
    int s = 0;
    double sl = 0;
    const double value = score(p, index, v, s, sl);
    if (value > best) {
      best = value;
      bestK = k;
      sign = s;
      slack = sl;
    }
  }
  if (bestK < 0) {
    shortCount_ = 0;
    return false;
  }
  const int index = shortlist_[bestK];
  id = neCap_ + index;
  shortlist_[bestK] = shortlist_[--shortCount_];
  return true;
}

bool GoldfarbIdnani::fullScan(const DenseProblem& p, int& id, int& sign, double& slack) {
  // Score of a side: (violation - threshold) / |row|, branch-free over all rows; an active row's
  // mask entry (-inf) keeps it out. The thresholds are DenseProblem::prepare's, and a missing
  // side scores -inf.
  const int m = p.m;
  syncX();
  if (m > 0) {
    if (eliminated_ && cache_->null_space_rows) {
      if (c0Dirty_) {
        c0_.head(m).noalias() = p.C.topRows(m) * xp_;
        c0Dirty_ = false;
      }
      cx_.head(m) = c0_.head(m);
      if (dim_ > 0) cx_.head(m).noalias() += CZ_.topLeftCorner(m, dim_) * w_.head(dim_);
    } else {
      cx_.head(m).noalias() = p.C.topRows(m) * x_;
    }
    const auto cx = cx_.head(m).array();
    const auto inv = p.inverse_row_norm.head(m).array();
    const auto low = (p.lower.head(m).array() - cx - p.lower_threshold.head(m).array()) * inv;
    const auto up = (cx - p.upper.head(m).array() - p.upper_threshold.head(m).array()) * inv;
    score_.head(m) = low.max(up) + mask_.head(m).array();
  }
  {
    const auto x = x_.array();
    const auto low = p.lb.array() - x - p.lb_threshold.array();
    const auto up = x - p.ub.array() - p.ub_threshold.array();
    score_.segment(mCap_, p.n) = low.max(up) + mask_.segment(mCap_, p.n).array();
  }
  // The kShortlist + 1 largest positive scores, in decreasing order (first index on ties).
  shortCount_ = 0;
  auto consider = [&](int index) {
    const double s = score_(index);
    if (!(s > 0)) return;
    if (shortCount_ == kShortlist + 1 && !(s > shortScore_[kShortlist])) return;
    int k = shortCount_ < kShortlist + 1 ? shortCount_++ : kShortlist;
    while (k > 0 && shortScore_[k - 1] < s) {
      shortScore_[k] = shortScore_[k - 1];
      shortlist_[k] = shortlist_[k - 1];
      --k;
    }
    shortScore_[k] = s;
    shortlist_[k] = index;
  };
  // A vectorised maximum first: most scans find few violated rows, so only those are visited.
  if (m > 0 && score_.head(m).maxCoeff() > 0)
    for (int i = 0; i < m; ++i) consider(i);
  if (score_.segment(mCap_, p.n).maxCoeff() > 0)
    for (int j = 0; j < p.n; ++j) consider(mCap_ + j);
  if (shortCount_ == 0) return false;
  const int index = shortlist_[0];
  const double v = index < mCap_ ? cx_(index) : x_(index - mCap_);
  score(p, index, v, sign, slack);
  id = neCap_ + index;
  // The rest stay for the next choices.
  for (int k = 1; k < shortCount_; ++k) shortlist_[k - 1] = shortlist_[k];
  --shortCount_;
  return true;
}

CoreStatus GoldfarbIdnani::mainLoop(const DenseProblem& p, const CoreLimits& limits, int& iterations) {
  scanAtX_ = false;
  CoreStatus s = mainLoopImpl(p, limits, iterations);
  if (s == CoreStatus::Infeasible && range_) {
    // The verdict is the null-space method's: from the same active set, on J0 = D^-1/2.
    leaveRangeSpace(p);
    warmCopy_ = status_;
    return solve(p, *g_, &warmCopy_, limits, iterations);
  }
  // Only a full scan that found nothing ends an optimal solve, and nothing moved after it.
  scanAtX_ = s == CoreStatus::Optimal;
  syncX();
  equalityMultipliers(p);
  return s;
}

void GoldfarbIdnani::equalityMultipliers(const DenseProblem& p) {
  // A' y = (H + reg I) x + g - N u (the convention H x + g = A' y + N u, N the active
  // inequalities' normals), solved on the factorisation of A.
  if (g_ == nullptr || !eliminated_) return;
  work_.noalias() = p.H * x_;
  work_ += cachedReg_ * x_ + *g_;
  for (int k = 0; k < q_; ++k) {
    const int id = activeId_(k);
    const double value = activeSign_(k) * u_(k);
    if (isRow(id)) {
      work_ -= value * p.C.row(id - neCap_).transpose();
    } else {
      work_(id - neCap_ - mCap_) -= value;
    }
  }
  basis_.solveTransposed(work_, yElim_);
}

CoreStatus GoldfarbIdnani::mainLoopImpl(const DenseProblem& p, const CoreLimits& limits, int& iterations) {
  if (range_) return mainLoopRange(p, limits, iterations);
  int id = -1, sign = 0;
  const int dim = dim_;
  // The working iterate: x itself, or w when the equalities are eliminated (x = xp + Z w).
  auto v = eliminated_ ? w_.head(dim) : x_.head(dim);
  auto z = z_.head(dim);
  double slack = 0;  // of the constraint being added: negative while violated
  while (chooseViolated(p, id, sign, slack)) {
    double newMultiplier = 0;
    computeD(p, id, sign);  // after a removal, dropFromFactorization keeps d current
    bool zCurrent = false;  // after a removal z gains one term (see removeAndUpdateZ)
    for (;;) {
      if (++iterations > limits.max_iterations) return CoreStatus::MaxIterations;
      if (limits.has_deadline && std::chrono::steady_clock::now() > limits.deadline) return CoreStatus::TimeLimit;
      const int free = dim - q_;
      if (!zCurrent) {
        if (free > 0) {
          z.noalias() = J_.block(0, q_, dim, free) * d_.segment(q_, free);
        } else {
          z.setZero();
        }
      }
      // Removing the constraint at `position` rotates only J's columns below q, so z = J2 d2
      // just gains the column that moves from J1 to J2.
      auto removeAndUpdateZ = [&](int position) {
        dropFromFactorization(position);
        z.noalias() += d_(q_) * J_.col(q_).head(dim);
        zCurrent = true;
      };
      const int qi = q_;
      backSubstituteActive(qi);  // r = R^-1 d1
      double partial = kInf;
      const int leaving = leavingConstraint(qi, partial);
      const double outside = free > 0 ? d_.segment(q_, free).norm() : 0.0;
      const bool primalStep = free > 0 && outside > dependencyTolerance_ * d_.head(dim).norm() && outside > 0.0;
      if (!primalStep) {
        // The new normal lies in the span of the active ones: only the multipliers move, and
        // if none can be released no point satisfies all constraints.
        if (leaving < 0) return CoreStatus::Infeasible;
        if (qi > 0) u_.head(qi) -= partial * r_.head(qi);
        newMultiplier += partial;
        removeAndUpdateZ(leaving);
        continue;
      }
      // The slack's rate along z: n'z in x-space, which is |d2|^2 (> 0) in exact arithmetic.
      const double curvature = eliminated_ ? outside * outside : normalDot(p, id, sign, z_);
      const double full = -slack / curvature;
      const double step = std::min(full, partial);
      v.noalias() += step * z;
      slack += step * curvature;
      if (qi > 0) u_.head(qi) -= step * r_.head(qi);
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
  if (eliminated_) {
    const int ne = std::min<int>(static_cast<int>(y.size()), cachedNe_);
    for (int k = 0; k < ne; ++k) y(k) = -yElim_(k);
  }
  for (int k = 0; k < q_; ++k) {
    const int id = activeId_(k);
    const double value = -activeSign_(k) * u_(k);
    if (isRow(id)) {
      if (id - neCap_ < z.size()) z(id - neCap_) = value;
    } else {
      zBox(id - neCap_ - mCap_) = value;
    }
  }
}

}  // namespace dbm::detail
