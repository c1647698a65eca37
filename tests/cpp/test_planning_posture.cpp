// The posture generator: stances with known solutions, the verification of what it returns,
// unreachable requests, warm starts and bad input.
#include <catch2/catch.hpp>

#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/feasibility/motion_checker.hpp>

#include "test_planning_helpers.hpp"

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
    const dbm::Transform placement =
        dbm::getFramePlacement(model, data, model.frameId(model.contactSite(t.site).frame));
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
  demand.com = dbm::computeCenterOfMass(model, data, r.q);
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
  request.contacts = {dbm::test::targetAt(model, q, "left_sole", 0.8),
                      dbm::test::targetAt(model, q, "right_sole", 0.8)};
  const PostureResult r = generator.solve(request);
  CHECK(r.success);
  checkClaims(model, request, r);
}

TEST_CASE("posture generator: random reachable stances are solved (>= 99 %)", "[planning][slow]") {
  // Footprints from random balanced standing postures (a solution exists), solved cold from the
  // default reference: the posture must verify at every success, and succeed in >= 99 % of cases.
  const dbm::Model& model = humanoidModel();
  PostureGenerator generator(model);
  std::mt19937 rng(20240601);
  int successes = 0;
  const int cases = 200;
  for (int i = 0; i < cases; ++i) {
    const Eigen::VectorXd q = dbm::test::randomStandingPosture(model, rng);
    PostureRequest request;
    request.contacts = {dbm::test::targetAt(model, q, "left_sole", 0.8),
                        dbm::test::targetAt(model, q, "right_sole", 0.8)};
    const PostureResult r = generator.solve(request);
    INFO("case " << i << ": " << r.status << " " << r.reason);
    if (r.success) {
      ++successes;
      checkClaims(model, request, r);
    }
  }
  CHECK(successes >= 198);
}

TEST_CASE("posture generator: unreachable or unbalanceable requests fail, never falsely succeed", "[planning]") {
  const dbm::Model& model = humanoidModel();
  PostureGenerator generator(model);
  const Eigen::VectorXd q = dbm::test::crouchedPosture(model);
  const ContactTarget left = dbm::test::targetAt(model, q, "left_sole", 0.8);
  ContactTarget right = dbm::test::targetAt(model, q, "right_sole", 0.8);

  SECTION("feet 3 m apart") {
    right.position.y() -= 3.0;
    PostureRequest request;
    request.contacts = {left, right};
    const PostureResult r = generator.solve(request);
    CHECK_FALSE(r.success);
    CHECK_FALSE(r.reason.empty());
    CHECK(r.contact_errors.col(0).maxCoeff() > 1e-3);
  }
  SECTION("a hand 2 m above the head") {
    const ContactTarget hand("right_hand_contact", dbm::test::siteContact(model, "right_hand_contact", 0.8),
                             Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, -0.3, 3.5));
    PostureRequest request;
    request.contacts = {left, right, hand};
    const PostureResult r = generator.solve(request);
    CHECK_FALSE(r.success);
    CHECK_FALSE(r.reason.empty());
  }
  SECTION("standing on a vertical wall with mu = 0.2: reachable but cannot be balanced") {
    const Eigen::Matrix3d wall = dbm::test::rotationAbout(Eigen::Vector3d::UnitY(), -1.5707963);
    PostureRequest request;
    request.contacts = {ContactTarget("left_sole", dbm::test::siteContact(model, "left_sole", 0.2), wall,
                                      Eigen::Vector3d(0.0, 0.1, 0.0)),
                        ContactTarget("right_sole", dbm::test::siteContact(model, "right_sole", 0.2), wall,
                                      Eigen::Vector3d(0.0, -0.1, 0.0))};
    const PostureResult r = generator.solve(request);
    CHECK_FALSE(r.success);
    CHECK_FALSE(r.reason.empty());
  }
}

