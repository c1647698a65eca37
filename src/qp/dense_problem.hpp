#pragma once
// A QP copied into solver-owned storage, so the solver can relax or extend it (least-violation
// phases) without allocating. Only the first ne rows of A and m rows of C are in use.
#include <dbm/qp/result.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace dbm::detail {

// The entries of QPResult::active_set (and of the warm sets), as the ints the workspace stores.
constexpr int kInactive = toInt(ActiveBound::Inactive);
constexpr int kAtLower = toInt(ActiveBound::AtLower);
constexpr int kAtUpper = toInt(ActiveBound::AtUpper);

struct DenseProblem {
  int n = 0;
  int ne = 0;
  int m = 0;
  int ne_cap = 0;
  int m_cap = 0;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd At;  ///< n x neCap: column k is row k of A
  Eigen::VectorXd b;
  Eigen::VectorXd lower, upper;  ///< size mCap, +-inf for a missing side
  Eigen::VectorXd lb, ub;        ///< size n, +-inf for a missing bound
  Eigen::VectorXd eq_norm;       ///< norms of the rows of A (1 for a zero row)
  Eigen::VectorXd row_norm;      ///< norms of the rows of C (1 for a zero row)
  Eigen::MatrixXd C;             ///< mCap x n (copied as given: no transpose)
  // Scan thresholds: a side is violated when its raw violation exceeds
  // tol * (|row| + |bound|), i.e. tol * (1 + |bound| / |row|) per unit row norm.
  Eigen::VectorXd inverse_row_norm, lower_threshold, upper_threshold;  // size mCap
  Eigen::VectorXd lb_threshold, ub_threshold;                          // size n
  double tolerance = 1e-9;        ///< the feasibility tolerance of the thresholds (set by prepare)
  double h_min_eigenvalue = 0.0;  ///< the caller's lower bound on lambda_min(H) (0: none)

  void allocate(int variables, int equalityCapacity, int inequalityCapacity) {
    n = variables;
    ne_cap = equalityCapacity;
    m_cap = inequalityCapacity;
    ne = m = 0;
    // H, At and C are written (the parts in use) before they are read: allocated, not zeroed, so
    // that construction does no O(n^2) work beyond the allocation (untouched pages cost nothing).
    H.resize(n, n);
    g.setZero(n);
    At.resize(n, ne_cap);
    b.setZero(ne_cap);
    lower.setZero(m_cap);
    upper.setZero(m_cap);
    lb.setZero(n);
    ub.setZero(n);
    eq_norm.setOnes(ne_cap);
    row_norm.setOnes(m_cap);
    C.resize(m_cap, n);
    inverse_row_norm.setOnes(m_cap);
    lower_threshold.setZero(m_cap);
    upper_threshold.setZero(m_cap);
    lb_threshold.setZero(n);
    ub_threshold.setZero(n);
  }

  /// Recomputes the scan thresholds for the rows in use, and first the row norms unless they
  /// are current (the copy functions below compute them); call after every change of the data.
  void prepare(double tolerance, bool recomputeNorms = true) {
    this->tolerance = tolerance;
    if (recomputeNorms) computeRowNorms();
    if (m > 0) {
      const auto norm = row_norm.head(m).array();
      inverse_row_norm.head(m) = norm.inverse().matrix();
      lower_threshold.head(m) = (tolerance * (norm + lower.head(m).array().abs())).matrix();  // inf for a missing side
      upper_threshold.head(m) = (tolerance * (norm + upper.head(m).array().abs())).matrix();
    }
    lb_threshold = tolerance * (1.0 + lb.array().abs());
    ub_threshold = tolerance * (1.0 + ub.array().abs());
  }

  /// The final-scan score of constraint `index` (row i of C, or mCap + j for the bound of x_j)
  /// at the value v of its row (or of x_j): (violation - threshold) per unit row norm on its
  /// worse side, > 0 when violated; lowerSide tells which side that is.
  double sideScore(int index, double v, bool& lowerSide) const {
    double low, up;
    if (index < m_cap) {
      low = (lower(index) - v - lower_threshold(index)) * inverse_row_norm(index);
      up = (v - upper(index) - upper_threshold(index)) * inverse_row_norm(index);
    } else {
      const int j = index - m_cap;
      low = lb(j) - v - lb_threshold(j);
      up = v - ub(j) - ub_threshold(j);
    }
    lowerSide = low >= up;
    return std::max(low, up);
  }

