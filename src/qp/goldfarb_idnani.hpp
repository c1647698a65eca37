#pragma once
// The Goldfarb-Idnani dual active-set method for a strictly convex QP, on storage sized once.
//
// Notation (Goldfarb & Idnani 1983; Powell 1985): H = L L', J = L^-T Q, and J' N = [R; 0] for the
// matrix N whose columns are the normals of the active constraints. Then H^-1 = J J', the primal
// step direction for a new normal n is z = J2 J2' n and the change of the active multipliers is
// r = R^-1 J1' n. Adding a constraint reflects J' n into R's new column with one Householder
// reflection of J's trailing columns; removing one restores R's triangular shape with Givens
// rotations; neither refactorises.
//
// The equalities never enter the active set: they are eliminated first (EqualityBasis),
// x = xp + Z w, and the method runs on w with H replaced by Z'HZ (Goldfarb & Idnani's
// algorithm is unchanged on the reduced problem; its constraints' normals become Z' n). This
// costs one factorisation of A independent of H, instead of O(n^2) per equality added to the
// factorisation of H, and every later step works in the smaller space.
//
// Every inequality is held in the form  sign * row' x >= rhs: constraint ids
// neCap..neCap+mCap-1 are the rows of C (sign +1 for the lower side, -1 for the upper side),
// and neCap+mCap+j the bound of x_j.
#include "cache_state.hpp"
#include "dense_problem.hpp"
#include "equality_basis.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Householder>
#include <chrono>

namespace dbm::detail {

enum class CoreStatus { Optimal, Infeasible, MaxIterations, TimeLimit };

/// An active inequality's multiplier of the wrong sign by at most this, relative to the largest
/// |multiplier| (or 1), is rounding: a warm start keeps that constraint (and the warm-set
/// shortcut accepts it) instead of releasing it.
constexpr double kNegligibleMultiplier = 1e-13;

/// Multiplier-change entries below this are treated as zero in the ratio test (of the dual
/// method and of the warm-set repair): such a constraint would only leave after an enormous
/// dual step, and dividing by them amplifies rounding.
constexpr double kRatioThreshold = 1e-14;

struct CoreLimits {
  double feasibility_tolerance = 1e-9;
  double dependency_tolerance = 1e-10;
  int max_iterations = 10000;
  bool has_deadline = false;
  std::chrono::steady_clock::time_point deadline;
};

class GoldfarbIdnani {
 public:
  /// Sizes the storage; `cache` (which outlives the core) records which of its factorisations
  /// and products belong to the current problem (nullSpace, factor, nullSpaceRows,
  /// repeatedMatrices), so that the solver invalidates them in one place.
  void allocate(int n, int neCap, int mCap, CacheState& cache);

  /// Prepares the factorisation for p's H, A (and reg): with equalities, A is eliminated first
  /// (EqualityBasis) and only the reduced Hessian Z'(H + reg I)Z is factorised; without, H +
  /// reg I is. Forms J0 = L^-T of that factor.
  /// Returns false when the factorised matrix is not positive definite; sets
  /// smallestPivotRatio to min(L_ii^2) / max(diagonal). Skips the work the cache says is done.
  bool factorize(const DenseProblem& p, double reg, double dependencyTolerance, double& smallestPivotRatio);
  /// True when the factorisation is that of p's matrices; sets reg to its regularisation (0 for
  /// a definite H).
  bool holdsFactorOf(const DenseProblem& p, double& reg) const;

  /// Minimises 1/2 x'(H + reg I)x + g'x over the constraints of p. Starts from the equalities
  /// alone (warm == nullptr) or from the equalities plus the inequalities marked in warm
  /// (encoding of QPResult::active_set, size mCap + n).
  CoreStatus solve(const DenseProblem& p, const Eigen::VectorXd& g, const Eigen::VectorXi* warm,
                   const CoreLimits& limits, int& iterations);
  /// Solves again keeping the active set and its factorisation: valid when only g, b and the
  /// bounds changed since the last solve (the proximal iterations change only g; a hot start
  /// also changes b and the bounds). Falls back to a warm solve() when an active side has become
  /// infinite.
  CoreStatus resolveLinearTerm(const DenseProblem& p, const Eigen::VectorXd& g, const CoreLimits& limits,
                               int& iterations);

