#pragma once
// The standing humanoid of the controller's examples and benchmarks (dynbal.standing builds the
// same scene in Python): a slightly crouched pose on flat ground, both 5-sided soles and up to
// two point hands in contact, the six-level task list (torque limits, contact stability, CoM,
// one hand, trunk, posture), a lateral CoM sway, and the integrator of the closed loop.
// Header-only, on dbm's public API alone: an installed dbm is all it needs.
#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>
#include <dbm/geometry.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace standing {

inline const std::string kFeet[2] = {"left_sole", "right_sole"};
inline const std::string kHands[2] = {"left_hand_contact", "right_hand_contact"};
constexpr double kFootMu = 0.8;  // soles on the floor
constexpr double kHandMu = 0.5;  // hands on their supports
constexpr double kPi = 3.14159265358979323846;

struct Scene {
  int faces = 8;                    ///< sides of every friction pyramid
  int feet = 2;                     ///< 2: both soles; 1: the left sole alone, the legs leaning so the CoM is above it
  int hands = 2;                    ///< point hands on a horizontal support (a table, normal +z), left first
  bool right_hand_on_wall = false;  ///< the right hand on a wall on its right instead (normal +y)
  int levels = 6;                   ///< the first `levels` of: torque limits, stability, CoM, left hand, trunk, posture
};

/// Knees bent by 0.6 rad (hips and ankles by -0.3, soles flat), arms forward (shoulders -0.4 rad,
/// elbows -0.8: the hands 0.43 m ahead, 0.97 m high, away from a straight arm's singularity); for
/// a one-foot scene, both legs also lean by 0.115 rad of hip and ankle roll, which puts the CoM
/// above the left sole. The base height puts the left sole on the floor z = 0.
inline Eigen::VectorXd configuration(const dbm::Model& model, const Scene& scene = {}) {
  Eigen::VectorXd q = dbm::neutralConfiguration(model);
  const double lean = scene.feet == 1 ? -0.115 : 0.0;
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    q[model.jointQIndex(s + "_hip_pitch")] = -0.3;
    q[model.jointQIndex(s + "_knee")] = 0.6;
    q[model.jointQIndex(s + "_ankle_pitch")] = -0.3;
    q[model.jointQIndex(s + "_hip_roll")] = lean;
    q[model.jointQIndex(s + "_ankle_roll")] = -lean;
    q[model.jointQIndex(s + "_shoulder_pitch")] = -0.4;
    q[model.jointQIndex(s + "_elbow")] = -0.8;
  }
  dbm::Data data(model);
  dbm::forwardKinematics(model, data, q);
  q[2] -= dbm::getFramePlacement(model, data, model.frameId(kFeet[0])).translation.z();
  return q;
}

/// The world rotation whose z axis (a wall's normal, pointing at the robot) is +y.
inline Eigen::Matrix3d rightWall() {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return R;
}

/// The controller of the scene, every target taken from the pose q.
inline dbm::control::WholeBodyController controller(const dbm::Model& model, const Eigen::VectorXd& q,
                                                    const Scene& scene = {},
                                                    const dbm::control::ControllerSettings& settings = {}) {
  namespace ctl = dbm::control;
  ctl::WholeBodyController ctrl(model, settings);
  const dbm::FrictionCone foot_cone = dbm::FrictionCone::typeA(kFootMu, scene.faces);
  for (int i = 0; i < scene.feet; ++i)
    ctrl.addContact(kFeet[i], dbm::Contact::fromSite(model.contactSite(kFeet[i]), foot_cone));
  const dbm::Contact hand = dbm::Contact::point(dbm::FrictionCone::typeA(kHandMu, scene.faces));
  for (int i = 0; i < scene.hands; ++i)
    if (!(scene.right_hand_on_wall && i == 1)) ctrl.addContact(kHands[i], hand, Eigen::Matrix3d::Identity());
  if (scene.right_hand_on_wall) ctrl.addContact(kHands[1], hand, rightWall());

  dbm::Data data(model);
  dbm::forwardKinematics(model, data, q);
  ctl::ComTask com;
  com.target = dbm::computeCenterOfMass(model, data, q);
  com.kp = 100.0;
  com.kd = 20.0;
  ctl::FrameTask left_hand;
  left_hand.frame = kHands[0];
  left_hand.target = dbm::getFramePlacement(model, data, model.frameId(kHands[0]));
  left_hand.kp = 100.0;
  left_hand.kd = 20.0;
  ctl::OrientationTask trunk;
  trunk.frame = "pelvis";
  trunk.target = dbm::getFramePlacement(model, data, model.frameId("pelvis")).rotation;
  trunk.kp = 100.0;
  trunk.kd = 20.0;
  ctl::PostureTask posture;
  posture.target = q;
  posture.kp = 50.0;
  posture.kd = 14.0;
  std::vector<ctl::Level> levels = {ctl::Task(ctl::TorqueLimits{}),
                                    ctl::Task(ctl::ContactStability{}),
                                    ctl::Task(com),
                                    ctl::Level{ctl::Task(left_hand)},
                                    ctl::Task(trunk),
                                    ctl::Task(posture)};
  levels.resize(static_cast<std::size_t>(std::clamp(scene.levels, 1, 6)));
  ctrl.setTasks(levels);
  return ctrl;
}

/// A lateral CoM sway: c(t) = center + amplitude (1 - cos(2 pi frequency t)) e_y, a sinusoid
/// about center + amplitude e_y that starts at rest at center (metres, Hz).
struct ComSway {
  Eigen::Vector3d center;
  double amplitude = 0.03;
  double frequency = 0.5;

  /// The CoM task's target, velocity and feed-forward acceleration at time t.
  void apply(double t, dbm::control::ComTask& task) const {
    const double w = 2.0 * kPi * frequency, s = std::sin(w * t), c = std::cos(w * t);
    task.target = center + Eigen::Vector3d(0.0, amplitude * (1.0 - c), 0.0);
    task.velocity = Eigen::Vector3d(0.0, amplitude * w * s, 0.0);
    task.acceleration = Eigen::Vector3d(0.0, amplitude * w * w * c, 0.0);
  }
};

/// The closed loop's integrator (semi-implicit Euler): v += dt qdd, then q = q ⊕ dt v. It holds
/// the contacts because the controller makes their accelerations zero. Its buffers keep a step
/// free of heap allocation.
class Integrator {
 public:
  Integrator(const dbm::Model& model, double dt) : model_(&model), dt_(dt), step_(model.nv), next_(model.nq) {}
  void step(const Eigen::VectorXd& qdd, Eigen::VectorXd& q, Eigen::VectorXd& v) {
    v += dt_ * qdd;
    step_ = dt_ * v;
    dbm::integrate(*model_, q, step_, next_);
    q.swap(next_);
  }

 private:
  const dbm::Model* model_;
  double dt_;
  Eigen::VectorXd step_, next_;
};

/// How far F_ext is outside the composite DBM: max(0, -min(Zbar F), max |Ebar F|), in newtons
/// (the rows are unit). Z and E are workspaces; a check, not meant for the timed loop.
inline double dbmViolation(const dbm::Stance& stance, const Eigen::VectorXd& wrenches, Eigen::MatrixXd& Z,
                           Eigen::MatrixXd& E) {
  stance.compositeMatrix(Z, E);
  double worst = 0.0;
  if (Z.rows() > 0) worst = std::max(worst, -(Z * wrenches).minCoeff());
  if (E.rows() > 0) worst = std::max(worst, (E * wrenches).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace standing
