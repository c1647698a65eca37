// Model::fromUrdf: urdfdom parses the XML; we check what a dynamics model needs (masses,
// inertias, joint types) with messages naming the culprit, then walk the tree depth first,
// merging the links behind fixed joints into their parent body.
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include <dbm/dynamics/model.hpp>

#include "../common/validate.hpp"
#include "contact_sites.hpp"
#include "urdf_prescan.hpp"

namespace dbm {

using detail::fail;
using detail::show;

namespace {

// urdfdom reports why it rejects a file only through console_bridge; collect those messages so
// they end up in our exception instead of on stderr.
class CollectErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr parseWithMessages(const std::string& xml, const std::string& source) {
  static std::mutex console_mutex;  // console_bridge's handler is process-global
  std::lock_guard<std::mutex> lock(console_mutex);
  CollectErrors collector;
  console_bridge::useOutputHandler(&collector);
  urdf::ModelInterfaceSharedPtr parsed;
  std::string exception_text;
  try {
    parsed = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!parsed) {
    std::string why = collector.messages;
    if (!exception_text.empty()) why += (why.empty() ? "" : "; ") + exception_text;
    if (why.empty()) why = "urdfdom rejected it without a message";
    fail("invalid URDF " + source + ": " + why);
  }
  return parsed;
}

Transform toTransform(const urdf::Pose& pose) {
  Eigen::Quaterniond quaternion(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return Transform(quaternion.normalized().toRotationMatrix(),
                   Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
}

// The link's mass properties in the link frame, after checking they are physically possible.
BodyInertia linkInertia(const urdf::Link& link, const std::string& source) {
  BodyInertia body;
  if (!link.inertial) return body;  // no <inertial>: a massless link (a frame)
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "invalid URDF " + source + ": link '" + link.name + "'";
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!std::isfinite(in.mass)) fail(where + " has a non-finite mass " + show(in.mass));
  for (int k = 0; k < 9; ++k)
    if (!std::isfinite(inertia(k))) fail(where + " has a non-finite inertia entry " + show(inertia(k)));
  const bool zero_inertia = inertia.isZero(0.0);
  // Real robot files write massless frames as mass 0 with a zero tensor: accept exactly that.
  if (in.mass < 0.0 || (in.mass == 0.0 && !zero_inertia))
    fail(where + " has non-positive mass " + show(in.mass) + " (only an all-zero <inertial> may have mass 0)");
  // Principal moments must be >= 0 and obey the triangle inequality; zero moments are allowed
  // because point masses are common in real URDFs (iCub).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d moments = solver.eigenvalues();
  // Relative tolerance for rounding in the file, plus an absolute floor for the ~1e-20 noise of zero tensors.
  const double tolerance = 1e-9 * moments.cwiseAbs().maxCoeff() + 1e-12;
  if (moments.minCoeff() < -tolerance)
    fail(where + " has an inertia that is not positive definite (principal moments " + show(moments.transpose()) + ")");
  if (moments[0] + moments[1] < moments[2] - tolerance)
    fail(where + " has principal moments " + show(moments.transpose()) + " that violate the triangle inequality");
  const Transform inertial_frame = toTransform(in.origin);
  body.mass = in.mass;
  body.com = inertial_frame.translation;
  body.inertia = inertial_frame.rotation * inertia * inertial_frame.rotation.transpose();
  return body;
}

class TreeBuilder {
 public:
  TreeBuilder(Model& model, const std::string& source) : model_(model), source_(source) {}

  void addFrame(const std::string& name, int joint, const Transform& placement, FrameKind kind) {
    if (model_.hasFrame(name)) return;  // a fixed joint named like a link keeps only the link frame
    model_.frames.push_back(Frame{name, joint, placement, kind});
  }

  // Adds everything below `link`, whose frame sits at `in_joint` in the frame of `joint`.
  void visit(const urdf::Link& link, int joint, const Transform& in_joint) {
    for (const auto& child_joint : link.child_joints) {
      const urdf::Joint& uj = *child_joint;
      urdf::LinkConstSharedPtr child_link;
      for (const auto& candidate : link.child_links)
        if (candidate->name == uj.child_link_name) child_link = candidate;
      if (!child_link)
        fail("invalid URDF " + source_ + ": joint '" + uj.name + "' has a missing child link '" + uj.child_link_name +
             "'");
      const Transform at = in_joint * toTransform(uj.parent_to_joint_origin_transform);
      const BodyInertia body = linkInertia(*child_link, source_);
      if (uj.type == urdf::Joint::FIXED) {
        addFrame(uj.name, joint, at, FrameKind::FixedJoint);
        addFrame(child_link->name, joint, at, FrameKind::Link);
        model_.appendBodyInertia(joint, body.transformed(at));
        visit(*child_link, joint, at);
        continue;
      }
      JointType type = JointType::Revolute;
      JointLimits limits;
      switch (uj.type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS: type = JointType::Revolute; break;
        case urdf::Joint::PRISMATIC: type = JointType::Prismatic; break;
        case urdf::Joint::FLOATING:
          fail("invalid URDF " + source_ + ": joint '" + uj.name + "' is floating; use floating_base instead");
        case urdf::Joint::PLANAR:
          fail("invalid URDF " + source_ + ": joint '" + uj.name + "' is planar, which dbm does not support");
        default: fail("invalid URDF " + source_ + ": joint '" + uj.name + "' has an unknown type");
      }
      if (uj.limits) {
        if (uj.type != urdf::Joint::CONTINUOUS) {
          limits.lower = uj.limits->lower;
          limits.upper = uj.limits->upper;
        }
        limits.velocity = uj.limits->velocity;
        limits.effort = uj.limits->effort;
      }
      const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (!(axis.norm() > 1e-12)) fail("invalid URDF " + source_ + ": joint '" + uj.name + "' has a zero axis");
      int new_joint = 0;
      try {
        new_joint = model_.addJoint(joint, type, uj.name, at, axis, limits);
      } catch (const std::invalid_argument& e) {
        fail("invalid URDF " + source_ + ": " + e.what());
      }
      addFrame(child_link->name, new_joint, Transform(), FrameKind::Link);
      model_.appendBodyInertia(new_joint, body);
      visit(*child_link, new_joint, Transform());
    }
  }

 private:
  Model& model_;
  std::string source_;
};

}  // namespace

Model Model::fromUrdfString(const std::string& xml, const UrdfOptions& options, const std::string& source) {
  detail::prescanUrdf(xml, source);
  const urdf::ModelInterfaceSharedPtr parsed = parseWithMessages(xml, source);
  const urdf::LinkConstSharedPtr root = parsed->getRoot();
  if (!root) fail("invalid URDF " + source + ": no root link");
  // Every link must be reachable from the root: anything else means a loop or a second tree.
  for (const auto& entry : parsed->links_)
    if (entry.second != root && !entry.second->getParent())
      fail("invalid URDF " + source + ": link '" + entry.first + "' is not connected to root link '" + root->name +
           "'");

  Model model;
  model.name = parsed->getName();
  TreeBuilder builder(model, source);
  const BodyInertia root_body = linkInertia(*root, source);
  int root_joint = 0;
  if (options.floating_base) root_joint = model.addJoint(0, JointType::Free, "root_joint", Transform());
  builder.addFrame(root->name, root_joint, Transform(), FrameKind::Link);
  model.appendBodyInertia(root_joint, root_body);
  builder.visit(*root, root_joint, Transform());

  model.contact_sites = detail::parseContactSites(xml, source);
  for (const auto& site : model.contact_sites)
    if (!model.hasFrame(site.frame))
      fail("invalid URDF " + source + ": contact site '" + site.name + "' refers to unknown frame '" + site.frame +
           "'");
  model.finalize();
  return model;
}

Model Model::fromUrdf(const std::string& path, const UrdfOptions& options) {
  std::ifstream file(path);
  if (!file) fail("cannot open URDF file '" + path + "'");
  std::stringstream text;
  text << file.rdbuf();
  return fromUrdfString(text.str(), options, "'" + path + "'");
}

}  // namespace dbm
