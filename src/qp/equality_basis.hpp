#pragma once
// The equalities A x = b, eliminated independently of H: a Householder QR of A' with column
// pivoting, A' P = Q [R11 R12; 0 0], gives an orthonormal basis Z of the null space of A (the
// last n - rank columns of Q) and the least-norm solution xp, so that every solution is
// x = xp + Z w. The dual active-set method then runs on w alone (see goldfarb_idnani.hpp).
//
// Pivoting takes, at each step, the row of A that is furthest from the span of the rows
// already taken, relative to its own norm; the rows left over when that distance falls to the
// dependency tolerance are dependent (they must agree with xp, which the caller checks).
// All storage is sized by allocate(); compute() and the solves allocate nothing.
#include <Eigen/Core>

namespace dbm::qp_detail {

class EqualityBasis {
 public:
  void allocate(int n, int neCap);

  /// Factorises the first ne columns of At (n x neCap, column k = row k of A).
  void compute(const Eigen::MatrixXd& At, int ne, double dependencyTolerance);

  int rank() const { return rank_; }
  int nullity() const { return n_ - rank_; }
  /// n x n storage; the first nullity() columns are Z (Z' Z = I, A Z = 0).
  const Eigen::MatrixXd& Z() const { return Z_; }

  /// The least-norm x with a_k' x = b_k for the independent rows k (size n).
  void particular(const Eigen::VectorXd& b, Eigen::VectorXd& xp);
  /// The u with A' u = s on the independent rows, in the least-squares sense (dependent rows
  /// get 0). u has size >= ne; s (size n) is not modified.
  void solveTransposed(const Eigen::VectorXd& s, Eigen::VectorXd& u);

 private:
  void applyQ(Eigen::VectorXd& v);   // v <- Q v
  void applyQt(Eigen::VectorXd& v);  // v <- Q' v

  int n_ = 0, ne_ = 0, rank_ = 0;
  Eigen::MatrixXd qr_;  // n x neCap: R on and above the diagonal, Householder vectors below
  Eigen::VectorXd tau_, norm0_, norm2_, exact2_, work_, v_;
  Eigen::VectorXi perm_;  // column k of qr_ is row perm_(k) of A
  Eigen::MatrixXd Z_;
};

}  // namespace dbm::qp_detail
