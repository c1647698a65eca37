#pragma once
// What dbm::QPSolver::solve returns.
#include <dbm/spatial/types.hpp>

#include <Eigen/Core>

namespace dbm {

enum class QPStatus {
  Optimal,        ///< x is a minimiser to the tolerances of QPSettings
  Infeasible,     ///< no x satisfies all constraints; x is the least-violation point when
                  ///< QPSettings::least_violation is on and the equalities and bounds can hold
  Unbounded,      ///< the objective decreases without bound along a feasible ray
  MaxIterations,  ///< the iteration cap was hit; x is the last iterate
  TimeLimit       ///< the time limit was hit; x is the last iterate
};

/// "optimal", "infeasible", "unbounded", "max_iterations" or "time_limit".
const char* toString(QPStatus status);

/// Encoding of QPResult::active_set entries.
enum ActiveBound : int { kInactive = 0, kAtLower = -1, kAtUpper = 1 };

struct QPResult {
  QPStatus status = QPStatus::Optimal;
  Eigen::VectorXd x;      ///< size n
  double objective = 0;   ///< 1/2 x'Hx + g'x at x
  int iterations = 0;     ///< active-set iterations (additions and removals), all phases
  /// Size n_ineq + n: entry i < n_ineq for row i of C, entry n_ineq + j for the bound of x_j;
  /// kAtLower (-1), kAtUpper (+1) or kInactive (0). Rows beyond the ones given stay 0.
  /// Equalities are always active and not listed.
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
