// Degenerate states and contacts do not break a tick: straight knees (singular leg Jacobians),
// redundant contacts (a sole's surface and its front edge at once, two point contacts at one
// point), a 1 mm contact polygon, mu = 1e-3 and mu = 1e3, a joint whose torque limit is 0.
// Each tick must give a finite answer that holds level 0 (eq. 22 with crba and rnea, checked
// here), and the levels it reports satisfied must hold on their own rows: the torque limits
// (|tau| against the limits) and contact stability (the composite DBM).
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>

#include "control_test_helpers.hpp"

using namespace dbm;
using dbm::control::WholeBodyController;

namespace {

// The tick at (q, 0) with the benchmark's levels (torque limits from `limits`, none: the model's).
const control::ControlOutput& tick(WholeBodyController& ctrl, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& limits = Eigen::VectorXd()) {
  std::vector<control::Level> tasks = test::benchmarkTasks(ctrl.model());
  std::get<control::TorqueLimits>(tasks[0].tasks[0]).limit = limits;
  std::get<control::PostureTask>(tasks[5].tasks[0]).target = q;
  ctrl.setTasks(tasks);
  return ctrl.compute(q, Eigen::VectorXd::Zero(ctrl.model().nv));
}

void checkAnswer(WholeBodyController& ctrl, const Eigen::VectorXd& q, const control::ControlOutput& out,
                 const Eigen::VectorXd& limits) {
  const Model& model = ctrl.model();
  const int nv = model.nv, na = nv - 6;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(nv);
  REQUIRE(out.x.allFinite());
  REQUIRE(out.levels_solved == 6);
  Data data(model);
  const Eigen::MatrixXd H = crba(model, data, q);
  const Eigen::VectorXd h0 = nonlinearEffects(model, data, q, v);
  const int nf = ctrl.wrenchSize();
  const Eigen::MatrixXd Jbar = ctrl.hierarchy(q, v)[0].A.bottomLeftCorner(nf, nv);
  Eigen::VectorXd generalized = Eigen::VectorXd::Zero(nv);
  generalized.tail(na) = out.tau;
  generalized += Jbar.transpose() * out.wrenches;
  CHECK((H * out.qdd + h0 - generalized).norm() <= 1e-7 * std::max(1.0, h0.norm()));
  const double forceScale = std::max(1.0, out.wrenches.cwiseAbs().maxCoeff());
  if (out.levels[0].satisfied) CHECK((out.tau.cwiseAbs() - limits).maxCoeff() <= 1e-7);
  if (out.levels[1].satisfied) {
    const CompositeMatrix zbar = ctrl.stance().compositeMatrix();
    CHECK((zbar.Z * out.wrenches).minCoeff() >= -1e-7 * forceScale);
  }
}

Eigen::VectorXd modelLimits(const Model& model) { return model.effort_limit.tail(model.nv - 6); }

}  // namespace

TEST_CASE("degenerate states and contacts give a checked answer", "[control][degenerate]") {
  const Model& model = test::humanoidModel();
  const Eigen::VectorXd standing = test::standingConfiguration(model);
  const FrictionCone cone = FrictionCone::typeA(0.8, 8);

  SECTION("straight knees: the leg Jacobians are singular") {
    Eigen::VectorXd q = neutralConfiguration(model);
    Data data(model);
    forwardKinematics(model, data, q);
    q[2] = -getFramePlacement(model, data, model.frameId("left_sole")).translation.z();
    WholeBodyController ctrl(model);
    test::addStandardContacts(ctrl, 2);
    const control::ControlOutput& out = tick(ctrl, q);
    checkAnswer(ctrl, q, out, modelLimits(model));
    CHECK(out.levels[0].satisfied);
    CHECK(out.levels[1].satisfied);
  }

  SECTION("redundant contacts: a sole and its own front edge, two points at one hand") {
    WholeBodyController ctrl(model);
    test::addStandardContacts(ctrl, 4);
    // left_sole_joint is placed where left_sole is: its edge rows repeat the sole's.
    const ContactSite& sole = model.contactSite("left_sole");
    Eigen::Index front = 0, next = 0;  // the two vertices furthest forward
    sole.vertices.col(0).maxCoeff(&front);
    double best = -kInf;
    for (Eigen::Index i = 0; i < sole.vertices.rows(); ++i)
      if (i != front && sole.vertices(i, 0) > best) best = sole.vertices(next = i, 0);
    ctrl.addContact("left_sole_joint",
                    Contact::line(sole.vertices.row(front).transpose(), sole.vertices.row(next).transpose(), cone));
    ctrl.addContact("left_hand_contact_joint", Contact::point(cone), test::wallRotation());
    const control::ControlOutput& out = tick(ctrl, standing);
    checkAnswer(ctrl, standing, out, modelLimits(model));
    CHECK(out.levels[1].satisfied);
  }

  SECTION("a 1 mm square sole") {
    WholeBodyController ctrl(model);
    ctrl.addContact("left_sole", Contact::fromSite(model.contactSite("left_sole"), cone));
    MatrixX2d tiny(4, 2);
    tiny << 5e-4, 5e-4, -5e-4, 5e-4, -5e-4, -5e-4, 5e-4, -5e-4;
    ctrl.addContact("right_sole", Contact::surface(tiny, cone));
    const control::ControlOutput& out = tick(ctrl, standing);
    checkAnswer(ctrl, standing, out, modelLimits(model));
    CHECK(out.levels[1].satisfied);
    // The tiny sole carries no moment beyond its own 0.5 mm lever arm.
    const Eigen::Vector3d force = out.wrenches.segment<3>(6), moment = out.wrenches.segment<3>(9);
    CHECK(moment.head<2>().norm() <= 5e-4 * std::sqrt(2.0) * force.z() + 1e-6);
  }

  SECTION("mu = 1e-3 and mu = 1e3") {
    for (const double mu : {1e-3, 1e3}) {
      CAPTURE(mu);
      WholeBodyController ctrl(model);
      for (const char* foot : {"left_sole", "right_sole"})
        ctrl.addContact(foot, Contact::fromSite(model.contactSite(foot), FrictionCone::typeA(mu, 8)));
      const control::ControlOutput& out = tick(ctrl, standing);
      checkAnswer(ctrl, standing, out, modelLimits(model));
      CHECK(out.levels[1].satisfied);  // standing still needs no friction
      if (mu < 1.0) {                  // the feet's tangential forces stay inside the tiny cone
        for (const int offset : {0, 6}) {
          const Eigen::Vector3d f = out.wrenches.segment<3>(offset);
          CHECK(f.head<2>().norm() <= mu * f.z() + 1e-6);
        }
      }
    }
  }

  SECTION("a joint whose torque limit is 0") {
    WholeBodyController ctrl(model);
    test::addStandardContacts(ctrl, 2);
    Eigen::VectorXd limits = modelLimits(model);
    const int joint = model.jointVIndex("left_elbow") - 6;
    limits[joint] = 0.0;
    const control::ControlOutput& out = tick(ctrl, standing, limits);
    checkAnswer(ctrl, standing, out, limits);
    CHECK(out.levels[0].satisfied);
    CHECK(std::abs(out.tau[joint]) <= 1e-7);
  }
}
