// The controller's API: bad input is refused with std::invalid_argument naming it and leaves the
// controller as it was; ticks allocate no heap memory; contacts replaced mid-run take effect at
// the next tick; a lower level never changes a higher one.
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>

#include <limits>

#include "alloc_counter.hpp"
#include "control_test_helpers.hpp"

using namespace dbm;
using Catch::Matchers::Contains;
using dbm::control::WholeBodyController;

namespace {

WholeBodyController benchmarkController(int contacts) {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl(model);
  test::addStandardContacts(ctrl, contacts);
  ctrl.setTasks(test::benchmarkTasks(model));
  return ctrl;
}

// Front edge of a sole: its two vertices furthest forward (+x).
Contact frontEdge(const Contact& sole) {
  const MatrixX2d& p = sole.vertices();
  int a = 0;
  for (int i = 1; i < p.rows(); ++i)
    if (p(i, 0) > p(a, 0)) a = i;
  int b = a == 0 ? 1 : 0;
  for (int i = 0; i < p.rows(); ++i)
    if (i != a && p(i, 0) > p(b, 0)) b = i;
  return sole.partial({a, b});
}

}  // namespace

TEST_CASE("bad states are refused and change nothing", "[control][api]") {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl = benchmarkController(2);
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  const Eigen::VectorXd x = ctrl.compute(q, v).x;
  Eigen::VectorXd bad = q;
  bad[9] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(ctrl.compute(q.head(model.nq - 1), v), Contains("q") && Contains(std::to_string(model.nq)));
  CHECK_THROWS_WITH(ctrl.compute(bad, v), Contains("q") && Contains("nan"));
  CHECK_THROWS_WITH(ctrl.compute(q, v.head(3)), Contains("v must have size nv = 33"));
  Eigen::VectorXd badV = v;
  badV[4] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(ctrl.compute(q, badV), Contains("v") && Contains("inf"));
  CHECK_THROWS_AS(ctrl.hierarchy(bad, v), std::invalid_argument);
  CHECK(ctrl.output().x == x);
  // The same state again (from the warm starts this time): the same answer.
  CHECK(ctrl.compute(q, v).x.isApprox(x, 1e-6));
}

TEST_CASE("bad contacts are refused and change nothing", "[control][api]") {
  WholeBodyController ctrl = benchmarkController(2);
  const FrictionCone cone = FrictionCone::typeA(0.5, 4);
  CHECK_THROWS_WITH(ctrl.addContact("left_glove", Contact::point(cone)), Contains("unknown frame 'left_glove'"));
  CHECK_THROWS_WITH(ctrl.addContact("left_sole", Contact::point(cone)), Contains("'left_sole' is already there"));
  CHECK_THROWS_WITH(ctrl.addContact("left_hand_contact", Contact::point(cone),
                                    Eigen::Matrix3d(2.0 * Eigen::Matrix3d::Identity())),
                    Contains("surface_rotation of contact 'left_hand_contact'") && Contains("not a rotation"));
  const Contact sole = Contact::fromSite(ctrl.model().contactSite("left_sole"), cone);
  CHECK_THROWS_WITH(ctrl.addContact("left_hand_contact", sole, test::wallRotation()),
                    Contains("only for point contacts"));
  CHECK_THROWS_WITH(ctrl.removeContact("right_hand_contact"),
                    Contains("'right_hand_contact'") && Contains("there is none"));
  REQUIRE(ctrl.layout().size() == 2);
  CHECK(ctrl.layout()[1].name == "right_sole");
  CHECK(ctrl.wrenchSize() == 12);
  CHECK_FALSE(ctrl.hasContact("left_hand_contact"));
}

