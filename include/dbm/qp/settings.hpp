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
  /// First proximal-point weight rho, relative to max(max|H_ij|, max|g_i|) (1 when both are 0): PSD
  /// problems (LPs included) are solved as a sequence of strictly convex QPs
  /// min f(x) + rho/2 |x - x_k|^2, each warm-started from the previous active set, so one step
  /// moves x by about 1 / proximal_weight. Smaller weights take fewer steps on LPs but make the
  /// steps' arithmetic less exact (a weight of 1e-6 already gives false infeasibility verdicts
  /// from rounding); 1e-3 balances both. The weight adapts: when a step is more than half the
  /// previous one (a direction of curvature below rho) it is cut tenfold, down to 1e-4 times
  /// its first value. H + rho I must be positive definite, so H with an eigenvalue below -rho
  /// is rejected as not positive semi-definite.
  double proximal_weight = 1e-3;
  /// Proximal iterations stop when x_{k+1} is optimal for the original problem, judged by its
  /// KKT conditions with the subproblem's multipliers: primal feasibility, the multipliers' signs
  /// and complementarity hold by construction (each subproblem is solved exactly by the dual
  /// method), and the stationarity residual r = H x + g + A'y + C'z + z_box (which equals
  /// -rho (x_{k+1} - x_k)) must satisfy |r|_inf <= this * max(s, |Hx|, |g|, |A'y|, |C'z|,
  /// |z_box|)_inf, s = max(max|H_ij|, max|g_i|) (1 when both are 0): the scaled dual residual
  /// of OSQP and proxsuite, relative to the largest of its terms. The test is on the gradient,
  /// not on the step: a step test must shrink with rho and asks for steps that rounding cannot
  /// deliver once rho is small. How the default, 1e-9, was chosen: it is the accuracy the
  /// benchmark asks of proxsuite (eps_abs), it keeps the old rule's answers on this project's
  /// tests, and with it the objective of every dense Maros-Meszaros problem solved lies within
  /// 1.2e-9 (relative) of the best feasible answer of daqp, proxsuite and quadprog
  /// (benchmarks/compare_qp_maros.py), and x within 1e-6 of the planted optimum of
  /// tests/cpp/test_qp_general.cpp's LP-like problems. 1e-6 was measured too: objective errors
  /// up to 6e-10 on the LP-like Maros-Meszaros problems, and up to half the time on a few
  /// (QSCAGR7, QSC205), so a caller who needs less accuracy may loosen it.
  double proximal_tolerance = 1e-9;
  /// Proximal iterations in a row that fail to lower the residual estimate rho |x_{k+1} - x_k|
  /// below 0.9 times its best value so far count as stalled. After 8, 16, 32, ... of them the
  /// iterate's explicit residual (as for proximal_tolerance) is evaluated, and the solve ends
  /// Optimal when it is within max(proximal_tolerance, 1e-8) of its terms: progress has stopped
  /// at the floor that rounding in the subproblems leaves (about eps / 1e-7 = 2.2e-9 relative
  /// once the adaptive weight is at its floor, 1e-7 of the data scale; 1e-8 leaves a few times
  /// that for the dual method's growth of it on ill-conditioned active sets, and is still 20
  /// times below the 2e-7 of a run that is not optimal, the stalled slope stance of
  /// tests/python/test_feasibility.py before its fix). Only when this many stalled iterations
  /// end on an iterate that fails that test is the status QPStatus::MaxIterations. A run whose
  /// residual keeps falling is never stopped by this (only by max_iterations or time_limit);
  /// each iteration's active-set steps count towards max_iterations too.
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
  /// no point, when it is off, or when the equalities and bounds cannot hold either). Needs a
  /// second workspace of n + n_ineq variables, built by the first solve that needs it (or by
  /// QPSolver::reserveLeastViolation), not by the constructor.
  bool least_violation = true;
};

}  // namespace dbm
