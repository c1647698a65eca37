#pragma once
// The equalities A x = b, eliminated independently of H: a basis Z of the null space of A
// (A Z = 0) and a particular solution xp, so that every solution is x = xp + Z w. The dual
// active-set method then runs on w alone (see goldfarb_idnani.hpp).
//
// Two factorisations, the cheaper first:
//  * variable reduction (Gaussian elimination of the rows of A, each pivoting on its largest
//    remaining entry): A P = L [U1 U2], Z = P [-U1^-1 U2; I]. About a third of the flops of a
//    QR, but Z is not orthonormal, and it is only taken when its entries stay below
//    kMaxReducedEntry (so that Z'Z, which scales the reduced Hessian, is well conditioned);
//  * otherwise a Householder QR of A' with column pivoting, A' P = Q [R11 R12; 0 0], and Z the
//    last n - rank columns of Q (orthonormal).
// Both take the rows of A in an order that skips the dependent ones: a row whose remaining part
// (after removing the rows taken before it) is at most the dependency tolerance times its norm
// is dependent, and must agree with xp (the caller checks). All storage is sized by allocate();
// compute() and the solves allocate nothing.
#include <Eigen/Core>

namespace dbm::detail {

class EqualityBasis {
 public:
  /// Largest |entry| of U1^-1 U2 accepted from variable reduction.
  static constexpr double kMaxReducedEntry = 30.0;

  void allocate(int n, int neCap);

  /// Factorises the first ne columns of At (n x neCap, column k = row k of A).
  void compute(const Eigen::MatrixXd& At, int ne, double dependencyTolerance);

  int rank() const { return rank_; }
  int nullity() const { return n_ - rank_; }
  /// out.head(nullity()) = row j of Z (A Z = 0).
  void zRow(int j, Eigen::VectorXd& out) const;
  /// Row j of Z times w.head(nullity()).
  double zRowDot(int j, const Eigen::VectorXd& w) const;
  /// Whether Z'Z = I (the QR); otherwise ZtZ() holds Z'Z.
  bool orthonormal() const { return orthonormal_; }
  /// n x n storage; the top-left nullity() block is Z'Z when !orthonormal() (formed on the
  /// first call after compute()).
  const Eigen::MatrixXd& ZtZ();
  /// out's top-left rows x nullity() block = M.topRows(rows) Z, using Z's structure;
  /// scratch has at least rows x rank() storage.
  void multiplyByZ(const Eigen::MatrixXd& M, int rows, Eigen::MatrixXd& scratch, Eigen::MatrixXd& out) const;
  /// out's top-left nullity() x cols block = Z' M.leftCols(cols) (M has n rows); scratch has at
  /// least rank() x cols storage.
  void multiplyZt(const Eigen::MatrixXd& M, int cols, Eigen::MatrixXd& scratch, Eigen::MatrixXd& out) const;
  /// out.head(nullity()) = Z' v (v of size n).
  void applyZt(const Eigen::VectorXd& v, Eigen::VectorXd& out);
  /// x += Z w (w of size >= nullity()).
  void addZ(const Eigen::VectorXd& w, Eigen::VectorXd& x);

  /// An x with a_k' x = b_k for the independent rows k (size n).
  void particular(const Eigen::VectorXd& b, Eigen::VectorXd& xp);
  /// The u with A' u = s on the independent rows (exactly on the pivot columns for variable
  /// reduction, in the least-squares sense for the QR); dependent rows get 0. u has size >= ne;
  /// s (size n) is not modified.
  void solveTransposed(const Eigen::VectorXd& s, Eigen::VectorXd& u);

 private:
  bool reduceVariables(const Eigen::MatrixXd& At, double dependencyTolerance);  // false: ill-conditioned
  void factorQR(const Eigen::MatrixXd& At, double dependencyTolerance);
  void formNullSpace();
  void applyQ(Eigen::VectorXd& v);   // v <- Q v
  void applyQt(Eigen::VectorXd& v);  // v <- Q' v

  int n_ = 0, ne_ = 0, rank_ = 0;
  bool orthonormal_ = true;
  bool ztzValid_ = false;
  // Variable reduction: lu_ (n x neCap) holds, in column k (row k of A, in the order taken),
  // U(k, j) in rows j >= k and the multipliers L(k, j) in rows j < k; variables are permuted
  // (position i holds variable varPerm_(i)).
  Eigen::MatrixXd lu_, reduced_;        // reduced_: (U1^-1 U2)' in its top-left (n - rank) x rank
  Eigen::VectorXd inversePivot_;        // 1 / U(k, k), for the triangular solves
  Eigen::VectorXi varPerm_, position_;  // position_(varPerm_(i)) = i
  // QR: R on and above the diagonal of qr_, Householder vectors below.
  Eigen::MatrixXd qr_;
  Eigen::VectorXd tau_, norm0_, norm2_, exact2_, v_, t_, gathered_;
  Eigen::VectorXi perm_;     // column k of lu_ / qr_ is row perm_(k) of A
  Eigen::MatrixXd Z_, ZtZ_;  // Z_: the QR's orthonormal Z (variable reduction never forms Z)
};

}  // namespace dbm::detail
