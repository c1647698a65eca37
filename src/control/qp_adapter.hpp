#pragma once
// The controller's only door to dbm::QPSolver (internal). Every QP of a tick is described by
// QpProblem and solved by QpAdapter::solve, so a change of the solver's API touches this file
// and qp_adapter.cpp alone. The problem says which of its parts changed since the adapter's
// previous solve, for solvers that reuse what they derived from the unchanged ones.
#include <dbm/qp/result.hpp>
#include <dbm/qp/settings.hpp>
#include <dbm/qp/solver.hpp>

#include <Eigen/Core>

namespace dbm::control::detail {

/// minimise 1/2 u'Hu + g'u  s.t.  A u = b,  lower <= C u <= upper,  lb <= u <= ub (empty lb/ub:
/// none). Views only: the data live in the caller's workspaces.
struct QpProblem {
  using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
  using VectorRef = Eigen::Ref<const Eigen::VectorXd>;
  MatrixRef H;
  VectorRef g;
  MatrixRef A;
  VectorRef b;
  MatrixRef C;
  VectorRef lower;
  VectorRef upper;
  VectorRef lb;
  VectorRef ub;
  double minEigenvalue = 0.0;  // a lower bound on lambda_min(H) the caller proves (0: none)
};

/// Parts of a QpProblem that differ from the adapter's previous solve (bit mask).
enum QpChange : unsigned {
  kQpObjectiveMatrix = 1u << 0,   // H
  kQpObjectiveVector = 1u << 1,   // g
  kQpEqualities = 1u << 2,        // A (and b)
  kQpInequalityMatrix = 1u << 3,  // C
  kQpBounds = 1u << 4,            // lower, upper, lb, ub, b
  kQpEverything = 0x1fu,
};

class QpAdapter {
 public:
  /// Room for n variables, n_eq equalities and n_ineq general inequalities.
  QpAdapter(int n, int n_eq, int n_ineq, QPSettings settings);

  int variables() const { return solver_.variables(); }
  int maxInequalities() const { return solver_.maxInequalities(); }

  /// Solves; warm (size n_ineq + n, QPResult::active_set encoding) is the active set to start
  /// from, or null for a cold start. No heap allocation.
  QPStatus solve(const QpProblem& problem, unsigned changes, const Eigen::VectorXi* warm);
  /// Solves starting from this adapter's previous answer (its active set and, when only the
  /// vectors changed, its factorisation). No heap allocation.
  QPStatus resolve(const QpProblem& problem, unsigned changes);

  const Eigen::VectorXd& x() const { return solver_.result().x; }
  const Eigen::VectorXi& activeSet() const { return solver_.result().active_set; }
  int iterations() const { return solver_.result().iterations; }
  double solveTime() const { return solver_.result().solve_time; }

 private:
  QPStatus run(const QpProblem& p, unsigned changes, QPStart start);
  QPChange solverChanges(unsigned changes, bool sameShape) const;
  QPSolver solver_;
  // The solver reads the caller's views directly (QPProblemView): no copy, and no inert rows to
  // pad them to its room with. A problem without bounds on u gets these infinite ones.
  Eigen::VectorXd noLower_, noUpper_;
  Eigen::Index lastEqualities_ = -1, lastInequalities_ = -1;  // the previous solve's row counts
};

}  // namespace dbm::control::detail
