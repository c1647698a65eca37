#pragma once
// A warm start's first try when H, A or C have changed: start from the warm active set held
// as equalities, and repair it with a few dual active-set steps on that one factorisation.
//
// Between control ticks the matrices drift a little and the optimal active set stays the same
// or changes in a few rows. The dual method would still rebuild its factorisation (eliminate A,
// form and factor Z'HZ) and re-add every warm constraint one by one. Instead, hold the warm
// set's rows at their active sides as extra equalities: with W = [A; C_W; E_W] (E_W the rows of
// the identity for the active bounds), the first candidate is the minimiser of the objective on
// W x = [b; c_W; x_W], found by one elimination of W (EqualityBasis) and, when W leaves free
// directions, one Cholesky factorisation of the reduced Hessian. Its multipliers come from
// W' u = H x + g.
//
// When that candidate violates rows or has multipliers of the wrong sign, the Goldfarb-Idnani
// dual method continues from it (warm_set_repair.cpp) without refactorising: the KKT matrix of
// the current active set is that of W bordered by the few rows added and removed since, and
// its solves go through W's factorisation and the small Schur complement of the border
// (Gill, Murray, Saunders & Wright's Schur-complement update of an active set). More than
// kMaxChanges changes, a dependent row, a singular border or kMaxSteps steps end the try.
//
// The final point is accepted only as a certified optimum of a strictly convex problem:
//  * H itself is positive definite (a Cholesky factor with the same pivot-ratio test as the
//    dual method's), so a point satisfying the KKT conditions is the unique minimiser;
//  * every row of C and every bound holds to the feasibility tolerance (the test of the dual
//    method's final scan), the active ones with equality;
//  * every active inequality's multiplier has the sign of its side (to the rounding the dual
//    method tolerates, kNegligibleMultiplier), and H x + g - W_S' u = 0 to rounding.
// Anything else (a semi-definite or indefinite H, dependent rows in W, more rows than
// variables, an active side that became infinite, a try that ended early, a failed
// certificate) returns false, and the caller runs the dual method warm as before. All storage
// is sized by allocate(); tryWarmSet() allocates nothing.
#include "cache_state.hpp"
#include "dense_problem.hpp"
#include "equality_basis.hpp"

#include <Eigen/Core>

namespace dbm::detail {

class WarmSetShortcut {
 public:
  /// n variables, at most mCap rows of C (W has at most n rows, A's included); `cache` (which
  /// outlives the shortcut) records whether its factorisations and its definiteness reference
  /// are current (shortcutFactor, definiteReference).
  void allocate(int n, int mCap, CacheState& cache);

  /// Most rows added to or removed from the warm set in one try (the size of the border).
  static constexpr int kMaxChanges = 16;
  /// Most dual steps (additions and removals) in one try.
  static constexpr int kMaxSteps = 4 * kMaxChanges;

  /// Tries warm (QPResult::active_set encoding) on p; true when the point it ends at is
  /// certified optimal, then x(), rowValues(), activeSet(), steps() and multipliers() describe
  /// it. At most maxSteps dual steps.
  bool tryWarmSet(const DenseProblem& p, const Eigen::VectorXi& warm, double dependencyTolerance,
                  double definitenessTolerance, int maxSteps);

  /// After a certified try (tryWarmSet or this), with only g changed since (same H, A, b, C and
  /// bounds): the KKT point of the final set for the new g from the kept factorisations (one
  /// solve with W's factors and the border), then the repair's dual steps from there. True when
  /// certified optimal, as for tryWarmSet.
  bool resolveLinearTerm(const DenseProblem& p, int maxSteps);

  const Eigen::VectorXd& x() const { return x_; }
  /// C x at x() for the rows in use.
  const Eigen::VectorXd& rowValues() const { return cx_; }
  /// H x at x() (the certificate's).
  const Eigen::VectorXd& hx() const { return hx_; }
  /// The final active set (QPResult::active_set encoding).
  const Eigen::VectorXi& activeSet() const { return active_; }
  /// Dual steps taken after the first candidate (0 when the warm set was optimal).
  int steps() const { return steps_; }
  /// Multipliers in QPResult's convention H x + g + A'y + C'z + z_box = 0. Writes the first
  /// p.m entries of z only (the caller keeps the others zero).
  void multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const;

 private:
  bool hIsDefinite(const DenseProblem& p, double definitenessTolerance);
  bool choleskySucceeds(const Eigen::MatrixXd& H, double shift, double smallestPivot);
  bool gatherRows(const DenseProblem& p, const Eigen::VectorXi& warm);  // false: cannot apply
  void loadRows(const DenseProblem& p);                                 // W' from the held set
  bool sameHeldSet() const;                                             // as the factorised one
  bool factorReducedHessian(const DenseProblem& p);                     // false: no factor
  bool minimiseOnRows(const DenseProblem& p);                           // x_, u0_; false: not finite

