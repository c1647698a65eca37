// ContactWrenchTask: one contact's wrench held at a target by the last level, met exactly when
// the stance's internal forces allow it, without changing any higher level; bad input refused
// naming the task; ticks that move its target allocate nothing.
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

// Both soles and the left hand on the wall, the benchmark's six levels, plus (when given) a
// seventh level holding the hand's wrench.
WholeBodyController threeContacts(const control::ContactWrenchTask* wrench) {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl(model);
  test::addStandardContacts(ctrl, 3);
  std::vector<control::Level> levels = test::benchmarkTasks(model);
  if (wrench) levels.emplace_back(*wrench);
  ctrl.setTasks(levels);
  return ctrl;
}

control::ContactWrenchTask handWrench(const Eigen::Vector3d& w) {
  control::ContactWrenchTask t;
  t.contact = "left_hand_contact";
  t.wrench = w;
  return t;
}

}  // namespace

TEST_CASE("a contact wrench task is met and leaves every higher level as it was", "[control][wrench]") {
  const Model& model = test::humanoidModel();
  // The hand pushing 30 N into the wall (its normal is -x) with 7 N of friction: inside its
  // pyramid (mu = 0.8), and the soles' friction can take the reaction, so the internal forces
  // alone reach every fraction of it.
  const Eigen::Vector3d push(-30.0, 5.0, 5.0);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q, v;
    test::randomStandingState(model, rng, 0.05, q, v);
    WholeBodyController free = threeContacts(nullptr);
    const control::ControlOutput a = free.compute(q, v);
    const control::ContactLayout hand = free.layout()[2];
    REQUIRE(hand.name == "left_hand_contact");
    const Eigen::Vector3d target = 0.25 * trial * push;
    const control::ContactWrenchTask task = handWrench(target);
    WholeBodyController held = threeContacts(&task);
    const control::ControlOutput b = held.compute(q, v);
    INFO("trial " << trial << ", target " << target.transpose() << ", free hand wrench "
                  << a.wrenches.segment<3>(hand.offset).transpose());
    REQUIRE(b.levels.size() == 7);
    CHECK(b.levels[6].name == "wrench_left_hand_contact");
    CHECK((b.wrenches.segment<3>(hand.offset) - target).norm() <= 1e-6);
    CHECK(b.levels[6].satisfied);
    for (int k = 0; k < 6; ++k) {
      INFO("level " << a.levels[k].name);
      CHECK(b.levels[k].residual == Approx(a.levels[k].residual).epsilon(1e-8).margin(1e-10));
    }
    // The answer is still physical: level 0 and the composite DBM.
    const auto levels = held.hierarchy(q, v);
    CHECK((levels[0].A * b.x - levels[0].b).norm() <= 1e-8 * std::max(1.0, levels[0].b.norm()));
    CHECK((held.stance().compositeMatrix().Z * b.wrenches).minCoeff() >= -1e-8);
    // Its rows as exported: the hand's block of F_ext equal to the target.
    REQUIRE(levels[7].A.rows() == 3);
    CHECK((levels[7].A * b.x - levels[7].b).norm() <= 1e-6);
    CHECK((levels[7].b - target).norm() == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("an unreachable contact wrench is met as closely as the stance allows", "[control][wrench]") {
  const Model& model = test::humanoidModel();
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  // 5 kN pulling the hand off the wall: outside its pyramid, so ContactStability (level 2) wins
  // and the hand's normal force stays >= 0 (the wall's normal is -x).
  const control::ContactWrenchTask task = handWrench(Eigen::Vector3d(5000.0, 0.0, 0.0));
  WholeBodyController ctrl = threeContacts(&task);
  const control::ControlOutput out = ctrl.compute(q, v);
  CHECK(out.levels[1].satisfied);
  CHECK_FALSE(out.levels[6].satisfied);
  CHECK(out.wrenches[ctrl.layout()[2].offset] <= 1e-8);
  CHECK((ctrl.stance().compositeMatrix().Z * out.wrenches).minCoeff() >= -1e-8);
}

TEST_CASE("bad contact wrench tasks are refused naming the task", "[control][wrench][api]") {
  const Model& model = test::humanoidModel();
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  WholeBodyController ctrl = threeContacts(nullptr);
  const Eigen::VectorXd x = ctrl.compute(q, v).x;
  std::vector<control::Level> levels = test::benchmarkTasks(model);

  control::ContactWrenchTask nan = handWrench(Eigen::Vector3d(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0));
  levels.emplace_back(nan);
  CHECK_THROWS_WITH(ctrl.setTasks(levels), Contains("wrench_left_hand_contact") && Contains("nan"));
  levels.back() = control::Level(control::ContactWrenchTask{});
  CHECK_THROWS_WITH(ctrl.setTasks(levels), Contains("contact must name a contact"));
  control::ContactWrenchTask five = handWrench(Eigen::Vector3d::Zero());
  five.wrench = Eigen::VectorXd::Zero(5);
  levels.back() = control::Level(five);
  CHECK_THROWS_WITH(ctrl.setTasks(levels), Contains("3 (point contact) or 6"));
  CHECK(ctrl.compute(q, v).x.isApprox(x, 1e-6));  // the old task list is still in place

  // A contact that is not there, or a wrench of the wrong size for it: the tick says so.
  control::ContactWrenchTask absent = handWrench(Eigen::Vector3d::Zero());
  absent.contact = "right_hand_contact";
  levels.back() = control::Level(absent);
  ctrl.setTasks(levels);
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("'right_hand_contact' is not in the controller"));
  control::ContactWrenchTask sole = handWrench(Eigen::Vector3d::Zero());
  sole.contact = "left_sole";  // a surface contact's wrench has 6 entries
  levels.back() = control::Level(sole);
  ctrl.setTasks(levels);
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("has a wrench of 6"));

  // Changed in place after setTasks: its size, or its contact.
  levels.back() = control::Level(handWrench(Eigen::Vector3d::Zero()));
  ctrl.setTasks(levels);
  ctrl.compute(q, v);
  auto& live = ctrl.task<control::ContactWrenchTask>("wrench_left_hand_contact");
  live.wrench = Eigen::VectorXd::Zero(6);
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("has a wrench of 3"));
  live.wrench = Eigen::VectorXd::Zero(3);
  live.contact = "right_sole";
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("its contact changed"));
  live.contact = "left_hand_contact";
  CHECK(ctrl.compute(q, v).levels[6].satisfied);

  // The contact removed while the task names it: refused at the next tick, until the task goes.
  ctrl.removeContact("left_hand_contact");
  CHECK_THROWS_WITH(ctrl.compute(q, v), Contains("is not in the controller"));
  levels.pop_back();
  ctrl.setTasks(levels);
  CHECK(ctrl.compute(q, v).levels[1].satisfied);
}

TEST_CASE("ticks ramping a contact wrench to zero allocate no heap memory", "[control][wrench][alloc]") {
  const Model& model = test::humanoidModel();
  const Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  const Eigen::Vector3d start(-30.0, 5.0, 5.0);  // pushing into the wall, inside its pyramid
  const control::ContactWrenchTask task = handWrench(start);
  WholeBodyController ctrl = threeContacts(&task);
  ctrl.compute(q, v);
  auto& live = ctrl.task<control::ContactWrenchTask>("wrench_left_hand_contact");
  const int ticks = 20;
  std::size_t allocations = 0;
  Eigen::Vector3d last = start;
  {
    test::AllocationScope scope;
    for (int i = 1; i <= ticks; ++i) {
      live.wrench = (1.0 - static_cast<double>(i) / ticks) * start;
      last = ctrl.compute(q, v).wrenches.segment<3>(ctrl.layout()[2].offset);
    }
    allocations = scope.count();
  }
  CHECK(allocations == 0);
  CHECK(last.norm() <= 1e-6);  // unloaded
}
