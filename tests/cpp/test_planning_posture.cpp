// The posture generator: stances with known solutions, the verification of what it returns,
// unreachable requests, warm starts and bad input.
#include <catch2/catch.hpp>

#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/feasibility/motion_checker.hpp>

#include "test_planning_helpers.hpp"

#include <iostream>
#include <stdexcept>

namespace {

using dbm::planning::ContactTarget;
using dbm::planning::PostureGenerator;
using dbm::planning::PostureRequest;
using dbm::planning::PostureResult;
using dbm::test::humanoidModel;

// Everything a returned posture claims, checked from scratch.
void checkClaims(const dbm::Model& model, const PostureRequest& request, const PostureResult& r) {
  REQUIRE(r.q.size() == model.nq);
  dbm::Data data(model);
  dbm::forwardKinematics(model, data, r.q);
  for (std::size_t k = 0; k < request.contacts.size(); ++k) {
    const ContactTarget& t = request.contacts[k];
    const dbm::Transform placement = dbm::framePlacement(model, data, model.frameId(model.contactSite(t.site).frame));
    CHECK((placement.translation - t.position).norm() < 1e-6);
    if (t.contact.kind() != dbm::ContactKind::Point)
      CHECK(Eigen::AngleAxisd(t.rotation.transpose() * placement.rotation).angle() < 1e-6);
  }
  for (int i = 7; i < model.nq; ++i) {
    CHECK(r.q(i) >= model.lower_position_limit(i));
    CHECK(r.q(i) <= model.upper_position_limit(i));
  }
  for (int c = 6; c < model.nv; ++c) CHECK(std::abs(r.torques(c)) <= model.effort_limit(c) * (1 + 1e-6));
  dbm::MotionDemand demand;
  demand.mass = model.total_mass;
  demand.com = dbm::centerOfMass(model, data, r.q);
  const dbm::Stance stance = dbm::planning::makeStance(request.contacts);
  const dbm::MotionCheck check = dbm::checkMotion(stance, demand);
  CHECK(check.feasible);
  CHECK(r.margin == Approx(check.margin).margin(1e-9));
  // The reported wrenches balance gravity inside the composite DBM.
  const Eigen::MatrixXd G = stance.contactMatrix(demand.com);
  Eigen::VectorXd residual = G * r.wrenches;
  residual.head<3>() += model.total_mass * model.gravity;
  CHECK(residual.cwiseAbs().maxCoeff() < 1e-6 * model.total_mass * 9.81);
  CHECK((stance.compositeMatrix().Z * r.wrenches).minCoeff() > 0.0);
}

}  // namespace

TEST_CASE("posture generator: standing on a crouched posture's own footprints", "[planning]") {
  const dbm::Model& model = humanoidModel();
  PostureGenerator generator(model);
  const Eigen::VectorXd q = dbm::test::crouchedPosture(model);
  PostureRequest request;
  request.contacts = {dbm::test::targetAt(model, q, "left_sole", 0.8), dbm::test::targetAt(model, q, "right_sole", 0.8)};
  const PostureResult r = generator.solve(request);
  std::cout << r.status << " " << r.reason << " it " << r.iterations << " t " << r.solve_time << " margin " << r.margin
            << "\n";
  CHECK(r.success);
  checkClaims(model, request, r);
}