  // ---- the repair (warm_set_repair.cpp) ----
  enum class Change { Add, Remove };
  // K0 = [H -W'; W 0]: (x, u) with W x = c (c == nullptr: 0) and H x - W'u = a.
  void solveK0(const DenseProblem& p, const Eigen::VectorXd& a, const Eigen::VectorXd* c, Eigen::VectorXd& x,
               Eigen::VectorXd& u);
  bool repair(const DenseProblem& p, int maxSteps);
  bool continueRepair(const DenseProblem& p, int limit);  // the repair's steps from the current iterate
  bool appendChange(const DenseProblem& p, Change type, int index, int side);  // false: border singular
  bool deleteChange(int j);                                                    // false: border singular
  bool factorBorder();                     // LU of the Schur complement; false: singular
  void solveBorder(Eigen::VectorXd& rhs);  // rhs <- S^-1 rhs (first changes_ entries)
  void updateIterate();                    // x, u, pi of the current set
  void loadNormal(const DenseProblem& p, int index, int side, Eigen::VectorXd& out) const;
  double rhsOf(const DenseProblem& p, int index, int side) const;
  // The most violated constraint not in the set (index, side, slack < 0); false when none.
  bool chooseViolated(const DenseProblem& p, int& index, int& side, double& slack);
  void loadCandidateRows(const DenseProblem& p);  // candidateRows_ from candidates_
  bool fullScan(const DenseProblem& p);
  bool dropNegativeMultipliers(const DenseProblem& p, int limit, int& steps);
  bool certify(const DenseProblem& p);
  double multiplierOfRow(int k) const { return (side_(k - ne_) == kAtLower ? 1.0 : -1.0) * u_(k); }

  int n_ = 0, mCap_ = 0;
  int ne_ = 0, held_ = 0;  // rows of A in use; rows of W (A's included)
  int m_ = 0;              // rows of C in use
  EqualityBasis basis_;    // of W, capacity n rows
  Eigen::MatrixXd Wt_;     // n x n: column k is row k of W
  Eigen::VectorXd rhs_;    // W's right-hand side
  Eigen::VectorXi index_;  // per row of W beyond A's: its QPResult::active_set position
  Eigen::VectorXi side_;   // ... and its side (kAtLower or kAtUpper)
  Eigen::MatrixXd L_, HZ_, Hr_, scratch_;
  // hIsDefinite's reference (when cache_->definiteReference): lambda_min(Href_) >=
  // referenceMargin_ is proven; shift_ is the next shift to try.
  Eigen::MatrixXd Href_;
  double referenceMargin_ = 0, shift_ = 0;
  Eigen::VectorXd x_, s_, u_, rw_, w_, cx_, hx_;
  // The repair: the first candidate (x0_, u0_); the border of changes_ entries, each an added
  // constraint (status index, side, signed normal in N_) or a removed row of W; its columns of
  // K0^-1 V in Gx_ (x part) and Gu_ (u part); the Schur complement S = -U' K0^-1 V in S_ and
  // its LU in lu_, piv_; pi_ the added constraints' multipliers.
  Eigen::VectorXd x0_, u0_, base_, pi_, xq_, uq_, xe_, ue_, zero_, unit_, np_, piq_, z_, ru_, res_;
  Eigen::VectorXd inversePivot_;  // 1 / U(k, k) of the border's LU
  Eigen::MatrixXd N_, Gx_, Gu_, S_, lu_;
  Eigen::VectorXi piv_, type_, cIndex_, cSide_;
  Eigen::VectorXi active_;   // status index -> side in the current set (kInactive when not)
  Eigen::VectorXi rowOfW_;   // status index -> row of W, or -1
  Eigen::VectorXi removed_;  // row of W -> 1 when removed
  Eigen::VectorXd score_;
  Eigen::VectorXi candidates_;
  Eigen::MatrixXd candidateRows_;    // n x kMaxCandidates: column k is candidate k's normal (unsigned)
  Eigen::VectorXd candidateValues_;  // their values at x
  int changes_ = 0, candidateCount_ = 0, steps_ = 0;
  double hScale_ = 1.0;
  static constexpr int kMaxCandidates = 16;
  // What basis_ and Hr_ factorise (when cache_->shortcutFactor): W for the held set below.
  CacheState* cache_ = nullptr;
  int factoredNe_ = -1, factoredHeld_ = -1;
  Eigen::VectorXi factoredIndex_, factoredSide_;
};

}  // namespace dbm::detail
