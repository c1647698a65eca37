#pragma once
// Everything QPSolver::solve touches, allocated once at construction.
#include "cache_state.hpp"
#include "dense_problem.hpp"
#include "goldfarb_idnani.hpp"
#include "warm_set_shortcut.hpp"

#include <dbm/qp/result.hpp>
#include <dbm/qp/settings.hpp>

namespace dbm::detail {

/// One QP solved to the end: pure Goldfarb-Idnani when H is definite, proximal-point iterations
/// around it otherwise.
struct Phase {
  Phase() = default;
  Phase(const Phase&) = delete;  // core points at cache
  Phase& operator=(const Phase&) = delete;

  DenseProblem problem;
  /// What of the below (and, for the main phase, of the shortcut and the warm start) is current.
  CacheState cache;
  GoldfarbIdnani core;
  Eigen::VectorXd g_prox, centre, step, scratch;
  Eigen::VectorXd y, z, z_box, residual, term;  // the stopping test's multipliers and sums
  Eigen::VectorXd row_step, row_x;              // C d and C x of the centre's extrapolation
  Eigen::VectorXi warm;                         // starting active set (QPResult::active_set encoding)

  void allocate(int n, int neCap, int mCap);
  /// Runs to a final status; the answer is core.x(). centre0 (size n) is the first proximal
  /// centre when not null. Throws std::invalid_argument when H is not positive semi-definite.
  /// hot: the core still holds the factorisation of this problem's H, A, C and of the previous
  /// solve's active set (cache.activeSet: only g, b and the bounds changed), so it need not
  /// re-add constraints.
  QPStatus run(const QPSettings& settings, const CoreLimits& limits, bool useWarm, const Eigen::VectorXd* centre0,
               int& iterations, bool hot = false);

 private:
  bool isUnboundedRay(const Eigen::VectorXd& d, double hScale) const;
  // |H x + g + A'y + C'z + z_box|_inf at the core's answer and its multipliers; raises scale to
  // the largest |term|_inf.
  double stationarityResidual(double& scale);
  // Moves centre (the last answer) along step to the minimiser of the objective on that line
  // within the constraints; false (centre unchanged) when that is less than one step away.
  bool extrapolateCentre();
};

class Workspace {
 public:
  Workspace(int n, int neCap, int mCap);
  /// Builds the least-violation workspace (elastic) unless it exists or there are no rows of C.
  /// Allocates: construction stays O(n^2 + mCap n), and only the first solve that needs it
  /// (or QPSolver::reserveLeastViolation) pays for it.
  void ensureElastic();

  Phase main;
  /// Least violation, phase A: min 1/2|s|^2 over (x, s) with l - s <= Cx <= u + s, s >= 0.
  Phase elastic;
  bool has_elastic = false;  // elastic is allocated
  /// A warm start on changed matrices first tries the warm set and its repair; after f failed
  /// tries in a row the next 2^f - 1 warm starts skip it (f at most kMaxShortcutBackoff).
  WarmSetShortcut shortcut;
  static constexpr int kMaxShortcutBackoff = 6;
  int shortcut_failures = 0;
  int shortcut_wait = 0;
  /// Entries of the active set that changed in the last warm solve (0 after a cold one).
  int last_set_changes = 0;
  /// Entries of QPResult::z that may be nonzero (the others are): the shortcut's multipliers
  /// write the rows in use only.
  int z_extent = 0;
  Eigen::VectorXd original_lower, original_upper, Hx, cx;
  Eigen::VectorXd initial_point;  // valid when main.cache.initialPoint
  // The last optimal x (main.cache.lastX): the first proximal centre of a warm start
  // (consecutive problems are close).
  Eigen::VectorXd last_x;

 private:
  int n_, neCap_, mCap_;
};

}  // namespace dbm::detail