  // Copy a matrix in and gather what its checks and the scans need, in the same pass (A's row
  // norms by computeEqualityNorms, C's squared ones during the copy, both finished as
  // computeRowNorms finishes them). Each returns false when an entry is not finite (or so large
  // that its square overflows: the caller then checks entry by entry).
  double h_max = 0.0;        ///< max |H_ij| of the copy
  double h_scale = 1.0;      ///< max(1, h_max)
  double h_asymmetry = 0.0;  ///< max |H_ij - H_ji| of the copy

  bool copyH(const Eigen::Ref<const Eigen::MatrixXd>& given) {
    // One pass: the copy, the largest |entry| and the sum of (v - v), which is 0 unless an entry
    // is inf or NaN; in Eigen's packets, as the compiler would not vectorise these reductions.
    // The symmetry over the copy afterwards.
    using namespace Eigen::internal;
    using Packet = packet_traits<double>::type;
    constexpr int kSize = packet_traits<double>::size;
    Packet big = pset1<Packet>(0.0), bad = big;
    double bigTail = 0.0, badTail = 0.0;
    for (int j = 0; j < n; ++j) {
      const double* __restrict src = given.col(j).data();
      double* __restrict dst = H.col(j).data();
      int i = 0;
      for (; i + kSize <= n; i += kSize) {
        const Packet v = ploadu<Packet>(src + i);
        pstoreu(dst + i, v);
        big = pmax(big, pabs(v));
        bad = padd(bad, psub(v, v));
      }
      for (; i < n; ++i) {
        const double v = src[i];
        dst[i] = v;
        bigTail = std::max(bigTail, std::abs(v));
        badTail += v - v;
      }
    }
    if (!(predux(bad) + badTail == 0.0)) return false;
    h_max = std::max(predux_max(big), bigTail);
    h_scale = std::max(1.0, h_max);
    h_asymmetry = asymmetry();
    return true;
  }

  // max |H_ij - H_ji| of the copy: tiles of one packet's width below the diagonal against their
  // transposes above it (loads of contiguous columns, transposed in registers), and plain loops
  // for the diagonal tiles and the rows beyond the last full tile.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"  // PacketBlock of an SSE/AVX type, as in Eigen
  double asymmetry() const {
    using namespace Eigen::internal;
    using Packet = packet_traits<double>::type;
    constexpr int kSize = packet_traits<double>::size;
    const int full = n - n % kSize;
    Packet worst = pset1<Packet>(0.0);
    for (int jb = 0; jb < full; jb += kSize)
      for (int ib = jb + kSize; ib < full; ib += kSize) {
        PacketBlock<Packet, kSize> below, above;
        for (int t = 0; t < kSize; ++t) {
          below.packet[t] = ploadu<Packet>(&H(ib, jb + t));  // column jb + t of the lower tile
          above.packet[t] = ploadu<Packet>(&H(jb, ib + t));  // column ib + t of the upper tile
        }
        ptranspose(above);  // above.packet[t]: row jb + t of the upper tile
        for (int t = 0; t < kSize; ++t) worst = pmax(worst, pabs(psub(below.packet[t], above.packet[t])));
      }
    double asym = predux_max(worst);
    for (int jb = 0; jb < full; jb += kSize)
      for (int j = jb; j < jb + kSize; ++j)
        for (int i = j + 1; i < jb + kSize; ++i) asym = std::max(asym, std::abs(H(i, j) - H(j, i)));
    for (int i = full; i < n; ++i)
      for (int j = 0; j < i; ++j) asym = std::max(asym, std::abs(H(i, j) - H(j, i)));
    return asym;
  }
#pragma GCC diagnostic pop

  bool copyA(const Eigen::Ref<const Eigen::MatrixXd>& given) {
    if (ne == 0) return true;
    At.leftCols(ne) = given.transpose();
    return computeEqualityNorms();
  }

