#pragma once
// A dense active-set QP/LP solver (Goldfarb-Idnani dual method, with proximal-point iterations
// for semi-definite H and linear programs) whose solve() allocates no heap memory.
#include <dbm/qp/problem.hpp>
#include <dbm/qp/result.hpp>
#include <dbm/qp/settings.hpp>

#include <Eigen/Core>
#include <chrono>
#include <memory>

namespace dbm {

namespace detail {
class Workspace;
}

/// How solve() chooses its starting active set.
enum class QPStart {
  Cold,  ///< from the minimiser subject to the equalities only
  Warm   ///< from the active set of the previous solve (or the one given to setActiveSet)
};

/// Solves a QPProblem: minimise 1/2 x'Hx + g'x  subject to  A x = b,  lower <= C x <= upper,
/// lb <= x <= ub.
///
/// H is symmetric positive semi-definite (H = 0 gives a linear program); strictly, it must be
/// so on the null space of A, which is all the solver factorises when there are equalities (an
/// H indefinite elsewhere is then accepted, and the answer is still the global minimiser over
/// the feasible set). The workspace is sized once, for n variables and at most n_eq equalities
/// and n_ineq general inequalities; a problem may have fewer rows (a QPProblem(n, 0, 0) has
/// none).
///
/// What changed: solve() reads (copies and checks) only the parts of the problem that its
/// QPChange mask names, and keeps its copies of the others and everything it derived from them
/// (the factorisations, C Z, the previous active set's factorisation), so the caller, who knows
/// what it changed, saves the solver the work of finding out. Saying a part is unchanged when it
/// changed is the caller's bug: the solver then solves with the earlier part (Debug builds
/// assert that unflagged parts are unchanged). Parts no earlier solve has read (at the first
/// solve, and those read by a call that threw) are read whatever the mask says.
///
/// Method: the equalities are eliminated first, independently of H: Gaussian elimination of
/// the rows of A gives a basis Z of its null space and a particular solution xp (a Householder
/// QR of A' when that basis would be badly conditioned), so x = xp + Z w. Then the dual
/// active-set method of Goldfarb and Idnani (1983) runs on w, on the factor J = L^-T Q of
/// Z'HZ = L L', updated (a Householder reflection when a constraint enters, Givens rotations
/// when one leaves) rather than refactorised. A cold solve forms C Z once, so each scan of the
/// rows costs n_ineq (n - n_eq); a warm one computes Z' c only for the rows it adds. The scan
/// adds the most violated constraint and keeps the next two; the following additions are
/// chosen among those while they are still violated (partial pricing), and only a full scan
/// that finds nothing violated ends the solve. The factorisations and C Z are kept while the
/// change masks say H, A and C stayed the same. The equalities' multipliers are recovered
/// at the end from the factorisation of A.
/// A diagonal H is factorised in O(n); with 128 or more variables and no equalities the dual
/// method then works in the range space instead (as DAQP does): on the Cholesky factor of
/// N' D^-1 N for the active normals N (D = H plus the proximal weight), so that a step costs
/// O(n q_rows + q^2) for q active constraints of which q_rows are rows of C, not O(n^2). An
/// infeasible verdict there is confirmed by the null-space method from the same active set.
/// A warm start on changed matrices first holds its active set's rows as equalities: one
/// elimination of them gives a first candidate, and when that is not optimal Goldfarb-Idnani
/// steps continue from it on the same factorisation (the later sets' KKT systems solved
/// through it and a small Schur complement; at most 16 rows added or removed). The point it
/// ends at is returned (iterations = those steps, 0 when the set held) only when certified
/// optimal: H positive definite, primal feasible, multipliers of the right signs, stationary to
/// rounding. Its scans first re-check the constraints that were closest to their sides at the
/// previous answer, and scan everything only when none of those is violated. Otherwise the dual
/// method runs warm as above.
/// The iterate is dual feasible throughout and the dual objective never decreases, so a
/// constraint that cannot enter (no primal step, no active multiplier to release) proves
/// infeasibility. Ties in the ratio test go to the lowest active position (a Bland-type rule)
/// against cycling on degenerate problems. When H is only semi-definite, solve() runs proximal
/// point iterations x_{k+1} = argmin f(x) + rho/2 |x - x_k|^2 (each warm-started from the last
/// active set); a recession direction d (H d = 0, g'd < 0, d feasible for every constraint)
/// found between iterations proves unboundedness.
class QPSolver {
 public:
  QPSolver(int n, int n_eq, int n_ineq, const QPSettings& settings = QPSettings());
  ~QPSolver();
  QPSolver(QPSolver&&) noexcept;
  QPSolver& operator=(QPSolver&&) noexcept;

