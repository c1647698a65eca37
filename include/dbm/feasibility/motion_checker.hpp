#pragma once
// Motion feasibility on a stance (paper section 3, eq. 19-21): can the contacts produce the
// wrench a desired centre-of-mass motion needs, by how much, without which contact, and where
// the centre of mass would have to move if they cannot.
#include <dbm/feasibility/motion_demand.hpp>
#include <dbm/geometry/stance.hpp>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>

namespace dbm {

namespace detail {
class MotionPrograms;
}

/// Not thread-safe: one checker per thread (the stance it was built from may be shared).
/// Feasibility programs on one stance, with their LP/QP workspaces built once: after
/// construction, check(), canBreak() and comOffset() allocate no heap memory. Consecutive calls
/// warm-start from the previous active set.
///
/// The margin LP is solved in reduced form. Moving the moment point from the world origin to
/// the CoM c is the invertible map T(c) = [I 0; -[c]x I], so G_C = T(c) G_0 and the equalities
/// read [G_0; Ebar] F = [f; m + c x f; 0] for the demanded wrench (f, m): their matrix does not
/// depend on the demand. The constructor factorises it once per variant (all contacts, and each
/// contact broken) into F = P b + N z (N an orthonormal basis of its null space), and each call
/// solves  max t  s.t.  (Zbar N) z - t >= -Zbar P b,  t <= t_cap  over (z, t): the same t* with
/// 6 + n_eq fewer variables and no equalities (and no LP at all when N is empty). Only the
/// right-hand side follows the demand, so a call first tries the previous optimum's active set:
/// when the least move keeping those constraints tight satisfies all the others, it is optimal
/// (the multipliers do not change) and the solver is not called; otherwise the solver restarts
/// from that active set.
class MotionChecker {
 public:
  /// Copies the stance (its geometry is fixed; build a new checker for a new stance).
  /// tolerance: feasibility tolerance on t, relative to max(1, |m (a_C - g)|).
  explicit MotionChecker(const Stance& stance, double tolerance = 1e-9);

  /// (a) + (b): feasibility of the motion and its margin.
  const MotionCheck& check(const MotionDemand& demand);
  /// (c): is the motion still feasible with contact `index` (or `name`) broken?
  bool canBreak(int index, const MotionDemand& demand);
  bool canBreak(const std::string& name, const MotionDemand& demand);
  /// The check with contact `index` broken (its wrench forced to 0, its rows dropped).
  const MotionCheck& checkWithout(int index, const MotionDemand& demand);
  /// (d): the smallest CoM shift that makes the motion feasible; box: |Delta_i| <= box_i
  /// (infinite entries = free; all must be >= 0).
  const ComOffset& comOffset(const MotionDemand& demand, const Eigen::Vector3d& box = Eigen::Vector3d::Constant(
                                                             std::numeric_limits<double>::infinity()));

  const Stance& stance() const;
  /// Makes the next calls start cold (the solver from no active constraint) instead of from the
  /// previous active set, e.g. to time cold solves or after a jump in the demand.
  void resetWarmStart();

  ~MotionChecker();
  MotionChecker(MotionChecker&&) noexcept;
  MotionChecker& operator=(MotionChecker&&) noexcept;

 private:
  std::unique_ptr<detail::MotionPrograms> programs_;  // the stance, the programs and their solvers
};

/// One-shot helpers (each builds only the program it solves, not all of a MotionChecker's).
MotionCheck checkMotion(const Stance& stance, const MotionDemand& demand);
bool canBreak(const Stance& stance, const std::string& name, const MotionDemand& demand);
ComOffset comOffset(const Stance& stance, const MotionDemand& demand,
                    const Eigen::Vector3d& box = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));

}  // namespace dbm
