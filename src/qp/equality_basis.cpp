#include "equality_basis.hpp"

#include "blocked_product.hpp"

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
  v_.setZero(n);
  t_.setZero(n);
  gathered_.setZero(n);
  lu_.setZero(n, neCap);
  reduced_.setZero(n, std::max(neCap, 1));
  varPerm_.setZero(n);
  position_.setZero(n);
  Z_.setZero(n, n);
  ZtZ_.setZero(n, n);
  orthonormal_ = true;
}

void EqualityBasis::compute(const Eigen::MatrixXd& At, int ne, double dependencyTolerance) {
  ne_ = ne;
  rank_ = 0;
  if (reduceVariables(At, dependencyTolerance)) return;
  factorQR(At, dependencyTolerance);
}

bool EqualityBasis::reduceVariables(const Eigen::MatrixXd& At, double dependencyTolerance) {
  const int n = n_, ne = ne_;
  if (ne > 0) lu_.leftCols(ne) = At.leftCols(ne);
  for (int i = 0; i < n; ++i) varPerm_(i) = i;
  for (int k = 0; k < ne; ++k) {
    perm_(k) = k;
    norm0_(k) = lu_.col(k).norm();
  }
  // Right-looking elimination, two pivots at a time: once rows k and k+1 have their pivots,
  // every later row loses its multiples of both in one pass over its column of lu_ (plain
  // loops over contiguous memory, which the compiler vectorises; two rows per pass halve the
  // memory traffic of the single-row update). A row with nothing left is dependent: it moves
  // behind the rows still to come and is not touched again.
  int k = 0, last = ne;
  // Pivot of row `at` (its column fully updated): false (and the row moved behind) when dependent.
  auto takePivot = [&](int at) {
    auto col = lu_.col(at);
    Eigen::Index offset = 0;
    const double big = col.tail(n - at).cwiseAbs().maxCoeff(&offset);
    if (!(big > dependencyTolerance * norm0_(at))) {
      --last;
      if (at != last) {
        lu_.col(at).swap(lu_.col(last));
        std::swap(perm_(at), perm_(last));
        std::swap(norm0_(at), norm0_(last));
      }
      return false;
    }
    const int pivot = at + static_cast<int>(offset);
    if (pivot != at) {
      lu_.row(at).head(ne).swap(lu_.row(pivot).head(ne));
      std::swap(varPerm_(at), varPerm_(pivot));
    }
    return true;
  };
  // Row j loses its multiple of row `at` (entries below `at`).
  auto eliminateOne = [&](int at, int j) {
    const double* __restrict pa = lu_.col(at).data();
    double* __restrict cj = lu_.col(j).data();
    const double l = cj[at] / pa[at];
    cj[at] = l;
    for (int i = at + 1; i < n; ++i) cj[i] -= l * pa[i];
  };
  while (k < last && k < n) {
    if (!takePivot(k)) continue;
    if (k + 1 < last && k + 1 < n) {
      eliminateOne(k, k + 1);
      if (takePivot(k + 1)) {
        const double* __restrict p0 = lu_.col(k).data();
        const double* __restrict p1 = lu_.col(k + 1).data();
        for (int j = k + 2; j < last; ++j) {
          double* __restrict cj = lu_.col(j).data();
          const double l0 = cj[k] / p0[k];
          const double l1 = (cj[k + 1] - l0 * p0[k + 1]) / p1[k + 1];
          cj[k] = l0;
          cj[k + 1] = l1;
          for (int i = k + 2; i < n; ++i) cj[i] -= l0 * p0[i] + l1 * p1[i];
        }
        k += 2;
        continue;
      }
      // Row k + 1 was dependent (and moved behind): the rest lose only row k's multiple, except
      // the row now at k + 1, which already has.
      for (int j = k + 2; j < last; ++j) eliminateOne(k, j);
      if (k + 1 < last) eliminateOne(k, k + 1);
      ++k;
      continue;
    }
    for (int j = k + 1; j < last; ++j) eliminateOne(k, j);
    ++k;
  }
  rank_ = k;
  const int r = rank_, nr = n - r;
  // X = (U1^-1 U2)' solves X U1' = U2' (U1' lower triangular in lu_'s top-left corner); Eigen's
  // blocked triangular solve (its workspace fits the stack at these sizes: no heap).
  auto X = reduced_.topLeftCorner(nr, r);
  if (nr > 0 && r > 0) {
    X = lu_.block(r, 0, nr, r);
    lu_.topLeftCorner(r, r).triangularView<Eigen::Lower>().solveInPlace<Eigen::OnTheRight>(X);
    if (!(X.cwiseAbs().maxCoeff() <= kMaxReducedEntry)) return false;
  }
  // Z = P [-U1^-1 U2; I] is not formed: its products use X and the permutation, and its rows
  // are read from them (zRow).
  for (int i = 0; i < n; ++i) position_(varPerm_(i)) = i;
  orthonormal_ = false;
  ztzValid_ = false;
  return true;
}

