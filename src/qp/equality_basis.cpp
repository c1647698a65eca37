#include "equality_basis.hpp"

#include "blocked_product.hpp"
#include "triangular_solve.hpp"

#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <utility>

namespace dbm::detail {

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

// Pivot rows per panel of the elimination.
constexpr int kPanel = 4;

// The multipliers l of the first W pivot rows of a panel (pivot columns p[0..W-1] of lu_, pivots
// at k..k+W-1, inv their inverses) in column c, by forward substitution on the panel's block;
// stored in c in place of the entries they eliminate.
template <int W>
void panelMultipliers(const double* const p[kPanel], const double inv[kPanel], int k, double* c, double l[kPanel]) {
  for (int t = 0; t < W; ++t) {
    double v = c[k + t];
    for (int s = 0; s < t; ++s) v -= l[s] * p[s][k + t];
    l[t] = v * inv[t];
    c[k + t] = l[t];
  }
}

// Sum over t < W of l[t] p[t] at entry i (packet or scalar).
template <int W, typename Packet, typename Load>
Packet panelCombination(const Packet* l, Load load) {
  using Eigen::internal::padd;
  using Eigen::internal::pmul;
  Packet sum = pmul(l[0], load(0));
  for (int t = 1; t < W; ++t) sum = padd(sum, pmul(l[t], load(t)));
  return sum;
}

// Column c (and column d, when given) loses its multiples l (m) of the first W pivot rows of a
// panel on entries [begin, end): the inner loop of the elimination, in Eigen's packets (the
// compiler's own vectorisation of such loops spent a quarter of its instructions on loop control
// at these lengths).
template <int W>
void subtractPanelRows(const double* const p[kPanel], const double l[kPanel], const double m[kPanel], int begin,
                       int end, double* __restrict c, double* __restrict d) {
  using namespace Eigen::internal;
  using Packet = packet_traits<double>::type;
  constexpr int kSize = packet_traits<double>::size;
  Packet lp[W], mp[W];
  for (int t = 0; t < W; ++t) {
    lp[t] = pset1<Packet>(l[t]);
    mp[t] = pset1<Packet>(d != nullptr ? m[t] : 0.0);
  }
  int i = begin;
  if (d != nullptr) {
    for (; i + kSize <= end; i += kSize) {
      Packet v[W];
      for (int t = 0; t < W; ++t) v[t] = ploadu<Packet>(p[t] + i);
      const auto at = [&](int t) { return v[t]; };
      pstoreu(c + i, psub(ploadu<Packet>(c + i), panelCombination<W>(lp, at)));
      pstoreu(d + i, psub(ploadu<Packet>(d + i), panelCombination<W>(mp, at)));
    }
  } else {
    for (; i + kSize <= end; i += kSize) {
      const auto at = [&](int t) { return ploadu<Packet>(p[t] + i); };
      pstoreu(c + i, psub(ploadu<Packet>(c + i), panelCombination<W>(lp, at)));
    }
  }
  for (; i < end; ++i) {
    const auto at = [&](int t) { return p[t][i]; };
    c[i] -= panelCombination<W>(l, at);
    if (d != nullptr) d[i] -= panelCombination<W>(m, at);
  }
}

// Column c loses its multiples of the first W pivot rows of the panel at k (entries from k on).
template <int W>
void eliminateByPanel(const double* const p[kPanel], const double inv[kPanel], int k, int n, double* c) {
  double l[kPanel];
  panelMultipliers<W>(p, inv, k, c, l);
  subtractPanelRows<W>(p, l, nullptr, k + W, n, c, nullptr);
}

void eliminateByPanel(int width, const double* const p[kPanel], const double inv[kPanel], int k, int n, double* c) {
  switch (width) {
    case 1: eliminateByPanel<1>(p, inv, k, n, c); break;
    case 2: eliminateByPanel<2>(p, inv, k, n, c); break;
    case 3: eliminateByPanel<3>(p, inv, k, n, c); break;
    case 4: eliminateByPanel<4>(p, inv, k, n, c); break;
    default: break;
  }
}
}  // namespace

