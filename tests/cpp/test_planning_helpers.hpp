#pragma once
// Shared helpers of the planning tests: the humanoid, its contact sites as targets, and a
// standing posture's own contact placements (so that a solution is known to exist).
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/planning.hpp>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "dynamics_test_helpers.hpp"

namespace dbm::test {

inline Eigen::Matrix3d rotationAbout(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// The site's own contact (its polygon) with a 4-faced type-A pyramid of coefficient mu.
inline Contact siteContact(const Model& model, const std::string& site, double mu) {
  return Contact::fromSite(model.contactSite(site), FrictionCone::typeA(mu, 4));
}

/// A target on the site placed where the site's frame is at configuration q.
inline planning::ContactTarget targetAt(const Model& model, const Eigen::VectorXd& q, const std::string& site,
                                        double mu) {
  Data data(model);
  forwardKinematics(model, data, q);
  const Transform placement = getFramePlacement(model, data, model.frameId(model.contactSite(site).frame));
  return planning::ContactTarget(site, siteContact(model, site, mu), placement.rotation, placement.translation);
}

/// A crouched standing posture: knees bent, arms slightly forward; base at the origin.
inline Eigen::VectorXd crouchedPosture(const Model& model, double knee = 0.5) {
  Eigen::VectorXd q = neutralConfiguration(model);
  auto set = [&](const std::string& joint, double value) { q[model.jointQIndex(joint)] = value; };
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    set(s + "_hip_pitch", -0.5 * knee);
    set(s + "_knee", knee);
    set(s + "_ankle_pitch", -0.5 * knee);
    set(s + "_elbow", -0.3);
  }
  return q;
}

}  // namespace dbm::test

namespace dbm::test {

/// A random standing posture whose feet and CoM make a balanced stance: base near the origin
/// with a random heading and a small tilt, legs and arms at random angles around standing, kept
/// only when checkMotion finds both feet (mu, 4-faced pyramids) able to hold it at its own CoM
/// with a margin of at least 5 N. Its footprints are then reachable and balanceable.
inline Eigen::VectorXd randomStandingPosture(const Model& model, std::mt19937& rng, double mu = 0.8) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Data data(model);
  for (;;) {
    Eigen::VectorXd q = neutralConfiguration(model);
    const Eigen::Matrix3d R = rotationAbout(Eigen::Vector3d::UnitZ(), 3.14159 * u(rng)) *
                              rotationAbout(Eigen::Vector3d(u(rng), u(rng), 0.0), 0.15 * u(rng));
    q.segment<4>(3) = Eigen::Quaterniond(R).coeffs();
    auto set = [&](const std::string& joint, double mid, double half) {
      const int i = model.jointQIndex(joint);
      q[i] = std::min(std::max(mid + half * u(rng), model.lower_position_limit(i)), model.upper_position_limit(i));
    };
    for (const char* side : {"left", "right"}) {
      const std::string s(side);
      set(s + "_hip_yaw", 0.0, 0.3);
      set(s + "_hip_roll", 0.0, 0.2);
      set(s + "_hip_pitch", -0.4, 0.5);
      set(s + "_knee", 0.6, 0.6);
      set(s + "_ankle_pitch", 0.0, 0.4);
      set(s + "_ankle_roll", 0.0, 0.2);
      set(s + "_shoulder_pitch", -0.5, 1.0);
      set(s + "_shoulder_roll", s == "left" ? 0.3 : -0.3, 0.3);
      set(s + "_elbow", -0.8, 0.8);
    }
    forwardKinematics(model, data, q);
    Stance stance;
    for (const char* site : {"left_sole", "right_sole"}) {
      const Transform p = getFramePlacement(model, data, model.frameId(site));
      stance.add(site, siteContact(model, site, mu), p.rotation, p.translation);
    }
    MotionDemand demand;
    demand.mass = model.total_mass;
    demand.com = computeCenterOfMass(model, data, q);
    const MotionCheck check = checkMotion(stance, demand);
    if (check.feasible && check.margin >= 5.0) return q;
  }
}

}  // namespace dbm::test
