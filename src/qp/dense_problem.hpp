#pragma once
// A QP copied into solver-owned storage, so the solver can relax or extend it (least-violation
// phases) without allocating. Only the first ne rows of A and m rows of C are in use.
#include <Eigen/Core>
#include <cmath>

namespace dbm::qp_detail {

struct DenseProblem {
  int n = 0;
  int ne = 0;
  int m = 0;
  int neCap = 0;
  int mCap = 0;
  /// Bumped whenever H, A or C change (the solver's caches key on it).
  unsigned long version = 0;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A;   ///< neCap x n, A as given (to recognise an unchanged A)
  Eigen::MatrixXd At;  ///< n x neCap: column k is row k of A
  Eigen::VectorXd b;
  Eigen::VectorXd lower, upper;  ///< size mCap, +-inf for a missing side
  Eigen::VectorXd lb, ub;        ///< size n, +-inf for a missing bound
  Eigen::VectorXd eqNorm;        ///< norms of the rows of A (1 for a zero row)
  Eigen::VectorXd rowNorm;       ///< norms of the rows of C (1 for a zero row)
  Eigen::MatrixXd C;             ///< mCap x n (copied as given: no transpose)
  // Scan thresholds: a side is violated when its raw violation exceeds
  // tol * (|row| + |bound|), i.e. tol * (1 + |bound| / |row|) per unit row norm.
  Eigen::VectorXd inverseRowNorm, lowerThreshold, upperThreshold;  // size mCap
  Eigen::VectorXd lbThreshold, ubThreshold;                        // size n

  void allocate(int variables, int equalityCapacity, int inequalityCapacity) {
    n = variables;
    neCap = equalityCapacity;
    mCap = inequalityCapacity;
    ne = m = 0;
    ++version;
    H.setZero(n, n);
    g.setZero(n);
    A.setZero(neCap, n);
    At.setZero(n, neCap);
    b.setZero(neCap);
    lower.setZero(mCap);
    upper.setZero(mCap);
    lb.setZero(n);
    ub.setZero(n);
    eqNorm.setOnes(neCap);
    rowNorm.setOnes(mCap);
    C.setZero(mCap, n);
    inverseRowNorm.setOnes(mCap);
    lowerThreshold.setZero(mCap);
    upperThreshold.setZero(mCap);
    lbThreshold.setZero(n);
    ubThreshold.setZero(n);
  }

  /// Recomputes the row norms and the scan thresholds for the rows in use; call
  /// after every change of the data.
  /// rowsChanged = false skips the parts that depend on A and C only.
  void prepare(double tolerance, bool rowsChanged = true) {
    if (rowsChanged) {
      computeRowNorms();
    }
    for (int i = 0; i < m; ++i) {
      if (rowsChanged) inverseRowNorm(i) = 1.0 / rowNorm(i);
      lowerThreshold(i) = tolerance * (rowNorm(i) + std::abs(lower(i)));  // inf for a missing side
      upperThreshold(i) = tolerance * (rowNorm(i) + std::abs(upper(i)));
    }
    lbThreshold = tolerance * (1.0 + lb.array().abs());
    ubThreshold = tolerance * (1.0 + ub.array().abs());
  }

  void computeRowNorms() {
    for (int k = 0; k < ne; ++k) {
      const double v = At.col(k).norm();
      eqNorm(k) = v > 0 ? v : 1.0;
    }
    if (m == 0) return;
    // Column by column: contiguous and vectorised (C is column-major).
    rowNorm.head(m).setZero();
    for (int j = 0; j < n; ++j) rowNorm.head(m) += C.col(j).head(m).cwiseAbs2();
    for (int i = 0; i < m; ++i) {
      const double v = std::sqrt(rowNorm(i));
      rowNorm(i) = v > 0 ? v : 1.0;
    }
  }
};

}  // namespace dbm::qp_detail
