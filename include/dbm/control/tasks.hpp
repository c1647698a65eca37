#pragma once
// The tasks of the whole-body controller (paper section 4, eq. 24-28). Each task is a plain
// value: the controller keeps its own copy (WholeBodyController::setTasks) and reads its targets
// at every tick, so they can be changed in place between ticks (WholeBodyController::task)
// without any allocation.
//
// Tasks that track a target give a desired acceleration
//   a_des = acceleration + kp * (target - current) + kd * (velocity - current velocity),
// so a task with kp = kd = 0 asks for `acceleration` alone (the target is then unused).
#include <dbm/spatial/transform.hpp>

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dbm::control {

/// |tau| <= limit for every actuated joint (an inequality on tau, the third form of eq. 24).
struct TorqueLimits {
  std::string name = "torque_limits";
  /// Empty: the model's effort limits of the actuated joints; one entry: the same limit for every
  /// joint; otherwise one entry per actuated joint. Entries must be >= 0 (0: a joint that must
  /// not be driven, e.g. a failed motor; infinity: no limit).
  Eigen::VectorXd limit;
};

/// Zbar F_ext >= 0 and Ebar F_ext = 0 with the composite DBM of the current contacts (eq. 16,
/// with F_ext tied to tau by eq. 22-23): every contact stays stable.
struct ContactStability {
  std::string name = "contact_stability";
};

/// Centre-of-mass acceleration (eq. 25): J_C qdd = a_des - Jdot_C v.
struct ComTask {
  std::string name = "com";
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< feed-forward (world)
  Eigen::Vector3d target = Eigen::Vector3d::Zero();        ///< CoM position (world), used when kp > 0
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< CoM velocity (world), used when kd > 0
  double kp = 0.0;
  double kd = 0.0;
};

/// Which rows of a frame's motion a FrameTask controls.
enum class FrameMask {
  Full,     ///< 6 rows: [linear; angular]
  Linear,   ///< 3 rows: the linear acceleration of the frame origin
  Angular,  ///< 3 rows: the angular acceleration
};

/// "full", "linear" or "angular".
const char* toString(FrameMask mask);
/// Parses "full", "linear" or "angular"; throws std::invalid_argument otherwise.
FrameMask parseFrameMask(const std::string& text);

/// Acceleration of a model frame (eq. 26), world-aligned, at the frame origin:
/// J_frame qdd = a_des - Jdot_frame v (rows chosen by mask). Several frames may share a level.
/// Orientation errors are rotation vectors in world axes: log(target.rotation * R^T).
struct FrameTask {
  std::string frame;
  FrameMask mask = FrameMask::Full;
  std::string name;  ///< empty: the frame name
  /// Feed-forward acceleration and target velocity: empty (zero) or 3 entries (Linear/Angular
  /// mask) or 6 entries [linear; angular] (Full mask).
  Eigen::VectorXd acceleration;
  Eigen::VectorXd velocity;
  Transform target;  ///< world placement of the frame, used when kp > 0
  double kp = 0.0;
  double kd = 0.0;
};

/// Angular acceleration of a frame, e.g. the trunk (eq. 27): J_rot qdd = a_des - Jdot_rot v,
/// with the orientation error log(target * R^T) (world axes).
struct OrientationTask {
  std::string frame;
  std::string name;  ///< empty: the frame name
  Eigen::Matrix3d target = Eigen::Matrix3d::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< target angular velocity (world)
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< feed-forward (world)
  double kp = 0.0;
  double kd = 0.0;
};

/// Joint accelerations (eq. 28): [0 I] qdd = a_des for the joints (the floating base's 6
/// coordinates are not controlled). The position error is the joint part of q_target - q
/// (dbm::difference). A fixed-base model controls all of its nv coordinates.
struct PostureTask {
  std::string name = "posture";
  Eigen::VectorXd target;        ///< configuration (nq); empty: the model's neutral configuration
  Eigen::VectorXd velocity;      ///< joint velocities (nv - 6, or nv for a fixed base); empty: zero
  Eigen::VectorXd acceleration;  ///< feed-forward (same size as velocity); empty: zero
  double kp = 0.0;
  double kd = 0.0;
};

/// The model's joint position and velocity limits as acceleration bounds over a horizon h:
/// two rows per joint (floating base excluded),
///   q + h v + h^2/2 qdd in [q_min, q_max]   and   v + h qdd in [-v_max, v_max].
/// Joints without a limit get infinite bounds.
struct JointLimits {
  std::string name = "joint_limits";
  double horizon = 0.05;  ///< seconds, > 0
};

/// The wrench of one contact, in F_ext's layout (world-frame force, and for a line or surface
/// contact the moment about its reference point; see WholeBodyController::layout):
/// F_contact = wrench. An equality on F_ext alone, so at a level below the motion tasks it is
/// met with the internal forces that the stance leaves free. Its use: unload a contact before it
/// is removed (ramp `wrench` from the contact's last wrench to zero), so that the others' wrenches
/// do not jump when it goes. The contact must be in the controller when a tick is computed
/// (compute() throws std::invalid_argument naming it otherwise).
struct ContactWrenchTask {
  std::string contact;  ///< the contact's name (its frame's, as given to addContact)
  std::string name;     ///< empty: "wrench_" + contact
  /// 3 entries (point contact) or 6 (line, surface contact); empty: zero (unloaded).
  Eigen::VectorXd wrench;
};

using Task = std::variant<TorqueLimits, ContactStability, ComTask, FrameTask, OrientationTask, PostureTask, JointLimits,
                          ContactWrenchTask>;

/// A task's name (its frame for frame and orientation tasks without a name).
const std::string& taskName(const Task& task);

/// One priority level: one or more tasks whose rows are stacked and weighted equally.
struct Level {
  std::vector<Task> tasks;
  std::string name;  ///< empty: the task names joined by '+'

  Level() = default;
  /// Any single task is a level (implicit, so that a task list reads {TorqueLimits{}, ComTask{}, ...}).
  template <class T,
            class = std::enable_if_t<std::is_constructible_v<Task, T&&> && !std::is_same_v<std::decay_t<T>, Level>>>
  Level(T&& task) : tasks{Task(std::forward<T>(task))} {}  // NOLINT(google-explicit-constructor)
  Level(std::initializer_list<Task> list) : tasks(list) {}
  Level(std::string level_name, std::vector<Task> list) : tasks(std::move(list)), name(std::move(level_name)) {}
};

}  // namespace dbm::control
