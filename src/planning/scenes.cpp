#include <dbm/planning/scenes.hpp>

#include <dbm/dynamics/configuration.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "../common/validate.hpp"

namespace dbm::planning {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d rotationY(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

Eigen::MatrixXd rectangle(double x0, double x1, double y0, double y1) {
  Eigen::MatrixXd v(4, 2);
  v << x0, y0, x1, y0, x1, y1, x0, y1;
  return v;
}

// The site's own contact with the paper's 4-faced pyramid (eq. 6, type A).
Contact siteContact(const Model& model, const std::string& site, double mu) {
  return Contact::fromSite(model.contactSite(site), FrictionCone::typeA(mu, 4));
}

void setJoint(const Model& model, Eigen::VectorXd& q, const std::string& joint, double value) {
  q[model.jointQIndex(joint)] = value;
}

// A crouch facing +x: knees bent, hips flexed, trunk pitched forward, arms reaching forward,
// ankles extended so that the soles lie on a plane pitched by `soleAngle` about y.
Eigen::VectorXd crouch(const Model& model, double knee, double hip, double pitch, double shoulder, double elbow,
                       double soleAngle) {
  Eigen::VectorXd q = neutralConfiguration(model);
  q.segment<4>(3) = Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())).coeffs();
  for (const std::string side : {"left", "right"}) {
    setJoint(model, q, side + "_hip_pitch", hip);
    setJoint(model, q, side + "_knee", knee);
    setJoint(model, q, side + "_ankle_pitch", soleAngle - hip - knee - pitch);
    setJoint(model, q, side + "_shoulder_pitch", shoulder);
    setJoint(model, q, side + "_elbow", elbow);
  }
  return q;
}

}  // namespace

ContactPlan Scene::plan(const Model& model) const {
  if (!phases.empty()) return planPhases(model, world, start, phases, options);
  return planContacts(model, world, start, cycle, stride, steps, options);
}

Scene slopeScene(const Model& model, double patch_mu) {
  if (!std::isfinite(patch_mu) || !(patch_mu > 0.0))
    dbm::detail::fail("patch_mu must be finite and > 0, got " + dbm::detail::show(patch_mu));
  const double mu = 0.8, hy = 0.17, fy = 0.13;
  Scene scene;
  scene.name = "slope";
  scene.description = "section 5.2: walking sideways on a 45-degree slope, hands on a ledge with a mu = " +
                      dbm::detail::show(patch_mu) + " patch";
  const Eigen::Matrix3d slope = rotationY(kPi / 4);  // z axis (1, 0, 1)/sqrt 2: descending along +x
  scene.world.addSurface("slope", rectangle(-1.0, 1.0, -3.0, 3.0), slope, Eigen::Vector3d::Zero(), mu);
  scene.world.addSurface("ledge", rectangle(0.45, 0.80, -3.0, 3.0), Eigen::Matrix3d::Identity(),
                         Eigen::Vector3d(0.0, 0.0, 0.65), mu);
  scene.world.addSurface("patch", rectangle(0.45, 0.80, -0.35, -0.25), Eigen::Matrix3d::Identity(),
                         Eigen::Vector3d(0.0, 0.0, 0.65), patch_mu);
  scene.start = {ContactTarget("left_sole", siteContact(model, "left_sole", mu), slope, Eigen::Vector3d(0.0, fy, 0.0)),
                 ContactTarget("right_sole", siteContact(model, "right_sole", mu), slope,
                               Eigen::Vector3d(0.0, -fy, 0.0)),
                 ContactTarget("left_hand_contact", siteContact(model, "left_hand_contact", mu),
                               Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.63, hy, 0.65)),
                 ContactTarget("right_hand_contact", siteContact(model, "right_hand_contact", mu),
                               Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.63, -hy, 0.65))};
  scene.cycle = {"right_hand_contact", "left_hand_contact", "right_sole", "left_sole"};
  scene.stride = 0.15;
  scene.steps = 14;
  scene.options.direction = Eigen::Vector3d(0.0, -1.0, 0.0);
  scene.options.reference = crouch(model, 1.2, -1.1, 0.5, -0.9, -0.3, kPi / 4);
  // The CoM leans 8 cm towards the ledge and 4 cm towards the direction of travel.
  scene.options.com_lean = Eigen::Vector2d(0.08, 0.04);
  return scene;
}

