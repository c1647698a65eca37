#pragma once
// The robot model: kinematic tree, inertias, limits and frames. Built once (from URDF or by
// hand), then only read by the algorithms; all per-tick scratch space lives in dbm::Data.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include <dbm/geometry/contact_site.hpp>
#include <dbm/spatial/transform.hpp>
#include <dbm/spatial/types.hpp>

namespace dbm {

/// Joints with degrees of freedom. URDF fixed joints do not appear: their child links are
/// merged into the parent body (and keep a frame). Continuous joints are Revolute joints with
/// infinite position limits and one configuration coordinate (the angle).
enum class JointType { Free, Revolute, Prismatic };

/// Mass properties of a rigid body, in the frame of the joint that carries it.
struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  /// Rotational inertia about the centre of mass, axes of the joint frame.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();

  /// Merges another body given in the same frame (the sum of both sets of masses).
  BodyInertia merged(const BodyInertia& other) const;
  /// The same body seen from a frame in which this one sits at `placement`.
  BodyInertia transformed(const Transform& placement) const;
};

enum class FrameKind { Link, FixedJoint, User };

/// A named frame rigidly attached to a joint (its body).
struct Frame {
  std::string name;
  int joint = 0;        ///< index of the supporting joint (0 = the world)
  Transform placement;  ///< placement in the joint frame
  FrameKind kind = FrameKind::Link;
};

/// Limits of a 1-DoF joint, as in URDF (infinite when the URDF gives none).
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

/// Options for building a model from URDF.
struct UrdfOptions {
  bool floating_base = true;  ///< put a 6-DoF free joint ("root_joint") above the root link
};

/// Thread safety: read-only once built, so any number of threads may share one Model, each with
/// its own Data; addFrame must not run while another thread uses the model.
class Model {
 public:
  // ---- construction -------------------------------------------------------------------
  /// Parses a URDF file. Throws std::invalid_argument naming the file and the bad link/joint.
  static Model fromUrdf(const std::string& path, const UrdfOptions& options = {});
  /// Parses URDF text (`source` is only used in error messages).
  static Model fromUrdfString(const std::string& xml, const UrdfOptions& options = {},
                              const std::string& source = "<string>");
  /// The built-in 33-DoF humanoid (floating base), see humanoidUrdfPath().
  static Model humanoid();

  /// Adds a frame attached to the body of `parent_frame`, at `placement` relative to it.
  /// Setup-time only; existing Data stay valid (frames live only in the model). Returns its index.
  int addFrame(const std::string& name, const std::string& parent_frame, const Transform& placement);

  // ---- sizes and lookup ----------------------------------------------------------------
  int nq = 0;       ///< configuration size (position + quaternion xyzw + joint angles)
  int nv = 0;       ///< velocity size
  int njoints = 1;  ///< joints including the world (index 0)
  bool floating_base = false;
  bool finalized = true;  ///< false between addJoint/appendBodyInertia and finalize()
  std::string name;

  int jointId(const std::string& joint_name) const;  ///< throws on unknown names
  int frameId(const std::string& frame_name) const;  ///< throws on unknown names
  bool hasFrame(const std::string& frame_name) const;
  int jointQIndex(const std::string& joint_name) const { return idx_q[jointId(joint_name)]; }
  int jointVIndex(const std::string& joint_name) const { return idx_v[jointId(joint_name)]; }
  std::vector<std::string> frameNames() const;
  /// Names of the joints with degrees of freedom, in q/v order (the free joint first).
  std::vector<std::string> jointNames() const { return {joint_names.begin() + 1, joint_names.end()}; }
  const ContactSite& contactSite(const std::string& site_name) const;  ///< throws on unknown names

  // ---- the tree (index 0 is the world; parents[i] < i) ---------------------------------
  std::vector<std::string> joint_names;
  std::vector<JointType> joint_types;
  std::vector<int> parents;
  std::vector<Transform> joint_placements;  ///< joint frame in the parent joint frame at q = 0
  std::vector<Eigen::Vector3d> joint_axes;  ///< unit axis in the joint frame (Revolute/Prismatic)
  std::vector<int> idx_q, idx_v, nq_joint, nv_joint;
  std::vector<BodyInertia> inertias;  ///< body carried by each joint (fixed children merged)
  std::vector<std::vector<int>> children;
  std::vector<JointLimits> joint_limits;
  /// Set by finalize() for speed: which coordinate axis a joint turns/slides about (0, 1, 2, or
  /// -1 for a general axis) and whether its placement has no rotation.
  std::vector<int> axis_index;
  std::vector<char> placement_without_rotation;

  // ---- limits (sized nq for positions, nv for velocity/effort; infinite when unbounded) --
  Eigen::VectorXd lower_position_limit, upper_position_limit, velocity_limit, effort_limit;

  std::vector<Frame> frames;
  std::vector<ContactSite> contact_sites;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  double total_mass = 0.0;  ///< bodies of joints 1..njoints-1 (anything welded to the world excluded)

  // ---- programmatic building -------------------------------------------------------------
  /// Appends a joint under `parent` (< njoints); returns its index. Call finalize() afterwards.
  int addJoint(int parent, JointType type, const std::string& joint_name, const Transform& placement,
               const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(), const JointLimits& limits = {});
  /// Adds mass to the body of `joint`, given in its joint frame.
  void appendBodyInertia(int joint, const BodyInertia& inertia);
  /// Computes sizes, limit vectors, total mass and derived tables; must run before creating Data.
  void finalize();

  Model();
};

}  // namespace dbm