const Eigen::MatrixXd& EqualityBasis::ZtZ() {
  // Z'Z = I + W'W with W = U1^-1 U2 = X'; only proximal iterations need it.
  const int r = rank_, nr = n_ - r;
  if (!orthonormal_ && !ztzValid_) {
    auto ZtZ = ZtZ_.topLeftCorner(nr, nr);
    const auto X = reduced_.topLeftCorner(nr, r);
    productInBlocks(X, X.transpose(), ZtZ);
    ZtZ.diagonal().array() += 1.0;
    ztzValid_ = true;
  }
  return ZtZ_;
}

void EqualityBasis::multiplyByZ(const Eigen::MatrixXd& M, int rows, Eigen::MatrixXd& scratch,
                                Eigen::MatrixXd& out) const {
  const int r = rank_, nr = n_ - r;
  auto result = out.topLeftCorner(rows, nr);
  if (orthonormal_) {
    productInBlocks(M.topRows(rows), Z_.leftCols(nr), result);
    return;
  }
  // M Z = M P [-W; I] = (M P)_N - (M P)_B W: the columns of M gathered in pivot order, then one
  // product with r (not n) terms per entry.
  for (int i = 0; i < r; ++i) scratch.col(i).head(rows) = M.col(varPerm_(i)).head(rows);
  for (int i = r; i < n_; ++i) result.col(i - r) = M.col(varPerm_(i)).head(rows);
  if (r > 0) subtractProductInBlocks(scratch.topLeftCorner(rows, r), reduced_.topLeftCorner(nr, r).transpose(), result);
}

void EqualityBasis::factorQR(const Eigen::MatrixXd& At, double dependencyTolerance) {
  const int n = n_, ne = ne_;
  rank_ = 0;
  orthonormal_ = true;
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
  formNullSpace();
}

void EqualityBasis::formNullSpace() {
  // Z = Q [0; I]: the reflectors applied, last first, to the trailing columns of the identity.
  // (The compact WY form, Q = I - V T V', does the same with two matrix products but more
  // flops whenever rank > n - rank, and measured no faster at the controller's sizes.)
  const int n = n_, nr = n - rank_;
  Z_.leftCols(nr).setZero();
  Z_.bottomLeftCorner(nr, nr).setIdentity();
  for (int k = rank_ - 1; k >= 0; --k) reflectColumns(Z_.block(k, 0, n - k, nr), qr_.col(k).tail(n - k - 1), tau_(k));
}

void EqualityBasis::multiplyZt(const Eigen::MatrixXd& M, int cols, Eigen::MatrixXd& scratch,
                               Eigen::MatrixXd& out) const {
  const int r = rank_, nr = n_ - r;
  auto result = out.topLeftCorner(nr, cols);
  if (orthonormal_) {
    productInBlocks(Z_.leftCols(nr).transpose(), M.leftCols(cols), result);
    return;
  }
  // Z' M = [-W' I] P' M = M_N - X M_B, with M's rows gathered in pivot order.
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < r; ++i) scratch(i, j) = M(varPerm_(i), j);
    for (int i = r; i < n_; ++i) result(i - r, j) = M(varPerm_(i), j);
  }
  if (r > 0) subtractProductInBlocks(reduced_.topLeftCorner(nr, r), scratch.topLeftCorner(r, cols), result);
}