void EqualityBasis::allocate(int n, int neCap) {
  n_ = n;
  ne_ = rank_ = 0;
  // The matrices are written (the blocks in use) by compute() before anything reads them:
  // allocated, not zeroed.
  qr_.resize(n, neCap);
  tau_.setZero(neCap);
  norm0_.setZero(neCap);
  norm2_.setZero(neCap);
  exact2_.setZero(neCap);
  perm_.setZero(neCap);
  v_.setZero(n);
  t_.setZero(n);
  gathered_.setZero(n);
  lu_.resize(n, neCap);
  inversePivot_.setZero(std::max(neCap, 1));
  reduced_.resize(n, std::max(neCap, 1));
  varPerm_.setZero(n);
  position_.setZero(n);
  Z_.resize(n, n);
  ZtZ_.resize(n, n);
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
  // Right-looking elimination in panels of up to kPanel rows: the panel's rows take their pivots
  // one at a time (each first losing its multiples of the panel's earlier rows), then every later
  // row loses its multiples of all of them in one pass over its column of lu_ (four multiply-adds
  // per load and store of its entries, two rows per pass). A row with nothing left is
  // dependent: it moves behind the rows still to come and is not touched again, and the row that
  // takes its place joins the panel instead.
  int k = 0, last = ne;
  // Pivot of row `at` (its column fully updated): false (and the row moved behind) when dependent.
  auto takePivot = [&](int at) {
    // Plain loops for the search and the swap: at these lengths Eigen's visitor and its strided
    // row swap cost several times the loads and stores themselves.
    const double* col = lu_.col(at).data();
    int pivot = at;
    double big = std::abs(col[at]);
    for (int i = at + 1; i < n; ++i) {
      const double v = std::abs(col[i]);
      if (v > big) {
        big = v;
        pivot = i;
      }
    }
    if (!(big > dependencyTolerance * norm0_(at))) {
      --last;
      if (at != last) {
        lu_.col(at).swap(lu_.col(last));
        std::swap(perm_(at), perm_(last));
        std::swap(norm0_(at), norm0_(last));
      }
      return false;
    }
    if (pivot != at) {
      double* base = lu_.data();
      const Eigen::Index ld = lu_.outerStride();
      for (int c = 0; c < ne; ++c) std::swap(base[c * ld + at], base[c * ld + pivot]);
      std::swap(varPerm_(at), varPerm_(pivot));
    }
    return true;
  };

  while (k < last && k < n) {
    const double* p[kPanel] = {};
    double* inv = inversePivot_.data() + k;  // the panel's inverse pivots
    int width = 0;
    while (width < kPanel && k + width < last && k + width < n) {
      const int c = k + width;
      eliminateByPanel(width, p, inv, k, n, lu_.col(c).data());
      if (!takePivot(c)) continue;
      p[width] = lu_.col(c).data();
      inv[width] = 1.0 / lu_(c, c);
      ++width;
    }
    const int next = k + width;
    int j = next;
    if (width == kPanel) {
      // Two later rows per pass: each load of the pivot rows serves eight multiply-adds.
      for (; j + 1 < last; j += 2) {
        double la[kPanel], lb[kPanel];
        double* ca = lu_.col(j).data();
        double* cb = lu_.col(j + 1).data();
        panelMultipliers<kPanel>(p, inv, k, ca, la);
        panelMultipliers<kPanel>(p, inv, k, cb, lb);
        subtractPanelRows<kPanel>(p, la, lb, next, n, ca, cb);
      }
    }
    for (; j < last; ++j) eliminateByPanel(width, p, inv, k, n, lu_.col(j).data());
    k = next;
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
  for (int k = rank_ - 1; k >= 0; --k) reflectColumns(v.tail(n_ - k), qr_.col(k).tail(n_ - k - 1), tau_(k));
}

void EqualityBasis::applyQt(Eigen::VectorXd& v) {
  for (int k = 0; k < rank_; ++k) reflectColumns(v.tail(n_ - k), qr_.col(k).tail(n_ - k - 1), tau_(k));
}

void EqualityBasis::particular(const Eigen::VectorXd& b, Eigen::VectorXd& xp) {
  xp.setZero();
  const int r = rank_;
  if (!orthonormal_) {
    // L U1 y = b (rows in the order taken), then x = P [y; 0]. L' is the unit upper triangle of
    // lu_'s leading block and U1' its lower triangle.
    for (int i = 0; i < r; ++i) t_(i) = b(perm_(i));
    // Leading zeros of t stay zero in the forward solve (a unit b, for one, skips most of it).
    int first = 0;
    while (first < r && t_(first) == 0.0) ++first;
    const Eigen::Index ld = lu_.outerStride();
    triangular::solveUnitUpperTransposed(lu_.data() + first * ld + first, ld, r - first, t_.data() + first);
    triangular::solveLowerTransposed(lu_.data(), lu_.outerStride(), r, inversePivot_.data(), t_.data());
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
    triangular::solveLower(lu_.data(), lu_.outerStride(), r, inversePivot_.data(), t_.data());
    triangular::solveUnitUpper(lu_.data(), lu_.outerStride(), r, t_.data());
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

}  // namespace dbm::detail