  bool copyC(const Eigen::Ref<const Eigen::MatrixXd>& given) {
    if (m == 0) return true;
    // The copy and the squared row norms in one pass, four columns at a time, in Eigen's packets
    // (C is the largest input: a second pass over it costs as much as the copy).
    using namespace Eigen::internal;
    using Packet = packet_traits<double>::type;
    constexpr int kSize = packet_traits<double>::size;
    double* n2 = row_norm.data();
    for (int i = 0; i < m; ++i) n2[i] = 0.0;
    int j = 0;
    for (; j + 4 <= n; j += 4) {
      const double* s0 = given.col(j).data();
      const double* s1 = given.col(j + 1).data();
      const double* s2 = given.col(j + 2).data();
      const double* s3 = given.col(j + 3).data();
      double* d0 = C.col(j).data();
      double* d1 = C.col(j + 1).data();
      double* d2 = C.col(j + 2).data();
      double* d3 = C.col(j + 3).data();
      int i = 0;
      for (; i + kSize <= m; i += kSize) {
        const Packet a = ploadu<Packet>(s0 + i), b = ploadu<Packet>(s1 + i);
        const Packet c = ploadu<Packet>(s2 + i), d = ploadu<Packet>(s3 + i);
        pstoreu(d0 + i, a);
        pstoreu(d1 + i, b);
        pstoreu(d2 + i, c);
        pstoreu(d3 + i, d);
        const Packet sum = padd(padd(pmul(a, a), pmul(b, b)), padd(pmul(c, c), pmul(d, d)));
        pstoreu(n2 + i, padd(ploadu<Packet>(n2 + i), sum));
      }
      for (; i < m; ++i) {
        const double a = s0[i], b = s1[i], c = s2[i], d = s3[i];
        d0[i] = a;
        d1[i] = b;
        d2[i] = c;
        d3[i] = d;
        n2[i] += (a * a + b * b) + (c * c + d * d);
      }
    }
    for (; j < n; ++j) {
      const double* src = given.col(j).data();
      double* dst = C.col(j).data();
      for (int i = 0; i < m; ++i) {
        const double a = src[i];
        dst[i] = a;
        n2[i] += a * a;
      }
    }
    return finishInequalityNorms();
  }

  void computeRowNorms() {
    computeEqualityNorms();
    computeInequalityNorms();
  }

  /// Rows whose norm is below this yet not zero have lost their scale to underflow (their squared
  /// norm is below the smallest normal double): every tolerance relative to them would be wrong.
  static constexpr double kTinyNorm = 1e-150;
  int tiny_equality = -1;    ///< a row of A with 0 < |row| < kTinyNorm (-1: none), set with the norms
  int tiny_inequality = -1;  ///< the same for C

  // The norms of the rows of A and of C in use (1 for a zero row); false when one is not finite.
  bool computeEqualityNorms() {
    bool finite = true;
    tiny_equality = -1;
    for (int k = 0; k < ne; ++k) {
      const double v = At.col(k).norm();
      finite = finite && std::isfinite(v);
      eq_norm(k) = v > 0 ? v : 1.0;
      if (v < kTinyNorm && tiny_equality < 0 && At.col(k).cwiseAbs().maxCoeff() > 0.0) tiny_equality = k;
    }
    return finite;
  }

  bool computeInequalityNorms() {
    if (m == 0) return true;
    // Squared norms four columns at a time: contiguous and vectorised (C is column-major), with
    // the accumulator loaded and stored once per four columns.
    auto n2 = row_norm.head(m);
    n2.setZero();
    int j = 0;
    for (; j + 4 <= n; j += 4)
      n2 += (C.col(j).head(m).cwiseAbs2() + C.col(j + 1).head(m).cwiseAbs2()) +
            (C.col(j + 2).head(m).cwiseAbs2() + C.col(j + 3).head(m).cwiseAbs2());
    for (; j < n; ++j) n2 += C.col(j).head(m).cwiseAbs2();
    return finishInequalityNorms();
  }

  // rowNorm holds squared norms: their square roots (1 for a zero row); false when one is not
  // finite.
  bool finishInequalityNorms() {
    auto norm = row_norm.head(m).array();
    norm = norm.sqrt();  // vectorised: a square root per row in a scalar loop costs its latency
    const bool finite = norm.isFinite().all();
    tiny_inequality = -1;
    if ((norm < kTinyNorm).any())  // zero rows, or rows that underflowed: only those are scanned
      for (int i = 0; i < m && tiny_inequality < 0; ++i)
        if (norm[i] < kTinyNorm && C.row(i).head(n).cwiseAbs().maxCoeff() > 0.0) tiny_inequality = i;
    norm = (norm > 0).select(norm, 1.0);
    return finite;
  }
};

}  // namespace dbm::detail