  const Eigen::VectorXd& x() const { return x_; }
  /// C x at x() for the rows in use, when the last solve ended with a scan at x() that found
  /// nothing violated (an optimal solve); else nullptr.
  const Eigen::VectorXd* rowValuesAtX() const { return scanAtX_ ? &cx_ : nullptr; }
  /// Active inequalities and bounds in QPResult::active_set encoding (size mCap + n).
  const Eigen::VectorXi& activeStatus() const { return status_; }
  /// Multipliers in the convention H x + g + A'y + C'z + z_box = 0.
  void multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const;

 private:
  enum class AddResult { Added, Dependent };

  static bool eliminates(const DenseProblem& p) { return p.ne > 0; }

  // Constraint geometry (normals and right-hand sides in x-space).
  bool isRow(int id) const { return id >= neCap_ && id < neCap_ + mCap_; }
  double normalDot(const DenseProblem& p, int id, int sign, const Eigen::VectorXd& v) const;
  double rhs(const DenseProblem& p, int id, int sign) const;
  void computeD(const DenseProblem& p, int id, int sign);  // d_ = J' n (n in working space)
  void formInverseFactor(const Eigen::MatrixXd& L);        // J0_ = L^-T on the top-left dim_ block

  // Factorisation updates (on the working space of dimension dim_).
  AddResult addToFactorization(int id, int sign, double multiplier);
  void dropFromFactorization(int position);
  /// r = R^-1 d for the first `active` entries of d_ (into r_), by back substitution by columns:
  /// plain loops over contiguous columns, which the compiler vectorises (Eigen's blocked solver,
  /// or an Eigen expression per column, costs more than the arithmetic at these sizes).
  void backSubstituteActive(int active);
  /// The dual (partial) step of both modes: the first of the `active` constraints whose
  /// multiplier u_ reaches zero along -r_ (ties keep the lowest position); -1 and +inf if none.
  int leavingConstraint(int active, double& partial) const;
  void rotateColumnsOfJ(int j, double c, double s);

  // Elimination of the equalities: x = xp + Z w with Z from basis_; the method works on w
  // (dim_ = n - rank(A)), with J' (Z'(H + reg I) Z) J = I. A constraint's normal in w-space is
  // Z' n: a row of C Z when that product is formed (worth it for many scans, see
  // startEliminated), else computed when the constraint is added.
  bool placeEqualities(const DenseProblem& p);  // xp for the current b; false if inconsistent
  void startEliminated(const DenseProblem& p, bool warm);
  void formCZ(const DenseProblem& p);
  void syncX();  // x = xp + Z w
  void equalityMultipliers(const DenseProblem& p);
  const Eigen::VectorXd* g_ = nullptr;  // linear term of the current solve

  // Primal-dual pair of the current active set (for warm starts).
  void recomputeIterate(const DenseProblem& p, const Eigen::VectorXd& g);
  bool dropNegativeMultipliers(const DenseProblem& p, const Eigen::VectorXd& g, int& iterations);

  CoreStatus mainLoop(const DenseProblem& p, const CoreLimits& limits, int& iterations);
  CoreStatus mainLoopImpl(const DenseProblem& p, const CoreLimits& limits, int& iterations);
  // The next constraint to add: a violated inactive one (id, sign) and its slack (negative);
  // returns false when none is violated.
  //
  // Partial pricing: a full scan picks the most violated constraint and also keeps the next
  // kShortlist most violated ones; the following choices are made among those (each
  // re-evaluated at the current point, one dot product apiece) until none of them is violated
  // any more, and only then is everything scanned again. The dual method converges whichever
  // violated constraint it adds, and only a full scan that finds none ends it.
  static constexpr int kShortlist = 2;
  bool chooseViolated(const DenseProblem& p, int& id, int& sign, double& slack);
  bool fullScan(const DenseProblem& p, int& id, int& sign, double& slack);
  bool fromShortlist(const DenseProblem& p, int& id, int& sign, double& slack);
  // Score of constraint `index` (status_ layout) at value v of its row (or variable), as in the
  // full scan; sets the violated side and the slack.
  double score(const DenseProblem& p, int index, double v, int& sign, double& slack) const;
  int shortlist_[kShortlist + 1] = {};
  double shortScore_[kShortlist + 1] = {};
  int shortCount_ = 0;

