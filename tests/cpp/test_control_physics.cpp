// The controller's answer obeys the physics it was given: eq. 22 with H and h0 from crba and
// rnea, the contact constraint with Jbar checked against finite differences of the contact
// points' motion, forces inside the composite DBM and torques inside their limits.
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>

#include "control_test_helpers.hpp"

using namespace dbm;
using dbm::control::WholeBodyController;

namespace {

// World position and rotation of the point each contact's wrench refers to, at q.
struct ContactPoint {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
};

ContactPoint contactPoint(const Model& model, const Eigen::VectorXd& q, const PlacedContact& c) {
  Data data(model);
  forwardKinematics(model, data, q);
  const Transform X = getFramePlacement(model, data, model.frameId(c.name));
  const Eigen::Vector3d local = c.contact.kind() == ContactKind::Point
                                    ? Eigen::Vector3d(c.contact.vertices()(0, 0), c.contact.vertices()(0, 1), 0.0)
                                    : c.contact.reference();
  return {X.act(local), X.rotation};
}

}  // namespace

TEST_CASE("controller answers satisfy eq. 22, the contact constraint and the composite DBM", "[control][physics]") {
  const Model& model = test::humanoidModel();
  std::mt19937 rng(1301);
  const int nv = model.nv, na = nv - 6;
  for (int trial = 0; trial < 12; ++trial) {
    const int contacts = 2 + trial % 3;
    WholeBodyController ctrl(model);
    test::addStandardContacts(ctrl, contacts);
    ctrl.setTasks(test::benchmarkTasks(model));
    Eigen::VectorXd q, v;
    test::randomStandingState(model, rng, 0.1, q, v);
    const control::ControlOutput& out = ctrl.compute(q, v);
    const int nf = ctrl.wrenchSize();
    REQUIRE(out.x.size() == nv + na + nf);
    // The composite DBM of the contacts as this tick placed them (hierarchy() at other states,
    // below, moves them).
    const CompositeMatrix zbar = ctrl.stance().compositeMatrix();
    const auto levels = ctrl.hierarchy(q, v);
    const Eigen::MatrixXd Jbar = levels[0].A.bottomLeftCorner(nf, nv);
    const Eigen::VectorXd jbarDotV = -levels[0].b.tail(nf);

    // Eq. 22 with the independent H(q) and h0(q, v).
    Data data(model);
    const Eigen::MatrixXd H = crba(model, data, q);
    const Eigen::VectorXd h0 = nonlinearEffects(model, data, q, v);
    Eigen::VectorXd generalized = Eigen::VectorXd::Zero(nv);
    generalized.tail(na) = out.tau;
    generalized += Jbar.transpose() * out.wrenches;
    const double scale = std::max(1.0, h0.norm());
    CHECK((H * out.qdd + h0 - generalized).norm() <= 1e-8 * scale);
    CHECK((Jbar * out.qdd + jbarDotV).norm() <= 1e-8 * std::max(1.0, jbarDotV.norm()));

    // Jbar v and Jbar-dot v against finite differences along q(t) = q + t v.
    const double h = 1e-6, h2 = 1e-4;
    const auto at = [&](double t) { return integrate(model, q, t * v); };
    const Eigen::VectorXd JvPlus = ctrl.hierarchy(at(h), v)[0].A.bottomLeftCorner(nf, nv) * v;
    const Eigen::VectorXd JvMinus = ctrl.hierarchy(at(-h), v)[0].A.bottomLeftCorner(nf, nv) * v;
    CHECK((((JvPlus - JvMinus) / (2 * h)) - jbarDotV).norm() <= 1e-6 * std::max(1.0, jbarDotV.norm()));
    const Stance& stance = ctrl.stance();
    const Eigen::VectorXd Jv = Jbar * v;
    for (const PlacedContact& c : stance.contacts()) {
      const ContactPoint plus = contactPoint(model, at(h2), c), minus = contactPoint(model, at(-h2), c),
                         now = contactPoint(model, q, c);
      // The point's velocity and (qdd = 0) acceleration, which holds the w x (w x r) term.
      const Eigen::Vector3d velocity = (plus.position - minus.position) / (2 * h2);
      const Eigen::Vector3d acceleration = (plus.position - 2 * now.position + minus.position) / (h2 * h2);
      CHECK((Jv.segment<3>(c.offset) - velocity).norm() <= 1e-6 * std::max(1.0, velocity.norm()));
      CHECK((jbarDotV.segment<3>(c.offset) - acceleration).norm() <= 1e-4 * std::max(1.0, acceleration.norm()));
      if (c.size == 6) {
        const Eigen::Vector3d omega = test::rotationVector(plus.rotation * minus.rotation.transpose()) / (2 * h2);
        CHECK((Jv.segment<3>(c.offset + 3) - omega).norm() <= 1e-6 * std::max(1.0, omega.norm()));
      }
    }

    // The forces are inside the composite DBM.
    CHECK((zbar.Z * out.wrenches).minCoeff() >= -1e-8);
    if (zbar.E.rows() > 0) CHECK((zbar.E * out.wrenches).cwiseAbs().maxCoeff() <= 1e-8);
    REQUIRE(out.levels[0].name == "torque_limits");
    REQUIRE(out.levels[1].name == "contact_stability");
    CHECK(out.levels[1].satisfied);
    if (out.levels[0].satisfied) CHECK((out.tau.cwiseAbs() - model.effort_limit.tail(na)).maxCoeff() <= 1e-8);
  }
}
