// Closed loop: the humanoid standing on flat ground, simulated by a simple integrator of the
// controller's own accelerations (qdd -> v -> q, contacts held), tracks a CoM sinusoid with
// every contact force inside its DBM at every tick; with one hand on a wall, too. Its timing is
// benchmarks/bench_control.cpp's (BM_ControlTick), not a test's.
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "control_test_helpers.hpp"

using namespace dbm;
using dbm::control::WholeBodyController;

namespace {

struct LoopReport {
  double worstDbm = 0.0;           // most negative Zbar F (composite DBM), 0 if none
  double worstComError = 0.0;      // largest |c - c_ref| (m)
  double worstContactDrift = 0.0;  // how far a contact point moved (m)
};

// Runs `ticks` ticks at 1 kHz of a lateral CoM sinusoid (2 cm amplitude, 0.5 Hz, starting at rest:
// y = A (1 - cos wt)) from the standing CoM. The CoM task gets the reference's acceleration as
// feed-forward and PD on its position and velocity.
LoopReport runLoop(WholeBodyController& ctrl, int ticks) {
  const Model& model = ctrl.model();
  const double dt = 1e-3, amplitude = 0.02, omega = 2 * M_PI * 0.5;
  Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  Data data(model);
  const Eigen::Vector3d c0 = computeCenterOfMass(model, data, q);
  forwardKinematics(model, data, q);
  std::vector<Eigen::Vector3d> contactStart;
  for (const auto& c : ctrl.layout())
    contactStart.push_back(getFramePlacement(model, data, model.frameId(c.name)).translation);
  auto& com = ctrl.task<control::ComTask>("com");
  // The hand holds where it starts (the benchmark's constant hand acceleration would stretch the
  // free arm into its singularity within the 2 s).
  auto& hand = ctrl.task<control::FrameTask>("left_hand_contact");
  hand.target = getFramePlacement(model, data, model.frameId("left_hand_contact"));
  hand.acceleration.setZero();
  hand.kp = 100.0;
  hand.kd = 20.0;
  LoopReport report;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    com.target = c0 + Eigen::Vector3d(0.0, amplitude * (1.0 - std::cos(omega * t)), 0.0);
    com.velocity = Eigen::Vector3d(0.0, amplitude * omega * std::sin(omega * t), 0.0);
    com.acceleration = Eigen::Vector3d(0.0, amplitude * omega * omega * std::cos(omega * t), 0.0);
    const control::ControlOutput& out = ctrl.compute(q, v);
    const CompositeMatrix zbar = ctrl.stance().compositeMatrix();
    if (zbar.Z.rows() > 0) report.worstDbm = std::min(report.worstDbm, (zbar.Z * out.wrenches).minCoeff());
    report.worstComError = std::max(report.worstComError, (computeCenterOfMass(model, data, q) - com.target).norm());
    // Semi-implicit Euler: the contacts hold because qdd keeps their accelerations at zero.
    v += dt * out.qdd;
    q = integrate(model, q, dt * v);
  }
  forwardKinematics(model, data, q);
  for (std::size_t i = 0; i < contactStart.size(); ++i)
    report.worstContactDrift = std::max(
        report.worstContactDrift,
        (getFramePlacement(model, data, model.frameId(ctrl.layout()[i].name)).translation - contactStart[i]).norm());
  return report;
}

WholeBodyController standingController(int contacts, int faces = 8) {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl(model);
  test::addStandardContacts(ctrl, contacts, faces);
  ctrl.setTasks(test::benchmarkTasks(model));
  return ctrl;
}

}  // namespace

TEST_CASE("closed loop on flat ground tracks a CoM sinusoid with every force in its DBM",
          "[control][closed_loop][slow]") {
  WholeBodyController ctrl = standingController(2);
  const LoopReport r = runLoop(ctrl, 2000);
  CHECK(r.worstDbm >= -1e-8);
  CHECK(r.worstComError <= 2e-3);
  CHECK(r.worstContactDrift <= 1e-4);  // the integrator's own drift
}

TEST_CASE("closed loop with one hand on a wall", "[control][closed_loop][slow]") {
  WholeBodyController ctrl = standingController(3);
  const LoopReport r = runLoop(ctrl, 2000);
  CHECK(r.worstDbm >= -1e-8);
  CHECK(r.worstComError <= 2e-3);
  CHECK(r.worstContactDrift <= 1e-4);  // the integrator's own drift
}

TEST_CASE("closed loop, a short stretch", "[control][closed_loop]") {
  WholeBodyController ctrl = standingController(3);
  const LoopReport r = runLoop(ctrl, 100);
  CHECK(r.worstDbm >= -1e-8);
  CHECK(r.worstComError <= 2e-3);
}