  int n_ = 0, neCap_ = 0, mCap_ = 0;
  int dim_ = 0;                  // working dimension: n, or n - rank(A) when eliminating
  bool eliminated_ = false;      // the mode of the current factorisation
  Eigen::MatrixXd factorInput_;  // H + reg I, or Z'(H + reg I)Z in its top-left corner
  CacheState* cache_ = nullptr;  // what of the below is current (see allocate)
  // The factorisation's regularisation, pivot ratio and verdict (positive definite or not).
  double cachedReg_ = -1;
  double cachedRatio_ = 0;
  bool cachedOk_ = false;
  int cachedNe_ = -1;  // rows of A that basis_ eliminates
  double feasibilityTolerance_ = 1e-9;
  double dependencyTolerance_ = 1e-10;
  Eigen::MatrixXd J0_, J_, R_;
  Eigen::VectorXd x_, d_, z_, r_, u_, work_, work2_, cx_, rowCopy_, hv_, hw_;
  Eigen::VectorXi activeId_, activeSign_, status_;
  Eigen::VectorXi warmCopy_;  // status_ copied as a warm start for solve()
  Eigen::VectorXd mask_;      // 0 for an inactive row/bound, -inf for an active one (status_ layout)
  Eigen::VectorXd score_;     // violation scores of the last scan (status_ layout)
  Eigen::MatrixXd Linv_;

  // Elimination state.
  EqualityBasis basis_;
  Eigen::MatrixXd HZ_, Hr_, Lr_;  // H Z, Z' H Z, and the factor of Z'(H + reg I)Z (or of H + reg I)
  Eigen::MatrixXd CZ_;            // mCap x n storage, top-left m x dim_ in use
  Eigen::MatrixXd scratch_;       // max(n, mCap) x n, for EqualityBasis::multiplyByZ
  Eigen::VectorXd xp_, hxp_, w_, gw_, c0_, znormal_, yElim_;
  bool c0Dirty_ = true;

  bool scanAtX_ = false;  // cx_ holds C x at x_ (the last full scan found nothing violated)
  int q_ = 0;             // active constraints (inequalities and bounds; equalities are eliminated)

  // ---- range-space mode (range_space.cpp) ----
  // For a diagonal H + reg I = D of dimension >= kRangeDimension without equalities, the dual
  // method works on the Cholesky factor R of M = N' D^-1 N (N the active normals, M = R'R, R in
  // R_'s top-left q x q corner) instead of J: with r = M^-1 N' D^-1 n the multipliers' change and
  // z = D^-1 (n - N r) the primal step, an addition costs O(n q_rows + q^2) (q_rows the active
  // rows of C) and never O(n^2). The columns of U = D^-1 N for active rows of C are kept in J_'s
  // storage (position k in column k); an active bound's is D^-1 e_j and is not stored. R is
  // updated as in the null-space mode: a new column when a constraint enters, Givens rotations
  // when one leaves (l = R^-T N' D^-1 n in d_'s head turns with them, as d does there).
  // A constraint is dependent when its curvature n'z is at most kRangeDependency n'D^-1 n
  // (that difference of two terms carries their rounding, so the null-space test's much smaller
  // threshold does not apply); a solve that ends Infeasible here is redone in the null-space
  // mode (leaveRangeSpace), so the verdict is always the null-space method's.
  static constexpr int kRangeDimension = 128;
  static constexpr double kRangeDependency = 1e-12;
  bool range_ = false;
  double curv_ = 0, nhn_ = 0;  // n'z = n'D^-1 n - |l|^2 and n'D^-1 n of the constraint entering
  Eigen::VectorXd dinv_, hn_;  // diag(D^-1); D^-1 n of the constraint entering
  void computeRange(const DenseProblem& p, int id, int sign);
  AddResult addRange(int id, int sign, double multiplier);
  void recomputeIterateRange(const DenseProblem& p, const Eigen::VectorXd& g);
  void rangeDirection();  // z = D^-1 n - U r for the current q and r
  CoreStatus mainLoopRange(const DenseProblem& p, const CoreLimits& limits, int& iterations);
  void leaveRangeSpace(const DenseProblem& p);  // J0 = D^-1/2: the null-space mode on the same D
};

}  // namespace dbm::detail
