#pragma once
// The controller's only door to dbm::QPSolver (internal). Every QP of a tick is a QPProblemView
// of the caller's workspaces, solved by QpAdapter::solve, so a change of the solver's API touches
// this file and qp_adapter.cpp alone. The caller says which parts changed since the adapter's
// previous solve (QPChange); a change in the number of rows makes every part new. Empty lb/ub
// mean no bounds on u.
#include <dbm/qp/result.hpp>
#include <dbm/qp/settings.hpp>
#include <dbm/qp/solver.hpp>

#include <Eigen/Core>

namespace dbm::control::detail {

class QpAdapter {
 public:
  /// Room for n variables, n_eq equalities and n_ineq general inequalities.
  QpAdapter(int n, int n_eq, int n_ineq, QPSettings settings);

  int variables() const { return solver_.variables(); }
  int maxInequalities() const { return solver_.maxInequalities(); }

  /// Solves; warm (size n_ineq + n, QPResult::active_set encoding) is the active set to start
  /// from, or null for a cold start. No heap allocation.
  QPStatus solve(const QPProblemView& problem, QPChange changes, const Eigen::VectorXi* warm);
  /// Solves starting from this adapter's previous answer (its active set and, when only the
  /// vectors changed, its factorisation). No heap allocation.
  QPStatus resolve(const QPProblemView& problem, QPChange changes);

  const Eigen::VectorXd& x() const { return solver_.result().x; }
  const Eigen::VectorXi& activeSet() const { return solver_.result().active_set; }
  int iterations() const { return solver_.result().iterations; }
  double solveTime() const { return solver_.result().solve_time; }

 private:
  QPStatus run(const QPProblemView& p, QPChange changes, QPStart start);
  QPSolver solver_;
  // The solver reads the caller's views directly (QPProblemView): no copy, and no inert rows to
  // pad them to its room with. A problem without bounds on u gets these infinite ones.
  Eigen::VectorXd noLower_, noUpper_;
  Eigen::Index lastEqualities_ = -1, lastInequalities_ = -1;  // the previous solve's row counts
};

}  // namespace dbm::control::detail
