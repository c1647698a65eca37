#pragma once
// The whole-body controller (paper section 4, Algorithm 1): at every tick, joint torques that
// keep every contact stable (the composite DBM) and meet a strict priority list of tasks.
//
// The problem of one tick, on x = [qdd; tau; F_ext]:
//   level 0 (the physics, always first):  H qdd + h0 = S' tau + Jbar' F_ext,  Jbar qdd + Jbardot v = 0
//   level k = 1..p (the task list):       A_k x = b_k,  lower_k <= C_k x <= upper_k
// with the residual of a level r_k(x) = |A_k x - b_k|^2 + |max(0, C_k x - upper_k)|^2
// + |max(0, lower_k - C_k x)|^2. The answer is lexicographically optimal: r_1 is minimal over
// the solutions of level 0, r_2 minimal among those, and so on. Jbar has 6 world-aligned rows
// [linear velocity of the reference point; angular velocity] per line or surface contact and
// the 3 linear rows of its point per point contact, in F_ext's order (dbm::Stance's layout).
//
// Formulation (equivalent to Algorithm 1, see below):
// 1. Level 0. The actuated rows of eq. 22 give tau = H_a qdd + h0_a - Jbar_a' F, so x is an
//    affine function of y = [qdd; F], and level 0 is M y = m with M = [H_u  -Jbar_u'; Jbar  0]
//    (H_u: the 6 floating-base rows). A column-pivoted QR of M, M P = Q [R11 R12], gives its
//    rank, a particular solution y0 (a least-squares one when redundant contacts make M y = m
//    inconsistent to rounding) and a basis N = P [-R11^-1 R12; I] of its null space (rescaled on
//    the metric |tau|^2 + |F|^2 before the levels see it), once per tick: x = x0 + Phi u for
//    every u, and u has nv - 6 + (nf - rank Jbar) entries (the torques' degrees of freedom and
//    the internal forces of redundant contacts). A rank-deficient Jbar is thus not an error: its
//    dependent rows drop out of M's basis, and the wrench directions it cannot see are decided
//    by the later levels and the tie-break below.
// 2. The levels are solved in order on u, each by one strictly convex QP of the project's
//    QPSolver. Two facts make the cascade exact:
//    - Equality rows (A x = b): the minimiser's image A x* is unique (the residual is strictly
//      convex in A x and the feasible set is convex), so the level's optimal set is
//      {x feasible : A x = A x*}. Its new directions (A's rows projected off the previous levels'
//      ones, orthonormalised with a rank threshold) are added to the equalities of every later QP,
//      exactly as N_prev shrinks in Algorithm 1.
//    - Inequality rows solved with slacks w (min |w|^2 s.t. C x - w <= upper, C x + w >= lower,
//      w >= 0): the optimal slack w* is unique (strictly convex in w), so the level's optimal set
//      is exactly {x feasible : lower - w* <= C x <= upper + w*}; those rows, so widened, become
//      inequality constraints of every later QP (Algorithm 1's C_a, C_tau). When a level's
//      inequalities can all hold (w* = 0, the usual case) no slack problem is solved: a level of
//      inequalities only is held as hard constraints by the next QP, and only when that QP is
//      infeasible are the pending levels checked one by one (Algorithm 1, lines 11-17).
//    u is scaled so that |tau|^2 + |F_ext|^2 = |u|^2 + (linear terms) (a Cholesky factor of that
//    metric on level 0's basis), which keeps every QP well conditioned and gives each row of
//    torque limits or of a DBM norm <= 1 on u. An equality level's QP minimises
//    |A x - b|^2 + eps |u - u_c|^2 (eps = level_regularization |A Phi|^2 / dim u), strictly
//    convex although A has few rows; the centre u_c starts at the answer so far and then moves to
//    each answer (proximal-point steps, on the solver's kept factorisation; eps falls a
//    hundredfold when steps stall), so the pull vanishes and the level's optimum is met to
//    rounding. The pull never changes a level's optimal set, only which of its answers a QP
//    returns.
//    Each QP is given the rows near their bounds (and those active at the same QP's last answer);
//    rows its answer violates are appended and it is solved again, until none is: a KKT point of
//    the rows given that satisfies all rows is optimal with all of them.
// 3. Among the answers left after the last level: the minimiser of
//    R(x) = |tau|^2 + force_weight * |F_ext|^2 (strictly convex on level 0's solutions; the
//    force term decides what tau cannot, such as internal forces between redundant contacts).
// Algorithm 1's H^{1/2} metric only changes which answer each pseudo-inverse picks among a
// level's optimal ones; the optimal sets, hence every level's residual, are the same.
//
// Per tick: one forward dynamics pass, the contact Jacobians, the QR of M', the levels' rows
// mapped onto u, and one QP (plus its proximal steps) per equality level and one for the
// tie-break, each warm-started from the active set the same QP had at the previous tick. No heap
// allocation once the contact set and the task list are unchanged: workspaces are shaped by the
// first tick after a change, and again (allocating) at a tick where Jbar's rank changes; a
// level's slack problem gets its workspace the first time that level cannot hold.
#include <dbm/control/output.hpp>
#include <dbm/control/settings.hpp>
#include <dbm/control/tasks.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/geometry/contact.hpp>
#include <dbm/geometry/stance.hpp>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dbm::control {