TEST_CASE("bad task lists are refused and leave the previous one", "[control][api]") {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl = benchmarkController(2);
  auto tasks = [&] { return test::benchmarkTasks(model); };
  CHECK_THROWS_WITH(ctrl.setTasks({}), Contains("at least one level"));
  CHECK_THROWS_WITH(ctrl.setTasks({control::Level()}), Contains("level 1") && Contains("no task"));
  auto negative = tasks();
  std::get<control::ComTask>(negative[2].tasks[0]).kp = -1.0;
  CHECK_THROWS_WITH(ctrl.setTasks(negative), Contains("task 'com': kp must be finite and >= 0, got -1"));
  auto nanGain = tasks();
  std::get<control::PostureTask>(nanGain[5].tasks[0]).kd = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(ctrl.setTasks(nanGain), Contains("task 'posture': kd"));
  auto shortTarget = tasks();
  std::get<control::PostureTask>(shortTarget[5].tasks[0]).target.resize(5);
  CHECK_THROWS_WITH(ctrl.setTasks(shortTarget), Contains("task 'posture': target must have nq = 34 entries"));
  auto wideAcceleration = tasks();
  std::get<control::FrameTask>(wideAcceleration[3].tasks[0]).acceleration = Eigen::VectorXd::Zero(6);
  CHECK_THROWS_WITH(ctrl.setTasks(wideAcceleration), Contains("acceleration must have 3 entries"));
  auto badLimit = tasks();
  std::get<control::TorqueLimits>(badLimit[0].tasks[0]).limit = Eigen::VectorXd::Constant(27, -3.0);
  CHECK_THROWS_WITH(ctrl.setTasks(badLimit), Contains("limit[0] must be >= 0, got -3"));
  auto unknownFrame = tasks();
  std::get<control::OrientationTask>(unknownFrame[4].tasks[0]).frame = "torso";
  CHECK_THROWS_WITH(ctrl.setTasks(unknownFrame), Contains("unknown frame 'torso'"));
  auto notRotation = tasks();
  std::get<control::OrientationTask>(notRotation[4].tasks[0]).target(0, 0) = 3.0;
  CHECK_THROWS_WITH(ctrl.setTasks(notRotation), Contains("task 'pelvis': target is not a rotation"));
  auto twice = tasks();
  twice.push_back(control::ComTask{});
  CHECK_THROWS_WITH(ctrl.setTasks(twice), Contains("two tasks are named 'com'"));
  REQUIRE(ctrl.levels().size() == 6);
  CHECK(ctrl.levels()[5].name == "posture");

  CHECK_THROWS_WITH(ctrl.task("elbow"), Contains("no task named 'elbow'"));
  CHECK_THROWS_WITH(ctrl.task<control::ComTask>("posture"), Contains("not of the requested type"));
  WholeBodyController fresh(model);
  CHECK_THROWS_WITH(fresh.compute(test::standingConfiguration(model), Eigen::VectorXd::Zero(model.nv)),
                    Contains("call setTasks"));
}

TEST_CASE("tasks made invalid in place are refused by the next tick", "[control][api]") {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl = benchmarkController(2);
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  const Eigen::VectorXd x = ctrl.compute(q, v).x;
  ctrl.task<control::PostureTask>("posture").kp = -2.0;
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("kp must be finite and >= 0, got -2"));
  ctrl.task<control::PostureTask>("posture").kp = 50.0;
  auto& hand = ctrl.task<control::FrameTask>("left_hand_contact");
  hand.mask = control::FrameMask::Full;
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("acceleration must have 6 entries"));
  hand.acceleration = Eigen::VectorXd::Zero(6);
  hand.velocity = Eigen::VectorXd::Zero(6);
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("mask changed to 'full'"));
  hand.mask = control::FrameMask::Linear;
  hand.acceleration = Eigen::Vector3d(0.0, 0.0, 0.5);
  hand.velocity = Eigen::VectorXd::Zero(3);
  CHECK(ctrl.output().x == x);
  CHECK(ctrl.compute(q, v).x.isApprox(x, 1e-6));
}

TEST_CASE("absurd targets, gains or states are refused naming the task, not the QP's vectors", "[control][api]") {
  // Found by the fuzzer: such ticks were refused by the QP solver ("g: entries beyond 1e150"),
  // a message that names none of the user's input.
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl = benchmarkController(2);
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  const Eigen::VectorXd x = ctrl.compute(q, v).x;
  auto& com = ctrl.task<control::ComTask>("com");
  const Eigen::Vector3d target = com.target;
  com.target = Eigen::Vector3d(1e200, 0.0, 0.0);
  CHECK_THROWS_WITH(ctrl.compute(q, v),
                    Contains("task 'com': its desired value [0] this tick is") && Contains("too large"));
  com.target = target + Eigen::Vector3d(0.01, 0.0, 0.0);
  com.kp = 1e308;  // finite, but kp * error is beyond 1e100
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("task 'com'"));
  com.kp = 100.0;
  com.target = target;
  // A state whose joint velocity puts the joint-limit bounds beyond 1e100 (checked per task, not
  // as a bad input of compute: v is finite).
  std::vector<control::Level> withLimits = test::benchmarkTasks(model);
  withLimits.insert(withLimits.begin() + 2, control::Level(control::JointLimits{}));
  WholeBodyController limited(model);
  test::addStandardContacts(limited, 2);
  limited.setTasks(withLimits);
  Eigen::VectorXd fast = v;
  fast[10] = 1e120;
  CHECK_THROWS_WITH(limited.compute(q, fast), Contains("task 'joint_limits'") && Contains("bound"));
  CHECK(ctrl.output().x == x);
  CHECK(ctrl.compute(q, v).x.isApprox(x, 1e-6));
}

