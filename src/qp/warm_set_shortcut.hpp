#pragma once
// A warm start's first try when H, A or C have changed: assume the warm active set is the
// optimal one, and verify it.
//
// Between control ticks the matrices drift a little and the optimal active set usually stays
// the same. The dual method would still rebuild its factorisation (eliminate A, form and factor
// Z'HZ) and re-add every warm constraint one by one. Instead, hold the warm set's rows at their
// active sides as extra equalities: with W = [A; C_W; E_W] (E_W the rows of the identity for the
// active bounds), the candidate is the minimiser of the objective on W x = [b; c_W; x_W], found
// by one elimination of W (EqualityBasis) and, when W leaves free directions, one Cholesky
// factorisation of the reduced Hessian. Its multipliers come from W' u = H x + g.
//
// The candidate is accepted only as a certified optimum of a strictly convex problem:
//  * H itself is positive definite (a Cholesky factor with the same pivot-ratio test as the
//    dual method's), so a point satisfying the KKT conditions is the unique minimiser;
//  * every row of C and every bound holds to the feasibility tolerance (the test of the dual
//    method's final scan);
//  * every active inequality's multiplier has the sign of its side (to the rounding the dual
//    method tolerates, kNegligibleMultiplier).
// Anything else (a semi-definite or indefinite H, dependent rows in W, more rows than
// variables, an active side that became infinite, a violated row, a multiplier of the wrong
// sign) returns false, and the caller runs the dual method warm as before. All storage is sized
// by allocate(); tryWarmSet() allocates nothing.
#include "dense_problem.hpp"
#include "equality_basis.hpp"

#include <Eigen/Core>

namespace dbm::qp_detail {

class WarmSetShortcut {
 public:
  /// n variables, at most mCap rows of C (W has at most n rows, A's included).
  void allocate(int n, int mCap);

  /// Tries warm (QPResult::active_set encoding) on p; true when its candidate is certified
  /// optimal, then x(), rowValues() and multipliers() describe it.
  bool tryWarmSet(const DenseProblem& p, const Eigen::VectorXi& warm, double dependencyTolerance,
                   double definitenessTolerance);

  /// Forgets the cached factorisations (the tolerances they were checked with changed).
  void invalidate() { factorValid_ = false; }

  const Eigen::VectorXd& x() const { return x_; }
  /// C x at x() for the rows in use.
  const Eigen::VectorXd& rowValues() const { return cx_; }
  /// Multipliers in QPResult's convention H x + g + A'y + C'z + z_box = 0.
  void multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const;

 private:
  bool hIsDefinite(const DenseProblem& p, double definitenessTolerance);
  bool gatherRows(const DenseProblem& p, const Eigen::VectorXi& warm);  // false: cannot apply
  void loadRows(const DenseProblem& p);                                 // W' from the held set
  bool sameHeldSet() const;                                             // as the factorised one
  bool factorReducedHessian(const DenseProblem& p);                     // false: no factor
  bool minimiseOnRows(const DenseProblem& p);                           // false: not finite
  bool isPrimalFeasible(const DenseProblem& p, const Eigen::VectorXi& warm);
  bool hasDualSigns(const DenseProblem& p);

  int n_ = 0, mCap_ = 0;
  int ne_ = 0, held_ = 0;  // rows of A in use; rows of W (A's included)
  EqualityBasis basis_;    // of W, capacity n rows
  Eigen::MatrixXd Wt_;     // n x n: column k is row k of W
  Eigen::VectorXd rhs_;    // W's right-hand side
  Eigen::VectorXi index_;  // per row of W beyond A's: its QPResult::active_set position
  Eigen::VectorXi side_;   // ... and its side (kAtLower or kAtUpper)
  Eigen::MatrixXd L_, HZ_, Hr_, scratch_;
  Eigen::VectorXd xp_, x_, s_, u_, rw_, w_, cx_;
  // What basis_ and Hr_ factorise: W for p.version and the held set below.
  bool factorValid_ = false;
  unsigned long factoredVersion_ = 0;
  int factoredNe_ = -1, factoredHeld_ = -1;
  Eigen::VectorXi factoredIndex_, factoredSide_;
};

}  // namespace dbm::qp_detail
