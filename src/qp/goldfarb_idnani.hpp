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
// Every constraint is held in the form  sign * row' x >= rhs  (an equality with "="):
// constraint ids 0..neCap-1 are the rows of A, neCap..neCap+mCap-1 the rows of C (sign +1 for
// the lower side, -1 for the upper side), and neCap+mCap+j the bound of x_j.
#include "dense_problem.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <Eigen/Core>
#include <chrono>

namespace dbm::qp_detail {

enum class CoreStatus { Optimal, Infeasible, MaxIterations, TimeLimit };

struct CoreLimits {
  double feasibilityTolerance = 1e-9;
  double dependencyTolerance = 1e-10;
  int maxIterations = 10000;
  bool hasDeadline = false;
  std::chrono::steady_clock::time_point deadline;
};

class GoldfarbIdnani {
 public:
  void allocate(int n, int neCap, int mCap);

  /// Factorises H + reg I and forms J0 = L^-T. Returns false when that matrix is not positive
  /// definite; sets smallestPivotRatio to min(L_ii^2) / max(H_ii + reg). Skips the work when H
  /// and reg equal those of the previous call.
  bool factorize(const Eigen::MatrixXd& H, double reg, double& smallestPivotRatio);
  /// True when H equals the matrix of the last factorize() call; sets reg to that call's
  /// regularisation (0 for a definite H).
  bool holdsFactorOf(const Eigen::MatrixXd& H, double& reg) const {
    if (!cacheValid_ || !cachedOk_ || !(H == cachedH_)) return false;
    reg = cachedReg_;
    return true;
  }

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
  /// Active inequalities and bounds in QPResult::active_set encoding (size mCap + n).
  const Eigen::VectorXi& activeStatus() const { return status_; }
  /// Multipliers in the convention H x + g + A'y + C'z + z_box = 0.
  void multipliers(Eigen::VectorXd& y, Eigen::VectorXd& z, Eigen::VectorXd& zBox) const;

 private:
  enum class AddResult { Added, Dependent };

  // Constraint geometry.
  bool isEquality(int id) const { return id < neCap_; }
  bool isRow(int id) const { return id >= neCap_ && id < neCap_ + mCap_; }
  double normalDot(const DenseProblem& p, int id, int sign, const Eigen::VectorXd& v) const;
  double rhs(const DenseProblem& p, int id, int sign) const;
  double scale(const DenseProblem& p, int id) const;
  void computeD(const DenseProblem& p, int id, int sign);  // d_ = J' n

  // Factorisation updates.
  AddResult addToFactorization(int id, int sign, double multiplier);
  void dropFromFactorization(int position);
  void rotateColumnsOfJ(int j, double c, double s);

  // Null-space elimination of the equalities (see reduce()): after the equalities are added,
  // J's first qEq columns (Y) and the rest (Z, with A Z = 0) stay fixed; the later rotations
  // act on the small orthogonal Jr (nr x nr, nr = n - qEq), the current J being [Y, Z Jr]. The
  // iterate is x = x0 + Z w, and C x = c0 + (C Z) w with C Z formed once per factorisation,
  // so a scan costs m nr instead of m n.
  void reduce(const DenseProblem& p, bool warm);
  void syncX();
  void computeCZ(const DenseProblem& p, bool warm);
  void equalityMultipliers();
  const Eigen::VectorXd* g_ = nullptr;  // linear term of the current solve

  // Primal-dual pair of the current active set (for warm starts).
  void recomputeIterate(const DenseProblem& p, const Eigen::VectorXd& g);
  bool dropNegativeMultipliers(const DenseProblem& p, const Eigen::VectorXd& g, int& iterations);
  bool addEqualities(const DenseProblem& p, const Eigen::VectorXd& g);

  CoreStatus mainLoop(const DenseProblem& p, const CoreLimits& limits, int& iterations);
  CoreStatus mainLoopImpl(const DenseProblem& p, const CoreLimits& limits, int& iterations);
  // Most violated inactive constraint (id, sign); returns false when none is violated.
  bool mostViolated(const DenseProblem& p, int& id, int& sign);

  int n_ = 0, neCap_ = 0, mCap_ = 0;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd factorInput_;   // H + reg I
  Eigen::MatrixXd cachedH_;
  double cachedReg_ = -1;
  double cachedRatio_ = 0;
  bool cachedOk_ = false;
  bool cacheValid_ = false;
  double feasibilityTolerance_ = 1e-9;
  double dependencyTolerance_ = 1e-10;
  Eigen::MatrixXd J0_, J_, R_;
  Eigen::VectorXd x_, d_, z_, r_, u_, work_, work2_, cx_;
  Eigen::VectorXi activeId_, activeSign_, status_;
  Eigen::VectorXi warmCopy_;  // status_ copied as a warm start for solve()
  Eigen::VectorXd mask_;   // 0 for an inactive row/bound, -inf for an active one (status_ layout)
  Eigen::VectorXd score_;  // violation scores of the last scan (status_ layout)
  bool reduced_ = false;
  int nr_ = 0;
  Eigen::MatrixXd Jr_;  // n x n storage, top-left nr x nr in use
  Eigen::MatrixXd CZ_;  // mCap x n storage, top-left m x nr in use
  Eigen::VectorXd x0_, c0_, w_, zr_, tmp_, v_, hv_, hw_;
  Eigen::MatrixXd Linv_;
  bool c0Dirty_ = true;
  // The factorisation right after the equalities, for problems with the same H, reg and A.
  Eigen::MatrixXd Jeq_, Req_;
  Eigen::VectorXi eqId_;
  int eqCount_ = 0;
  unsigned long eqVersion_ = 0;
  bool eqCacheValid_ = false;
  bool eqReused_ = false;
  bool eqHasCZ_ = false;  // CZ_ holds C Z for that factorisation (and the same C)
  int q_ = 0;    // active constraints
  int qEq_ = 0;  // of which equalities (always the first qEq_)
};

}  // namespace dbm::qp_detail
