#pragma once
// What the solver keeps from one solve to the next, in one place: which copies of the problem
// hold checked input, which derived data (factorisations, products) belong to the current
// problem, and what the next warm start starts from. QPSolver::solve calls invalidate() with
// the parts it is about to read, before it reads them; nothing else guesses what changed.
#include <dbm/qp/problem.hpp>

namespace dbm::detail {

struct CacheState {
  /// Parts of the problem whose copies in the workspace (DenseProblem) hold checked input.
  QPChange stored = QPChange::None;

  // ---- derived data, each valid for the parts named (GoldfarbIdnani unless said otherwise) ----
  /// The null-space basis Z of A (EqualityBasis): A.
  bool null_space = false;
  /// The factorisation of H (or of Z'HZ, with H Z and Z'HZ): H, A. The regularisation and the
  /// verdict it was made with are kept with it.
  bool factor = false;
  /// C Z for the current Z: A, C.
  bool null_space_rows = false;
  /// The core's last solve was on the current H, A and C (so C Z pays for itself): H, A, C.
  bool repeated_matrices = false;
  /// J and R of the core's own active set for the current H, A and C, so that a warm start
  /// with new g, b and bounds may keep them (a hot start): H, A, C.
  bool active_set = false;
  /// WarmSetShortcut's elimination of its held rows and reduced Hessian (for the held set it
  /// records): H, A, C.
  bool shortcut_factor = false;
  /// The last solve was certified by WarmSetShortcut and its final state (held set, border,
  /// active set) is that answer's: H, A, b, C, bounds (only g may change for its hot resolve).
  bool shortcut_answer = false;
  /// WarmSetShortcut's definiteness reference, a proven eigenvalue bound of a nearby H that
  /// each use re-checks against the current H: no part invalidates it, new tolerances do.
  bool definite_reference = false;

  // ---- what the next warm start starts from (kept across changes: that is its purpose) ----
  bool warm_set = false;       ///< the workspace's warm active set is set
  bool initial_point = false;  ///< ... and came with a point (setInitialPoint): the first proximal centre
  bool last_x = false;         ///< the last optimal x is kept (the first proximal centre otherwise)

  /// Forgets the copies of the parts in `changed` and everything derived from them.
  void invalidate(QPChange changed) {
    stored &= ~changed;
    if (hasAny(changed, QPChange::A)) null_space = false;
    if (hasAny(changed, QPChange::H | QPChange::A)) factor = false;
    if (hasAny(changed, QPChange::A | QPChange::C)) null_space_rows = false;
    if (hasAny(changed, QPChange::H | QPChange::A | QPChange::C))
      repeated_matrices = active_set = shortcut_factor = false;
    if (hasAny(changed, ~QPChange::G)) shortcut_answer = false;
  }

  /// New tolerances: every copy and everything derived is re-made with them (the warm start
  /// stays).
  void invalidateTolerances() {
    invalidate(QPChange::All);
    definite_reference = false;
  }
};

}  // namespace dbm::detail
