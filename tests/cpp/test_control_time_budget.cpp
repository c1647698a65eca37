// The anytime tick: compute(q, v, time_budget) stops below the levels it solved once its budget
// is spent, and the answer still holds level 0, the torque limits and contact stability.
// Checked against the same physics as test_control_physics (crba, rnea, the composite DBM).
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>

#include <limits>
#include <stdexcept>

#include "control_test_helpers.hpp"

using namespace dbm;
using dbm::control::WholeBodyController;

namespace {

// Level 0 (eq. 22 with crba and rnea), |tau| <= limits and the composite DBM hold for out.
void checkPhysics(const Model& model, WholeBodyController& ctrl, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                  const control::ControlOutput& out) {
  const int nv = model.nv, na = nv - 6;
  REQUIRE(out.x.allFinite());
  Data data(model);
  const Eigen::MatrixXd H = crba(model, data, q);
  const Eigen::VectorXd h0 = nonlinearEffects(model, data, q, v);
  const CompositeMatrix zbar = ctrl.stance().compositeMatrix();
  const Eigen::MatrixXd Jbar = ctrl.hierarchy(q, v)[0].A.bottomLeftCorner(ctrl.wrenchSize(), nv);
  Eigen::VectorXd generalized = Eigen::VectorXd::Zero(nv);
  generalized.tail(na) = out.tau;
  generalized += Jbar.transpose() * out.wrenches;
  CHECK((H * out.qdd + h0 - generalized).norm() <= 1e-8 * std::max(1.0, h0.norm()));
  CHECK((out.tau.cwiseAbs() - model.effort_limit.tail(na)).maxCoeff() <= 1e-7);
  CHECK((zbar.Z * out.wrenches).minCoeff() >= -1e-7);
}

}  // namespace

TEST_CASE("a spent time budget keeps level 0, the torque limits and contact stability", "[control][budget]") {
  const Model& model = test::humanoidModel();
  std::mt19937 rng(1701);
  for (int trial = 0; trial < 6; ++trial) {
    WholeBodyController ctrl(model);
    test::addStandardContacts(ctrl, 2 + trial % 3);
    std::vector<control::Level> tasks = test::benchmarkTasks(model);
    if (trial % 2 == 1) {  // a pathological target: a CoM acceleration no torque can give
      auto& com = std::get<control::ComTask>(tasks[2].tasks[0]);
      com.kp = com.kd = 0.0;
      com.acceleration = Eigen::Vector3d(0.0, 0.0, 1e4);
    }
    ctrl.setTasks(tasks);
    Eigen::VectorXd q, v;
    test::randomStandingState(model, rng, 0.1, q, v);
    const control::ControlOutput full = ctrl.compute(q, v);  // a copy
    CHECK(full.levels_solved == 6);
    for (const control::LevelReport& level : full.levels) CHECK(level.solved);

    // A nanosecond is spent before the first QP: the tick still solves the first equality level
    // (CoM), and with it the torque limits and stability above it, and stops there.
    const control::ControlOutput& out = ctrl.compute(q, v, 1e-9);
    REQUIRE(out.levels_solved == 3);
    for (int k = 0; k < 6; ++k) CHECK(out.levels[static_cast<std::size_t>(k)].solved == (k < 3));
    CHECK(out.levels[1].satisfied);
    for (int k = 0; k < 3; ++k)  // what was solved is solved as in the full tick
      CHECK(out.levels[static_cast<std::size_t>(k)].residual ==
            Approx(full.levels[static_cast<std::size_t>(k)].residual).margin(1e-9));
    checkPhysics(model, ctrl, q, v, out);

    // A generous budget is the full tick (up to the warm start, which the stopped tick changed:
    // the weakly weighted internal forces of the tie-break differ by ~1e-6 relative).
    const control::ControlOutput& ample = ctrl.compute(q, v, 10.0);
    CHECK(ample.levels_solved == 6);
    for (int k = 0; k < 6; ++k)
      CHECK(ample.levels[static_cast<std::size_t>(k)].residual ==
            Approx(full.levels[static_cast<std::size_t>(k)].residual).epsilon(1e-6).margin(1e-9));
    CHECK((ample.x - full.x).norm() <= 1e-5 * std::max(1.0, full.x.norm()));
    CHECK(ctrl.compute(q, v, std::numeric_limits<double>::infinity()).levels_solved == 6);
  }
}

TEST_CASE("a time budget that is no duration is refused", "[control][budget][input]") {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl(model);
  test::addStandardContacts(ctrl, 2);
  ctrl.setTasks(test::benchmarkTasks(model));
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  for (const double budget : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    CHECK_THROWS_AS(ctrl.compute(q, v, budget), std::invalid_argument);
    CHECK_THROWS_WITH(ctrl.compute(q, v, budget), Catch::Contains("time_budget"));
  }
  CHECK(ctrl.compute(q, v, 1.0).levels_solved == 6);
}
