#pragma once
// What dbm::QPSolver::solve returns.
#include <dbm/spatial/types.hpp>

#include <Eigen/Core>

namespace dbm {

enum class QPStatus {
  NotRun,          ///< no solve has written this result yet
  Optimal,         ///< x is a minimiser to the tolerances of QPSettings
  Infeasible,      ///< no x satisfies all constraints, and no point is computed (x is meaningless)
  LeastViolation,  ///< infeasible; x is the least-violation point (QPSettings::least_violation)
  Unbounded,       ///< the objective decreases without bound along a feasible ray
  MaxIterations,   ///< the iteration cap was hit; x is the last iterate
  TimeLimit        ///< the time limit was hit; x is the last iterate
};

/// "not_run", "optimal", "infeasible", "least_violation", "unbounded", "max_iterations" or
/// "time_limit".
const char* toString(QPStatus status);

/// Where an inequality or bound stands at the answer; QPResult::active_set stores toInt() of it.
enum class ActiveBound : int { Inactive = 0, AtLower = -1, AtUpper = 1 };

/// The int QPResult::active_set (and QPSolver::setActiveSet) uses for `bound`.
constexpr int toInt(ActiveBound bound) { return static_cast<int>(bound); }

struct QPResult {
  QPStatus status = QPStatus::NotRun;
  Eigen::VectorXd x;     ///< size n
  double objective = 0;  ///< 1/2 x'Hx + g'x at x
  int iterations = 0;    ///< active-set iterations (additions and removals), all phases
  /// Size n_ineq + n: entry i < n_ineq for row i of C, entry n_ineq + j for the bound of x_j;
  /// toInt(ActiveBound::AtLower) (-1), toInt(ActiveBound::AtUpper) (+1) or
  /// toInt(ActiveBound::Inactive) (0). Rows beyond the problem's stay 0. Equalities are always
  /// active and not listed.
  Eigen::VectorXi active_set;
  /// Multipliers with H x + g + A'y + C'z + z_box = 0: z <= 0 at a lower bound, >= 0 at an
  /// upper bound, 0 when inactive (sizes n_eq, n_ineq, n).
  Eigen::VectorXd y;
  Eigen::VectorXd z;
  Eigen::VectorXd z_box;
  /// Largest violation of any constraint at x (equalities and bounds included), per unit row norm.
  double violation = 0;
  double solve_time = 0;  ///< seconds
};

}  // namespace dbm