TEST_CASE("posture generator: a warm start from the previous posture takes fewer iterations", "[planning]") {
  const dbm::Model& model = humanoidModel();
  PostureGenerator generator(model);
  const Eigen::VectorXd q = dbm::test::crouchedPosture(model);
  PostureRequest request;
  request.contacts = {dbm::test::targetAt(model, q, "left_sole", 0.8),
                      dbm::test::targetAt(model, q, "right_sole", 0.8)};
  const PostureResult first = generator.solve(request);
  REQUIRE(first.success);
  // The right foot a step to the side: cold from the reference, then warm from the first posture.
  request.contacts[1].position.y() -= 0.1;
  const PostureResult cold = generator.solve(request);
  REQUIRE(cold.success);
  generator.solve(PostureRequest{
      {dbm::test::targetAt(model, q, "left_sole", 0.8), dbm::test::targetAt(model, q, "right_sole", 0.8)}});
  request.q_init = first.q;
  const PostureResult warm = generator.solve(request);
  REQUIRE(warm.success);
  checkClaims(model, request, warm);
  CHECK(warm.iterations < cold.iterations);
  CHECK((warm.q - cold.q).norm() < 1e-3);  // the same local optimum
}

TEST_CASE("posture generator: a CoM target and a CoM box are met", "[planning]") {
  const dbm::Model& model = humanoidModel();
  PostureGenerator generator(model);
  const Eigen::VectorXd q = dbm::test::crouchedPosture(model);
  PostureRequest request;
  request.contacts = {dbm::test::targetAt(model, q, "left_sole", 0.8),
                      dbm::test::targetAt(model, q, "right_sole", 0.8)};
  request.com_lower = Eigen::Vector3d(0.03, -dbm::kInf, -dbm::kInf);
  const PostureResult boxed = generator.solve(request);
  REQUIRE(boxed.success);
  checkClaims(model, request, boxed);
  CHECK(boxed.com.x() >= 0.03 - 1e-6);
  // A heavy CoM weight puts the CoM on a reachable target (a soft cost: close, not exact).
  request.com_lower.setConstant(-dbm::kInf);
  request.com_target = boxed.com + Eigen::Vector3d(-0.05, 0.03, -0.05);
  dbm::planning::PostureOptions heavy;
  heavy.com_weight = 1e5;
  generator.setOptions(heavy);
  const PostureResult targeted = generator.solve(request);
  REQUIRE(targeted.success);
  checkClaims(model, request, targeted);
  CHECK((targeted.com - request.com_target).norm() < 1e-3);
}

TEST_CASE("posture generator: bad input names the bad value", "[planning]") {
  const dbm::Model& model = humanoidModel();
  PostureGenerator generator(model);
  const Eigen::VectorXd q = dbm::test::crouchedPosture(model);
  const ContactTarget left = dbm::test::targetAt(model, q, "left_sole", 0.8);
  auto fails = [&](PostureRequest request, const std::string& needle) {
    try {
      generator.solve(request);
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(needle) != std::string::npos);
      return;
    }
    FAIL("no std::invalid_argument for " << needle);
  };
  fails(PostureRequest{}, "contacts must not be empty");
  ContactTarget unknown = left;
  unknown.site = "left_ear";
  fails(PostureRequest{{unknown}}, "left_ear");
  fails(PostureRequest{{left, left}}, "two targets");
  ContactTarget skewed = left;
  skewed.rotation(0, 1) += 0.1;
  fails(PostureRequest{{skewed}}, "not a rotation");
  ContactTarget nan = left;
  nan.position.x() = std::nan("");
  fails(PostureRequest{{nan}}, "position");
  PostureRequest badReference{{left}};
  badReference.reference = Eigen::VectorXd::Zero(5);
  fails(badReference, "reference");
  PostureRequest badInit{{left}};
  badInit.q_init = q;
  badInit.q_init(10) = std::nan("");
  fails(badInit, "q_init");
  PostureRequest badBox{{left}};
  badBox.com_lower.x() = 1.0;
  badBox.com_upper.x() = 0.0;
  fails(badBox, "com box");
  PostureRequest badTarget{{left}};
  badTarget.com_target = Eigen::Vector2d(0, 0);
  fails(badTarget, "com target");
  dbm::planning::PostureOptions options;
  options.min_margin = -1.0;
  CHECK_THROWS_AS(PostureGenerator(model, options), std::invalid_argument);
  options = {};
  options.tolerance = 0.0;
  CHECK_THROWS_WITH(generator.setOptions(options), Catch::Contains("tolerance"));
}
