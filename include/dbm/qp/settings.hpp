#pragma once
// Tolerances and limits of dbm::QPSolver.
#include <limits>

namespace dbm {

struct QPSettings {
  /// A constraint counts as satisfied when its violation, divided by the norm of its row, is at
  /// most this (absolute; rows are not rescaled otherwise).
  double feasibility_tolerance = 1e-9;
  /// A new constraint is linearly dependent on the active ones when the part of its row (in the
  /// metric of H) outside their span is below this, relative to the whole row. Dependent
  /// constraints that are violated make the problem infeasible (after the dual step). The same
  /// relative threshold marks a row of A as dependent on the rows before it (its remaining
  /// largest entry, or its distance to their span, relative to its norm); dependent equalities
  /// must agree with the others to feasibility_tolerance, or the problem is infeasible.
  double dependency_tolerance = 1e-10;
  /// H (Z'HZ when there are equalities) is used as is (pure Goldfarb-Idnani) when its Cholesky
  /// factor's smallest pivot squared is at least this times its largest diagonal entry;
  /// otherwise it is treated as only positive semi-definite and solved by proximal-point
  /// iterations (see proximal_weight).
  double definiteness_tolerance = 1e-12;
  /// Proximal-point weight rho, relative to max(max|H_ij|, max|g_i|) (1 when both are 0): PSD
  /// problems (LPs included) are solved as a sequence of strictly convex QPs
  /// min f(x) + rho/2 |x - x_k|^2, each warm-started from the previous active set, so one step
  /// moves x by about 1 / proximal_weight. Smaller weights take fewer steps on LPs but make the
  /// steps' arithmetic less exact (a weight of 1e-6 already gives false infeasibility verdicts
  /// from rounding); 1e-3 balances both. H + rho I must be positive definite, so H with an
  /// eigenvalue below -rho is rejected as not positive semi-definite.
  double proximal_weight = 1e-3;
  /// Proximal iterations stop when |x_{k+1} - x_k|_inf <= this * (1 + |x_{k+1}|_inf).
  double proximal_tolerance = 1e-9;
  /// Cap on proximal iterations (each one counts its own active-set iterations too).
  int max_proximal_iterations = 200;
  /// Cap on active-set iterations (constraint additions and removals) per solve.
  int max_iterations = 10000;
  /// Wall-clock limit of one solve in seconds; infinity means none.
  double time_limit = std::numeric_limits<double>::infinity();
  /// Symmetry check of H: |H_ij - H_ji| <= this * max(1, max|H|).
  double symmetry_tolerance = 1e-9;
  /// When the inequalities cannot all hold, also compute the least-violation point (the
  /// minimiser of the squared violation of the general inequalities l <= Cx <= u, with the
  /// equalities and the variable bounds kept hard, and among those points the one with the
  /// smallest objective), and report it as QPStatus::LeastViolation (QPStatus::Infeasible, with
  /// no point, when it is off, or when the equalities and bounds cannot hold either). Costs a
  /// second workspace of n + n_ineq variables at construction.
  bool least_violation = true;
};

}  // namespace dbm