  int variables() const { return n_; }
  int maxEqualities() const { return nEq_; }
  int maxInequalities() const { return nIneq_; }

  const QPSettings& settings() const { return settings_; }
  /// Changes tolerances and limits. The next solve reads every part again: the copies were
  /// checked, and the factorisations judged, with the old tolerances.
  void setSettings(const QPSettings& settings);

  /// Solves `problem`, of which `changed` names the parts that differ from the last solve's
  /// (QPChange::All for a new problem). Throws std::invalid_argument for wrong sizes (a problem
  /// has n variables and at most n_eq and n_ineq rows; a change in the number of rows of A or C
  /// must flag A and b, or C and Bounds), non-finite H, g, A, b, C, NaN bounds, lower > upper,
  /// lb > ub, or H not symmetric or not positive semi-definite. The result stays valid (and is
  /// overwritten) until the next solve.
  const QPResult& solve(const QPProblem& problem, QPChange changed, QPStart start = QPStart::Cold);
  /// The same on views of the caller's storage (no copy beyond the one solve() makes of the
  /// parts it reads).
  const QPResult& solve(const QPProblemView& problem, QPChange changed, QPStart start = QPStart::Cold);

  /// Builds the least-violation workspace now (a second solver of n + n_ineq variables and
  /// 2 n_ineq rows: about ten (n + n_ineq)^2 doubles). Without this call it is built by the
  /// first solve that finds the inequalities infeasible with QPSettings::least_violation on,
  /// and that solve allocates; after it (or this call) every solve() is allocation-free. Call
  /// it up front when infeasible problems must be solved without allocating. Idempotent; does
  /// nothing when n_ineq = 0.
  void reserveLeastViolation();

  /// Sets the active set the next warm solve starts from (encoding of QPResult::active_set,
  /// size n_ineq + n).
  void setActiveSet(const Eigen::Ref<const Eigen::VectorXi>& activeSet);
  /// Seeds the next warm solve with the constraints of `problem` active at the point x (within
  /// feasibility_tolerance); for semi-definite problems x is also the first proximal centre.
  void setInitialPoint(const Eigen::Ref<const Eigen::VectorXd>& x, const QPProblem& problem);

  /// The last solve's result (status QPStatus::NotRun before the first).
  const QPResult& result() const { return result_; }

 private:
  // Copies and checks the parts of `problem` in `read` into the workspace (what they invalidate
  // first); the vectors are checked before anything is touched.
  void readProblem(const QPProblemView& problem, QPChange read);
  // The solve once the workspace holds the problem.
  void solveStored(QPStart start, std::chrono::steady_clock::time_point t0);
  // The objective (from H x at x when given), the violation (from C x at x when given), the time
  // and the warm-start state, once result_'s status, x, iterations, active set and multipliers
  // are set.
  void finishResult(const Eigen::VectorXd* rowValuesAtX, const Eigen::VectorXd* hxAtX,
                    std::chrono::steady_clock::time_point start);

  int n_, nEq_, nIneq_;
  QPSettings settings_;
  std::unique_ptr<detail::Workspace> work_;
  QPResult result_;
};

}  // namespace dbm