void EqualityBasis::applyZt(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  const int r = rank_, nr = n_ - r;
  if (orthonormal_) {
    out.head(nr).noalias() = Z_.leftCols(nr).transpose() * v;
    return;
  }
  for (int i = 0; i < r; ++i) gathered_(i) = v(varPerm_(i));
  for (int i = r; i < n_; ++i) out(i - r) = v(varPerm_(i));
  if (r > 0 && nr > 0) out.head(nr).noalias() -= reduced_.topLeftCorner(nr, r) * gathered_.head(r);
}

void EqualityBasis::addZ(const Eigen::VectorXd& w, Eigen::VectorXd& x) {
  const int r = rank_, nr = n_ - r;
  if (nr == 0) return;
  if (orthonormal_) {
    x.noalias() += Z_.leftCols(nr) * w.head(nr);
    return;
  }
  // Z w = P [-X' w; w].
  if (r > 0) gathered_.head(r).noalias() = reduced_.topLeftCorner(nr, r).transpose() * w.head(nr);
  for (int i = 0; i < r; ++i) x(varPerm_(i)) -= gathered_(i);
  for (int i = r; i < n_; ++i) x(varPerm_(i)) += w(i - r);
}

void EqualityBasis::zRow(int j, Eigen::VectorXd& out) const {
  const int r = rank_, nr = n_ - r;
  if (orthonormal_) {
    out.head(nr) = Z_.row(j).head(nr).transpose();
    return;
  }
  // Row j of P [-X'; I]: minus column i of X for a pivot variable, else a unit row.
  const int i = position_(j);
  if (i < r) {
    out.head(nr) = -reduced_.col(i).head(nr);
  } else {
    out.head(nr).setZero();
    out(i - r) = 1.0;
  }
}

double EqualityBasis::zRowDot(int j, const Eigen::VectorXd& w) const {
  const int r = rank_, nr = n_ - r;
  if (orthonormal_) return Z_.row(j).head(nr).dot(w.head(nr));
  const int i = position_(j);
  return i < r ? -reduced_.col(i).head(nr).dot(w.head(nr)) : w(i - r);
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
  xp.setZero();
  const int r = rank_;
  if (!orthonormal_) {
    // L U1 y = b (rows in the order taken), then x = P [y; 0]. L' is the unit upper triangle of
    // lu_'s leading block and U1' its lower triangle: Eigen's blocked triangular solves.
    for (int i = 0; i < r; ++i) t_(i) = b(perm_(i));
    const auto block = lu_.topLeftCorner(r, r);
    auto t = t_.head(r);
    block.triangularView<Eigen::UnitUpper>().transpose().solveInPlace(t);
    block.triangularView<Eigen::Lower>().transpose().solveInPlace(t);
    for (int i = 0; i < r; ++i) xp(varPerm_(i)) = t_(i);
    return;
  }
  // The independent rows read R11' (Q1' x) = b_P: forward substitution, then x = Q [y; 0].
  for (int i = 0; i < r; ++i) {
    double sum = b(perm_(i));
    for (int k = 0; k < i; ++k) sum -= qr_(k, i) * xp(k);
    xp(i) = sum / qr_(i, i);
  }
  applyQ(xp);
}

void EqualityBasis::solveTransposed(const Eigen::VectorXd& s, Eigen::VectorXd& u) {
  u.head(ne_).setZero();
  const int r = rank_;
  if (!orthonormal_) {
    // On the pivot columns A' u = s reads U1' L' u = s_B: forward with U1' (lu_'s lower
    // triangle), back with L' (its unit upper triangle).
    for (int i = 0; i < r; ++i) t_(i) = s(varPerm_(i));
    const auto block = lu_.topLeftCorner(r, r);
    auto t = t_.head(r);
    block.triangularView<Eigen::Lower>().solveInPlace(t);
    block.triangularView<Eigen::UnitUpper>().solveInPlace(t);
    for (int j = 0; j < r; ++j) u(perm_(j)) = t_(j);
    return;
  }
  // A' P = Q1 R11 on the independent rows: R11 u_P = Q1' s by back substitution.
  v_ = s;
  applyQt(v_);
  for (int i = r - 1; i >= 0; --i) {
    double sum = v_(i);
    for (int k = i + 1; k < r; ++k) sum -= qr_(i, k) * v_(k);
    v_(i) = sum / qr_(i, i);
    u(perm_(i)) = v_(i);
  }
}

}  // namespace dbm::qp_detail
