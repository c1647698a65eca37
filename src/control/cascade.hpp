#pragma once
// The lexicographic solve of the task levels on u (internal; the method is described in
// dbm/control/whole_body_controller.hpp).
//
// Equality level k: one QP  min |G u - r|^2 + eps |u - u_c|^2  s.t. the directions fixed so far
// (Q u = c, orthonormal rows) and the inequality rows held so far. Its new directions (G's rows
// projected off Q, orthonormalised by a column-pivoted QR with a rank threshold) join Q with
// c = Q_new u*. A level whose rows add no direction is already decided and needs no QP. The
// centre u_c starts at the answer so far and then moves to each answer (proximal-point steps,
// each a solve on the kept factorisation, as only g changes): the pull eps (u - u_c) biases
// G u* by O(eps) at first and vanishes geometrically, so the level's optimum is met to rounding
// while every QP stays strictly convex.
// Inequality level k: its rows join the held rows as "pending"; the next QP holds them too. Only
// when that QP is infeasible are the pending levels checked one by one (min R with the level
// held); a level that cannot hold gets its slack problem
//   min |w|^2 + eps |u - u_c|^2  s.t. Q u = c,  held rows,  C_k u - w <= upper_k,  C_k u + w >= lower_k,  w >= 0
// (with the same proximal steps) and is then held widened by its unique optimal slack w*.
// After the last level: min R(u) under everything held.
// Every QP gets the rows WorkingRows selects (near their bounds, or active at the same QP's
// last answer) and more until its answer violates none. An infeasible verdict of the QP solver
// is retried warm and then cold (it can misjudge degenerate problems, with many rows tight at
// once, from one start and not from another); a QP that still fails leaves its level out (the
// answer so far stands) and is counted in CascadeStats::failures.
// A deadline stops the cascade between levels (anytime): the first QP always runs (it holds the
// inequality levels above the first equality level, e.g. torque limits and contact stability),
// later levels start only before the deadline, and the answer is the last QP's, which holds
// every level solved so far (solvedLevels()).
#include <dbm/qp/settings.hpp>

#include <chrono>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "qp_adapter.hpp"
#include "reduced_problem.hpp"
#include "working_rows.hpp"

namespace dbm::control::detail {

struct CascadeSettings {
  double level_regularization = 1e-9;
  double rank_tolerance = 1e-10;
  QPSettings qp;
};

/// How the last tick went, for tests and benchmarks.
struct CascadeStats {
  int qp_solves = 0;
  int slack_solves = 0;
  int failures = 0;  ///< QPs that ended without an optimum (the level was then skipped)
  int iterations = 0;
  double qp_time = 0.0;  ///< seconds inside the QP solver
  int rows = 0;          ///< inequality rows given to the QPs, summed over the solves
  int rounds = 0;        ///< re-solves after rows were appended (see WorkingRows)
};

class Cascade {
 public:
  /// Workspaces for this problem's shapes (its dimension and levels). Slack problems get theirs
  /// the first time they are needed.
  void allocate(const ReducedProblem& problem, const CascadeSettings& settings);
  using Clock = std::chrono::steady_clock;
  /// Solves; the answer is u(). No heap allocation (except a level's first slack problem). No
  /// level after the first QP starts once `deadline` has passed. `start` (d entries; null: 0) is
  /// the first level's proximal centre and the point its working rows are chosen at: any point
  /// gives the same answer, one near it (the last tick's answer) gives the first QP fewer rows.
  void solve(const ReducedProblem& problem, Clock::time_point deadline = Clock::time_point::max(),
             const Eigen::VectorXd* start = nullptr);

  const Eigen::VectorXd& u() const { return u_; }
  /// How many levels, from the first, the last solve's answer holds (all unless a deadline
  /// stopped it).
  int solvedLevels() const { return solvedLevels_; }
  const CascadeStats& stats() const { return stats_; }

 private:
  struct Slot {  // the active set a QP of one role had at its last optimum
    Eigen::VectorXi active;
    bool valid = false;
    std::vector<int> rows;  // the rows of C nonzero in active (toAll's; the others are zero)
    int count = 0;
  };
  struct SlackWorkspace {
    std::unique_ptr<QpAdapter> qp;
    Eigen::MatrixXd H, A, C;
    Eigen::VectorXd g, lower, upper, lb, ub;
    Slot slot;
  };

  // One QP on u under the equalities and the bounds given; u_ and the slot on success.
  // continuing: start from the previous main solve (same H, A, C: the solver keeps its
  // factorisation) instead of the slot's active set. hMin: a lower bound on H's smallest
  // eigenvalue (0: none known).
  bool solveMain(const ReducedProblem& p, const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                 const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Slot& slot, bool continuing = false,
                 double hMin = 0.0);
  // Equality level k's QP (retrying after the pending levels are resolved).
  void solveEqualityLevel(const ReducedProblem& p, int k);
  void solveTieBreak(const ReducedProblem& p);
  // Checks the pending levels in order, holding each one as it is or widened by its slack.
  void resolvePending(const ReducedProblem& p);
  void holdWithSlack(const ReducedProblem& p, int k);
  // Projects level k's G off the fixed directions and factorises it; returns how many new
  // directions it has.
  int newDirections(const ReducedProblem& p, int k);
  // Appends those directions (newDirections leaves them in basis_) to the fixed ones, valued at u_.
  void addDirections(int count);
  void enableRows(const ReducedProblem& p, int k, Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;

  CascadeSettings settings_;
  int d_ = 0, nineq_ = 0;
  std::unique_ptr<QpAdapter> main_;
  Eigen::MatrixXd Q_;  // fixed directions, rows 0..fixed_-1
  Eigen::VectorXd c_;
  int fixed_ = 0;
  Eigen::VectorXd heldLower_, heldUpper_;    // rows of the verified levels (others infinite)
  Eigen::VectorXd trialLower_, trialUpper_;  // held + pending
  std::vector<int> pending_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd g_, u_, Gtr_, previous_, rowScratch_;
  WorkingRows working_;
  std::vector<Slot> levelSlots_, checkSlots_;
  Slot tieBreakSlot_;
  std::vector<SlackWorkspace> slack_;
  std::vector<Eigen::MatrixXd> projected_;  // per equality level: d x rows (G projected off Q, transposed)
  Eigen::MatrixXd basis_, scratch_;         // d x max rows
  Eigen::VectorXd work_;
  Eigen::VectorXd empty_;
  Eigen::MatrixXd emptyMatrix_;
  CascadeStats stats_;
  int solvedLevels_ = 0;
  bool refactor_ = false;  // the next proximal step has a new H
};

}  // namespace dbm::control::detail
