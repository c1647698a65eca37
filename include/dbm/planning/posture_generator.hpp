#pragma once
// Static postures for a stance (paper sections 3 and 5): a configuration q that puts the named
// contact frames on their targets, within joint limits, and holds the robot still with contact
// wrenches the composite DBM accepts and joint torques inside their limits. Solved by Ipopt.
#include <dbm/dynamics/model.hpp>
#include <dbm/planning/contact_target.hpp>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace dbm::planning {

/// Verification tolerances: a posture is a success only when all of these hold at the returned
/// point, checked after the solve with the library's own kinematics and dynamics (independently
/// of Ipopt's verdict). W = m |g| is the robot's weight.
inline constexpr double kPlacementPositionTolerance = 1e-6;  ///< m, each contact point or frame origin
inline constexpr double kPlacementAngleTolerance = 1e-6;     ///< rad, each surface/line frame's rotation
inline constexpr double kBalanceTolerance = 1e-6;            ///< x W: Newton-Euler residual, Zbar F >= -tol, |Ebar F|
inline constexpr double kTorqueTolerance = 1e-6;             ///< relative: |tau_j| <= (1 + tol) effort_j

/// How Ipopt gets second derivatives of the Lagrangian.
enum class HessianApproximation {
  /// Forward differences of the exact (analytic) gradient of the Lagrangian along the nv
  /// configuration variables; the force block exactly. One factorisation per iteration.
  FiniteDifferences,
  /// Ipopt's limited-memory BFGS: no second derivatives, but many more linear solves.
  LimitedMemory
};

struct PostureOptions {
  HessianApproximation hessian = HessianApproximation::FiniteDifferences;
  double joint_weight = 1.0;             ///< cost 1/2 w |theta - theta_ref|^2 on the joints (rad)
  double base_orientation_weight = 1.0;  ///< cost 1/2 w |R - R_ref|_F^2 / 2 on the base (~ 1/2 w angle^2)
  double com_weight = 100.0;             ///< cost 1/2 w |c - c_target|^2 when a CoM target is given (m)
  double force_weight = 1e-3;            ///< cost 1/2 w |F / W|^2: among balancing wrenches, the smaller
  /// cost 1/2 w sum_j (tau_j / effort_j)^2 over the joints of finite effort: postures and wrenches
  /// that hold the stance with torque to spare (0: torques only bounded by their limits, so a
  /// posture close to the reference may use a joint's whole effort, leaving a controller nothing
  /// to correct with).
  double torque_weight = 0.0;
  /// Joints kept this far (rad or m) inside their position limits (a joint whose range is
  /// narrower than twice this: its midpoint), so that a controller tracking the posture has room
  /// to move every joint both ways. 0: postures may sit on a limit (a straight knee, say).
  double joint_limit_margin = 0.0;
  /// Zbar F >= min_margin (N, the rows have unit norm): wrenches kept this far inside the DBM, so
  /// the posture stays feasible for check_motion with a little to spare.
  double min_margin = 1.0;
  int max_iterations = 300;            ///< Ipopt max_iter
  double max_seconds = 10.0;           ///< Ipopt max_cpu_time
  double tolerance = 1e-7;             ///< Ipopt tol (scaled optimality)
  double constraint_tolerance = 1e-9;  ///< Ipopt constr_viol_tol: m, rad, x W, x effort
  int lbfgs_history = 10;              ///< Ipopt limited_memory_max_history
  int print_level = 0;                 ///< Ipopt print_level (0: silent)
  /// Ipopt mu_init of a warm start (a solve from q_init on the last successful solve's layout,
  /// which also starts from its multipliers); cold solves use Ipopt's default 0.1.
  double warm_mu = 1e-4;

  /// Throws std::invalid_argument naming a negative weight, a non-positive tolerance, ...
  void validate() const;
};

/// One posture problem. Vectors left empty take their default.
struct PostureRequest {
  std::vector<ContactTarget> contacts;  ///< at least one; F_ext follows this order
  Eigen::VectorXd reference;            ///< posture to stay close to (nq); default: neutralConfiguration
  /// Starting point (nq); default: the reference moved onto the targets. Given, and on the same
  /// layout (sites, contact kinds, rows) as the last successful solve, the solve is warm: it also
  /// starts from that solve's multipliers, with a small barrier parameter (warm_mu).
  Eigen::VectorXd q_init;
  Eigen::VectorXd com_target;                                    ///< (3) CoM to stay close to (cost com_weight)
  Eigen::Vector3d com_lower = Eigen::Vector3d::Constant(-kInf);  ///< CoM box, a constraint
  Eigen::Vector3d com_upper = Eigen::Vector3d::Constant(kInf);
};

struct PostureResult {
  bool success = false;      ///< every constraint verified within the tolerances above
  std::string status;        ///< Ipopt's return status in words (e.g. "Solve_Succeeded")
  std::string reason;        ///< empty on success; else the first constraint that failed and by how much
  Eigen::VectorXd q;         ///< the posture (the best point found, also on failure)
  Eigen::VectorXd wrenches;  ///< balancing F_ext in makeStance(contacts) layout (world frame)
  /// checkMotion's margin of the stance (contacts at their targets) at this posture's CoM: the
  /// best achievable, which the reported wrenches need not reach (they also respect torques).
  double margin = -kInf;
  Eigen::VectorXd torques;          ///< g(q) - Jbar(q)' F, size nv (the base's six entries ~ 0)
  Eigen::MatrixX2d contact_errors;  ///< per contact: position error (m), angle error (rad; 0 for points)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  int iterations = 0;
  double solve_time = 0.0;  ///< seconds, wall clock, the whole call
};

/// Finds static postures of one model; keeps its Ipopt instance and workspaces between calls.
/// Not thread-safe: one generator per thread.
///
/// Formulation (in full in src/planning/posture_problem.hpp): variables are the base position,
/// a rotation vector about the starting point's base orientation (R = R0 exp([w]x), so no
/// quaternion constraint is needed and the tangent space is exact), the joint angles (bounded
/// by the joint limits) and F_ext / W. Constraints: contact placements, CoM box, Zbar F >=
/// min_margin, Ebar F = 0, Newton-Euler balance about the world origin, |g - Jbar' F| <= effort.
/// Exact first derivatives (analytic, including d(g - Jbar' F)/dq). Second derivatives by
/// default from forward differences of those (PostureOptions::hessian), or Ipopt's L-BFGS.
class PostureGenerator {
 public:
  explicit PostureGenerator(const Model& model, const PostureOptions& options = {});
  ~PostureGenerator();
  PostureGenerator(PostureGenerator&&) noexcept;
  PostureGenerator& operator=(PostureGenerator&&) noexcept;

  /// Throws std::invalid_argument for bad input (unknown sites, non-rotations, NaN, wrong sizes,
  /// an empty contact list, a CoM box with lower > upper); never for a request that cannot be
  /// met, which returns success = false with the reason.
  PostureResult solve(const PostureRequest& request);

  const Model& model() const;
  const PostureOptions& options() const;
  void setOptions(const PostureOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dbm::planning