class WholeBodyController {
 public:
  /// Copies the model. Throws std::invalid_argument for settings out of range.
  explicit WholeBodyController(const Model& model, const ControllerSettings& settings = {});
  ~WholeBodyController();
  WholeBodyController(WholeBodyController&&) noexcept;
  WholeBodyController& operator=(WholeBodyController&&) noexcept;

  const Model& model() const;
  const ControllerSettings& settings() const;

  // ---- contacts (each takes effect at the next tick) ---------------------------------------
  /// Adds a contact held by the model frame `frame` (also the contact's name). A line or
  /// surface contact lives in that frame's placement at the current q (its vertices and
  /// reference point in the frame's x-y plane). A point contact sits at its location in that
  /// frame; its friction pyramid is oriented by surface_rotation (a world rotation whose z axis
  /// is the surface normal), by default by the frame's rotation. The DBM of each contact shape
  /// (vertices, cone, reference point) is computed once and cached. Throws std::invalid_argument
  /// for an unknown frame, a duplicate name, a surface_rotation that is not a rotation or given
  /// for a line or surface contact; the controller is then unchanged. Returns the contact's index.
  int addContact(const std::string& frame, const Contact& contact,
                 const std::optional<Eigen::Matrix3d>& surface_rotation = std::nullopt);
  /// Removes the named contact (throws std::invalid_argument when there is none).
  void removeContact(const std::string& name);
  bool hasContact(const std::string& name) const;
  /// Where each contact's wrench sits in F_ext (and in ControlOutput::wrenches).
  const std::vector<ContactLayout>& layout() const;
  /// The contacts with their DBMs, placed as by the last compute() or hierarchy() (identity
  /// placements before the first).
  const Stance& stance() const;

  // ---- tasks -------------------------------------------------------------------------------
  /// Replaces the task list (one entry per priority level, highest first). Throws
  /// std::invalid_argument, leaving the previous list in place, for an empty list or level,
  /// unknown frames, duplicate task names, negative gains, targets or limits of the wrong size.
  void setTasks(const std::vector<Level>& levels);
  const std::vector<Level>& levels() const;
  /// The task of that name, to change its targets or gains in place between ticks (no
  /// allocation). Throws std::invalid_argument for an unknown name (or, for the typed overload,
  /// a task of another type). Sizes and values are checked again by the next compute().
  Task& task(const std::string& name);
  template <class T>
  T& task(const std::string& name) {
    T* typed = std::get_if<T>(&task(name));
    if (typed == nullptr) throwWrongTaskType(name);
    return *typed;
  }

  // ---- ticks -------------------------------------------------------------------------------
  /// One tick at state (q, v): the lexicographically optimal x and its levels' residuals. The
  /// result stays valid until the next call. Throws std::invalid_argument (nothing changed) for
  /// q or v of the wrong size or not finite, an empty task list, or tasks made invalid in place.
  const ControlOutput& compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);
  /// The same tick within a time budget (seconds from the call, > 0; infinity: none), an anytime
  /// hierarchy: once the budget is spent, no further level starts, and the answer is the one that
  /// holds the levels solved so far (ControlOutput::levels_solved, LevelReport::solved). The
  /// tick's dynamics and its first QP always run, so level 0 and the inequality levels above the
  /// first equality level (torque limits, contact stability) hold whatever the budget; a level
  /// that has started runs to its end, so a tick can overrun the budget by one level's solve.
  const ControlOutput& compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                               double time_budget);
  /// The last tick's answer.
  const ControlOutput& output() const;
  /// The problem compute(q, v) solves, as plain matrices on x = [qdd; tau; F_ext]: level 0 (eq. 22
  /// and the contact constraint, as equalities), then one level per task-list entry. Does not
  /// change the controller's answer or warm starts.
  std::vector<HierarchyLevel> hierarchy(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v);

  /// Sizes of x = [qdd; tau; F_ext].
  int accelerationSize() const;  ///< nv
  int torqueSize() const;        ///< nv - 6 (floating base) or nv
  int wrenchSize() const;        ///< F_ext

 private:
  [[noreturn]] static void throwWrongTaskType(const std::string& name);
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dbm::control
