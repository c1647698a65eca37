// Model bookkeeping: building the tree joint by joint, lookups by name, derived sizes.
#include <dbm/dynamics/model.hpp>

#include <cmath>

#include "../common/validate.hpp"

namespace dbm {

using detail::fail;
using detail::show;

BodyInertia BodyInertia::merged(const BodyInertia& other) const {
  const double m = mass + other.mass;
  if (m <= 0.0) return BodyInertia{};
  BodyInertia out;
  out.mass = m;
  out.com = (mass * com + other.mass * other.com) / m;
  // Parallel-axis theorem: move both inertias to the common centre of mass.
  const Eigen::Vector3d d1 = com - out.com, d2 = other.com - out.com;
  out.inertia = inertia + other.inertia - mass * spatial::skewSquared(d1) - other.mass * spatial::skewSquared(d2);
  return out;
}

BodyInertia BodyInertia::transformed(const Transform& placement) const {
  BodyInertia out;
  out.mass = mass;
  out.com = placement.act(com);
  out.inertia = placement.rotation * inertia * placement.rotation.transpose();
  return out;
}

Model::Model() {
  joint_names = {"universe"};
  joint_types = {JointType::Revolute};  // placeholder: the world has no degrees of freedom
  parents = {-1};
  joint_placements = {Transform()};
  joint_axes = {Eigen::Vector3d::Zero()};
  idx_q = {0};
  idx_v = {0};
  nq_joint = {0};
  nv_joint = {0};
  inertias = {BodyInertia{}};
  children = {{}};
  joint_limits = {JointLimits{}};
}

int Model::addJoint(int parent, JointType type, const std::string& joint_name, const Transform& placement,
                    const Eigen::Vector3d& axis, const JointLimits& limits) {
  if (parent < 0 || parent >= njoints) fail("parent joint index " + show(parent) + " is out of range");
  for (const auto& existing : joint_names)
    if (existing == joint_name) fail("joint name '" + joint_name + "' is used twice");
  if (type == JointType::Free && parent != 0) fail("free joint '" + joint_name + "' must hang from the world");
  Eigen::Vector3d unit_axis = Eigen::Vector3d::Zero();
  if (type != JointType::Free) {
    const double norm = axis.norm();
    if (!std::isfinite(norm) || norm < 1e-12) fail("joint '" + joint_name + "' has a zero or non-finite axis");
    unit_axis = axis / norm;
  }
  if (std::isnan(limits.lower) || std::isnan(limits.upper) || limits.lower > limits.upper)
    fail("joint '" + joint_name + "' has lower limit " + show(limits.lower) + " above upper limit " +
         show(limits.upper));
  joint_names.push_back(joint_name);
  joint_types.push_back(type);
  parents.push_back(parent);
  joint_placements.push_back(placement);
  joint_axes.push_back(unit_axis);
  nq_joint.push_back(type == JointType::Free ? 7 : 1);
  nv_joint.push_back(type == JointType::Free ? 6 : 1);
  idx_q.push_back(0);
  idx_v.push_back(0);
  inertias.push_back(BodyInertia{});
  children.push_back({});
  children[parent].push_back(njoints);
  joint_limits.push_back(limits);
  finalized = false;
  return njoints++;
}

void Model::appendBodyInertia(int joint, const BodyInertia& inertia) {
  if (joint < 0 || joint >= njoints) fail("joint index " + show(joint) + " is out of range");
  if (!(inertia.mass >= 0.0) || !std::isfinite(inertia.mass))
    fail("body mass must be finite and >= 0, got " + show(inertia.mass));
  detail::requireFinite(inertia.com, "body centre of mass");
  detail::requireFinite(inertia.inertia, "body inertia");
  inertias[joint] = inertias[joint].merged(inertia);
  finalized = false;
}

void Model::finalize() {
  finalized = true;
  nq = nv = 0;
  floating_base = false;
  for (int i = 1; i < njoints; ++i) {
    idx_q[i] = nq;
    idx_v[i] = nv;
    nq += nq_joint[i];
    nv += nv_joint[i];
    if (joint_types[i] == JointType::Free) floating_base = true;
  }
  const double inf = std::numeric_limits<double>::infinity();
  lower_position_limit = Eigen::VectorXd::Constant(nq, -inf);
  upper_position_limit = Eigen::VectorXd::Constant(nq, inf);
  velocity_limit = Eigen::VectorXd::Constant(nv, inf);
  effort_limit = Eigen::VectorXd::Constant(nv, inf);
  axis_index.assign(njoints, -1);
  placement_without_rotation.assign(njoints, 0);
  for (int i = 1; i < njoints; ++i) {
    for (int k = 0; k < 3; ++k)
      if (joint_axes[i] == Eigen::Vector3d::Unit(k)) axis_index[i] = k;
    placement_without_rotation[i] = joint_placements[i].rotation == Eigen::Matrix3d::Identity();
  }
  total_mass = 0.0;
  for (int i = 1; i < njoints; ++i) {
    total_mass += inertias[i].mass;
    if (joint_types[i] == JointType::Free) {
      lower_position_limit.segment<4>(idx_q[i] + 3).setConstant(-1.0);
      upper_position_limit.segment<4>(idx_q[i] + 3).setConstant(1.0);
      continue;
    }
    lower_position_limit[idx_q[i]] = joint_limits[i].lower;
    upper_position_limit[idx_q[i]] = joint_limits[i].upper;
    velocity_limit[idx_v[i]] = joint_limits[i].velocity;
    effort_limit[idx_v[i]] = joint_limits[i].effort;
  }
}

int Model::jointId(const std::string& joint_name) const {
  for (int i = 1; i < njoints; ++i)
    if (joint_names[i] == joint_name) return i;
  fail("unknown joint '" + joint_name + "'");
}

bool Model::hasFrame(const std::string& frame_name) const {
  for (const auto& f : frames)
    if (f.name == frame_name) return true;
  return false;
}

int Model::frameId(const std::string& frame_name) const {
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == frame_name) return static_cast<int>(i);
  fail("unknown frame '" + frame_name + "'");
}

std::vector<std::string> Model::frameNames() const {
  std::vector<std::string> names;
  names.reserve(frames.size());
  for (const auto& f : frames) names.push_back(f.name);
  return names;
}

const ContactSite& Model::contactSite(const std::string& site_name) const {
  for (const auto& site : contact_sites)
    if (site.name == site_name) return site;
  fail("unknown contact site '" + site_name + "'");
}

int Model::addFrame(const std::string& frame_name, const std::string& parent_frame, const Transform& placement) {
  if (frame_name.empty()) fail("frame name must not be empty");
  if (hasFrame(frame_name)) fail("frame '" + frame_name + "' already exists");
  detail::requireFinite(placement.rotation, "placement rotation");
  detail::requireFinite(placement.translation, "placement translation");
  detail::requireRotation(placement.rotation, "placement rotation of frame '" + frame_name + "'");
  const Frame& parent = frames[frameId(parent_frame)];
  frames.push_back(Frame{frame_name, parent.joint, parent.placement * placement, FrameKind::User});
  return static_cast<int>(frames.size()) - 1;
}

}  // namespace dbm