TEST_CASE("ticks allocate no heap memory", "[control][alloc]") {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl = benchmarkController(4);
  std::mt19937 rng(7);
  Eigen::VectorXd q, v;
  test::randomStandingState(model, rng, 0.05, q, v);
  ctrl.compute(q, v);  // the first tick shapes the workspaces
  std::vector<Eigen::VectorXd> qs, vs;
  for (int i = 0; i < 40; ++i) {
    test::randomStandingState(model, rng, 0.05, q, v);
    qs.push_back(q);
    vs.push_back(v);
  }
  auto& com = ctrl.task<control::ComTask>("com");
  auto& posture = ctrl.task<control::PostureTask>("posture");
  const Eigen::VectorXd target = posture.target;
  std::size_t allocations = 0;
  {
    test::AllocationScope scope;
    for (std::size_t i = 0; i < qs.size(); ++i) {
      com.acceleration = Eigen::Vector3d(0.1 * static_cast<double>(i % 5), -0.2, 0.05);
      posture.target = target;
      posture.target[10] += 0.01 * static_cast<double>(i);
      ctrl.compute(qs[i], vs[i]);
    }
    allocations = scope.count();
  }
  CHECK(allocations == 0);
  INFO("malloc counted: " << test::mallocCounted());
}

TEST_CASE("a replaced contact takes effect at the next tick", "[control][api]") {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl = benchmarkController(2);
  Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  const double dt = 1e-3;
  for (int k = 0; k < 60; ++k) {
    if (k == 20) {  // the left sole rolls onto its front edge
      const Contact edge = frontEdge(ctrl.stance().contact(0).contact);
      ctrl.removeContact("left_sole");
      ctrl.addContact("left_sole", edge);
    }
    if (k == 40)
      ctrl.addContact("right_hand_contact", Contact::point(FrictionCone::typeA(0.8, 8)), test::wallRotation());
    const control::ControlOutput& out = ctrl.compute(q, v);
    const Stance& stance = ctrl.stance();
    REQUIRE(stance.contactCount() == (k < 40 ? 2 : 3));
    CHECK(stance.contact(stance.indexOf("left_sole")).contact.kind() ==
          (k < 20 ? ContactKind::Surface : ContactKind::Line));
    const auto levels = ctrl.hierarchy(q, v);
    CHECK((levels[0].A * out.x - levels[0].b).norm() <= 1e-8 * std::max(1.0, levels[0].b.norm()));
    const CompositeMatrix zbar = stance.compositeMatrix();
    CHECK((zbar.Z * out.wrenches).minCoeff() >= -1e-8);
    if (k >= 20) {
      REQUIRE(zbar.E.rows() == 1);  // a line transmits no moment about itself
      CHECK(std::abs(zbar.E.row(0).dot(out.wrenches)) <= 1e-8);
    }
    v += dt * out.qdd;
    q = integrate(model, q, dt * v);
  }
}

TEST_CASE("a lower level never changes a higher one", "[control][lexicographic]") {
  const Model& model = test::humanoidModel();
  std::mt19937 rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::VectorXd q, v;
    test::randomStandingState(model, rng, 0.1, q, v);
    WholeBodyController a = benchmarkController(2 + trial % 3), b = benchmarkController(2 + trial % 3);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    auto& posture = b.task<control::PostureTask>("posture");
    for (int i = 7; i < model.nq; ++i) posture.target[i] += u(rng);
    posture.kp = 400.0;
    const control::ControlOutput ra = a.compute(q, v), rb = b.compute(q, v);
    CHECK(ra.levels[5].residual != Approx(rb.levels[5].residual));  // the posture level did change
    for (int k = 0; k < 5; ++k) {
      INFO("trial " << trial << ", level " << ra.levels[k].name);
      CHECK(rb.levels[k].residual == Approx(ra.levels[k].residual).epsilon(1e-9).margin(1e-12));
    }
  }
}