Scene rampScene(const Model& model) {
  Scene scene;
  scene.name = "ramp";
  scene.description = "section 5.1: climbing a 45-degree ramp with the help of handlebars";
  const double mu = 0.8, rampFoot = 0.3, height = 0.3;
  const Eigen::Matrix3d flat = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d ramp = rotationY(-kPi / 4);  // z axis (-1, 0, 1)/sqrt 2: rising along +x
  const Eigen::Matrix3d bar = rotationY(kPi / 2);    // z axis +x: the bar pushes the fingers forward
  scene.world.addSurface("ground", rectangle(-1.0, rampFoot, -1.0, 1.0), flat, Eigen::Vector3d::Zero(), mu);
  scene.world.addSurface("ramp", rectangle(0.0, height * std::sqrt(2.0), -1.0, 1.0), ramp,
                         Eigen::Vector3d(rampFoot, 0.0, 0.0), mu);
  scene.world.addSurface("top", rectangle(rampFoot + height, 1.5, -1.0, 1.0), flat, Eigen::Vector3d(0.0, 0.0, height),
                         mu);
  // The bars' forward-facing side, 2 cm high, as a surface whose normal is +x (local x is -z).
  scene.world.addSurface("handlebars", rectangle(-0.02, 0.02, -0.4, 0.4), bar, Eigen::Vector3d(0.7, 0.0, 0.7), mu);

  const Contact leftSole = siteContact(model, "left_sole", mu), rightSole = siteContact(model, "right_sole", mu);
  const ContactTarget leftGround("left_sole", leftSole, flat, Eigen::Vector3d(0.0, 0.1, 0.0));
  const ContactTarget rightGround("right_sole", rightSole, flat, Eigen::Vector3d(0.0, -0.1, 0.0));
  // The left sole 0.15 m up the ramp, and the same placement loaded on its front edge only.
  const Eigen::Vector3d onRamp(rampFoot + 0.15 / std::sqrt(2.0), 0.1, 0.15 / std::sqrt(2.0));
  const ContactTarget leftRamp("left_sole", leftSole, ramp, onRamp);
  const ContactTarget leftEdge("left_sole", leftSole.partial({1, 2}), ramp, onRamp);
  const ContactTarget leftHand("left_hand_contact", siteContact(model, "left_hand_contact", mu), bar,
                               Eigen::Vector3d(0.7, 0.2, 0.7));
  const ContactTarget rightHand("right_hand_contact", siteContact(model, "right_hand_contact", mu), bar,
                                Eigen::Vector3d(0.7, -0.2, 0.7));
  const ContactTarget rightTop("right_sole", rightSole, flat, Eigen::Vector3d(0.75, -0.1, height));
  const ContactTarget leftTop("left_sole", leftSole, flat, Eigen::Vector3d(0.75, 0.1, height));

  scene.start = {leftGround, rightGround};
  scene.phases = {{"the left foot lifted: single support on the right foot", {rightGround}},
                  {"left foot on the ramp", {leftRamp, rightGround}},
                  {"left hand on the handlebars (a point contact)", {leftRamp, rightGround, leftHand}},
                  {"right hand on the handlebars (a point contact)", {leftRamp, rightGround, leftHand, rightHand}},
                  {"the right foot lifted: the left foot and the hands hold the robot",
                   {leftRamp, leftHand, rightHand}},
                  {"right foot on top, the left foot reduced to its front-edge line contact",
                   {leftEdge, rightTop, leftHand, rightHand}},
                  {"the left foot lifted: the right foot and the hands hold the robot",
                   {rightTop, leftHand, rightHand}},
                  {"left foot on top", {leftTop, rightTop, leftHand, rightHand}}};
  scene.options.reference = crouch(model, 0.3, -0.15, 0.0, 0.0, -0.3, 0.0);
  return scene;
}

}  // namespace dbm::planning
