#pragma once
// Shared setup of the controller tests: the humanoid standing on flat ground, its contacts
// (soles as surfaces, hands as points on a wall in front), random states near that stance and
// the benchmark's six-level task list.
#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>
#include <dbm/geometry.hpp>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "dynamics_test_helpers.hpp"

namespace dbm::test {

/// Knees and elbows bent (away from the straight-limb singularities), soles flat on z = 0.
inline Eigen::VectorXd standingConfiguration(const Model& model) {
  Eigen::VectorXd q = neutralConfiguration(model);
  for (const std::string side : {"left", "right"}) {
    q[model.jointQIndex(side + "_hip_pitch")] = -0.3;
    q[model.jointQIndex(side + "_knee")] = 0.6;
    q[model.jointQIndex(side + "_ankle_pitch")] = -0.3;
    q[model.jointQIndex(side + "_shoulder_pitch")] = -0.4;
    q[model.jointQIndex(side + "_elbow")] = -0.8;
  }
  Data data(model);
  forwardKinematics(model, data, q);
  q[2] = -getFramePlacement(model, data, model.frameId("left_sole")).translation.z();
  return q;
}

/// A wall in front of the robot: the contact frame's z axis (the surface normal, pointing from
/// the wall into the robot) is -x.
inline Eigen::Matrix3d wallRotation() {
  Eigen::Matrix3d R;
  R << 0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0;
  return R;
}

inline const char* const kContactFrames[] = {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"};

/// The first `count` contacts of: both soles (surfaces from the model's sites), then both hands
/// (points on the wall).
inline void addStandardContacts(control::WholeBodyController& ctrl, int count, int faces = 8, double handMu = 0.8) {
  const Model& model = ctrl.model();
  const FrictionCone feet = FrictionCone::typeA(0.8, faces), hands = FrictionCone::typeA(handMu, faces);
  for (int i = 0; i < count; ++i) {
    const std::string frame = kContactFrames[i];
    if (i < 2)
      ctrl.addContact(frame, Contact::fromSite(model.contactSite(frame), feet));
    else
      ctrl.addContact(frame, Contact::point(hands), wallRotation());
  }
}

/// The benchmark levels: torque limits, stability, CoM, one hand (linear), trunk, posture.
inline std::vector<control::Level> benchmarkTasks(const Model& model) {
  control::ComTask com;
  com.kp = 40.0;
  com.kd = 12.0;
  Data data(model);
  const Eigen::VectorXd q = standingConfiguration(model);
  com.target = computeCenterOfMass(model, data, q);
  control::FrameTask hand;
  hand.frame = "left_hand_contact";
  hand.mask = control::FrameMask::Linear;
  hand.acceleration = Eigen::Vector3d(0.0, 0.0, 0.5);
  control::OrientationTask trunk;
  trunk.frame = "pelvis";
  trunk.kp = 100.0;
  trunk.kd = 20.0;
  control::PostureTask posture;
  posture.target = q;
  posture.kp = 50.0;
  posture.kd = 14.0;
  return {control::TorqueLimits{}, control::ContactStability{}, com, hand, trunk, posture};
}

/// A state near standing: joints moved by up to `spread` rad, a random velocity of that scale.
inline void randomStandingState(const Model& model, std::mt19937& rng, double spread, Eigen::VectorXd& q,
                                Eigen::VectorXd& v) {
  std::uniform_real_distribution<double> u(-spread, spread);
  q = standingConfiguration(model);
  for (int i = 7; i < model.nq; ++i)
    q[i] = std::min(std::max(q[i] + u(rng), model.lower_position_limit[i]), model.upper_position_limit[i]);
  v.setZero(model.nv);
  for (int i = 0; i < model.nv; ++i) v[i] = u(rng);
}

}  // namespace dbm::test
