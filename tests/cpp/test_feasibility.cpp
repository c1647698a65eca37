// Motion feasibility (paper section 3): documented stances, broken contacts, CoM offsets,
// bad input, allocation-free calls, and the checker's reduced margin LP against the LP as
// stated on random stances. LP 19 against HiGHS on random stances is in
// tests/python/test_feasibility.py.
#include <catch2/catch.hpp>

#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/qp/solver.hpp>

#include "alloc_counter.hpp"
#include "random_contacts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace {

constexpr double kPi = 3.14159265358979323846;

// The 0.22 m x 0.10 m sole, centred on the foot frame's origin.
dbm::Contact sole(double mu) {
  dbm::MatrixX2d corners(4, 2);
  corners << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;
  return dbm::Contact::surface(corners, dbm::FrictionCone::typeA(mu, 4));
}

Eigen::Matrix3d rotationY(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Flat double support: feet 0.2 m apart, mu = 0.5.
dbm::Stance flatFeet() {
  dbm::Stance s;
  const dbm::Contact foot = sole(0.5);
  s.add("left_foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.1, 0));
  s.add("right_foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, -0.1, 0));
  return s;
}

// The paper's section 5.2 situation, in this geometry: the ground is a 45-degree slope rising
// along +x (the plane z = x), both feet on it (soles' z axes along its normal (-1, 0, 1)/sqrt 2,
// mu = 0.8 < tan 45 = 1, so the feet alone slide down); a horizontal ledge at z = 0.9 m, 0.45 m
// ahead of the feet, takes both hands as point contacts at y = +-0.3 m. The left hand has
// mu = 1.0; the right hand rests on a slippery patch (mu = rightHandMu, 0.2 in the tests). The
// CoM is at (0.15, 0, 0.75), leaning towards the ledge. The hands' friction on the ledge must
// supply the uphill force the feet cannot: the left hand alone can (lifting the right hand is
// feasible), the right hand alone on its patch cannot (lifting the left hand is not).
dbm::Stance slopeWithLedge(bool hands, double rightHandMu = 1.0) {
  dbm::Stance s;
  const dbm::Contact foot = sole(0.8);
  const Eigen::Matrix3d onSlope = rotationY(-kPi / 4);
  s.add("left_foot", foot, onSlope, Eigen::Vector3d(0, 0.1, 0));
  s.add("right_foot", foot, onSlope, Eigen::Vector3d(0, -0.1, 0));
  if (hands) {
    s.add("left_hand", dbm::Contact::point(dbm::FrictionCone::typeA(1.0, 4)), Eigen::Matrix3d::Identity(),
          Eigen::Vector3d(0.45, 0.3, 0.9));
    s.add("right_hand", dbm::Contact::point(dbm::FrictionCone::typeA(rightHandMu, 4)), Eigen::Matrix3d::Identity(),
          Eigen::Vector3d(0.45, -0.3, 0.9));
  }
  return s;
}

dbm::MotionDemand standing(const Eigen::Vector3d& com) {
  dbm::MotionDemand d;
  d.mass = 70.0;
  d.com = com;
  return d;
}

// The returned wrenches satisfy the program's constraints.
void requireValidWrenches(const dbm::Stance& stance, const dbm::MotionDemand& d, const dbm::MotionCheck& c) {
  const dbm::CompositeMatrix cm = stance.compositeMatrix();
  const Eigen::VectorXd& F = c.wrenches;
  CHECK((stance.contactMatrix(d.com) * F - d.requiredWrench()).lpNorm<Eigen::Infinity>() <= 1e-6);
  if (cm.E.rows() > 0) CHECK((cm.E * F).lpNorm<Eigen::Infinity>() <= 1e-6);
  CHECK((cm.Z * F).minCoeff() >= c.margin - 1e-6);
}

}  // namespace

TEST_CASE("flat double support: feasible at rest, not at 6 m/s^2 forward", "[feasibility]") {
  const dbm::Stance stance = flatFeet();
  dbm::MotionChecker checker(stance);
  dbm::MotionDemand d = standing(Eigen::Vector3d(0, 0, 0.9));
  const dbm::MotionCheck rest = checker.check(d);
  REQUIRE(rest.feasible);
  CHECK(rest.margin > 0);
  requireValidWrenches(stance, d, rest);
  // Both feet carry the weight between them.
  CHECK(rest.wrenches(2) + rest.wrenches(8) == Approx(70.0 * 9.81).epsilon(1e-9));

  d.com_acceleration = Eigen::Vector3d(6.0, 0, 0);
  const dbm::MotionCheck forward = checker.check(d);
  REQUIRE_FALSE(forward.feasible);
  CHECK(forward.margin < 0);
  requireValidWrenches(stance, d, forward);
}

TEST_CASE("slope stance of section 5.2: the hands make it feasible", "[feasibility]") {
  const dbm::MotionDemand d = standing(Eigen::Vector3d(0.15, 0, 0.75));
  CHECK_FALSE(dbm::checkMotion(slopeWithLedge(false), d).feasible);
  const dbm::MotionCheck both = dbm::checkMotion(slopeWithLedge(true), d);
  CHECK(both.feasible);
  requireValidWrenches(slopeWithLedge(true), d, both);

  SECTION("one hand on a mu = 0.2 patch: only that hand can be lifted") {
    const dbm::Stance patch = slopeWithLedge(true, 0.2);
    CHECK(dbm::checkMotion(patch, d).feasible);
    CHECK_FALSE(dbm::canBreak(patch, "left_hand", d));
    CHECK(dbm::canBreak(patch, "right_hand", d));
    // Breaking a contact in the checker is the same as removing it from the stance.
    dbm::MotionChecker checker(patch);
    for (const char* name : {"left_hand", "right_hand", "left_foot"}) {
      const dbm::MotionCheck broken = checker.checkWithout(patch.indexOf(name), d);
      const dbm::MotionCheck removed = dbm::checkMotion(patch.without(name), d);
      CHECK(broken.feasible == removed.feasible);
      CHECK(broken.margin == Approx(removed.margin).margin(1e-6));
    }
  }
}

TEST_CASE("CoM offset: the smallest shift that makes a motion feasible", "[feasibility]") {
  const dbm::Stance stance = flatFeet();
  dbm::MotionChecker checker(stance);
  SECTION("already feasible: no shift") {
    const dbm::ComOffset& off = checker.comOffset(standing(Eigen::Vector3d(0, 0, 0.9)));
    REQUIRE(off.feasible);
    CHECK(off.delta.norm() <= 1e-6);
  }
  SECTION("CoM beside the feet: move it back over the support") {
    const dbm::MotionDemand d = standing(Eigen::Vector3d(0.05, 0.5, 0.9));
    REQUIRE_FALSE(checker.check(d).feasible);
    const dbm::ComOffset off = checker.comOffset(d);
    REQUIRE(off.feasible);
    // Static balance: the CoM's ground projection must reach the support polygon, whose
    // nearest point is on the left foot's outer edge y = 0.15; x stays, z is free (no shift).
    CHECK(off.delta.x() == Approx(0.0).margin(1e-6));
    CHECK(off.delta.y() == Approx(-0.35).margin(1e-6));
    CHECK(off.delta.z() == Approx(0.0).margin(1e-6));
    dbm::MotionDemand moved = d;
    moved.com += off.delta;
    CHECK(checker.check(moved).margin >= -1e-6);
    moved.com = d.com + 0.99 * off.delta;
    CHECK_FALSE(checker.check(moved).feasible);
    SECTION("a box too small for the shift: no answer") {
      const dbm::ComOffset& boxed = checker.comOffset(d, Eigen::Vector3d::Constant(0.1));
      CHECK_FALSE(boxed.feasible);
      CHECK(boxed.delta.isZero());
    }
  }
}

TEST_CASE("feasibility: bad input throws std::invalid_argument", "[feasibility]") {
  const dbm::Stance stance = flatFeet();
  dbm::MotionChecker checker(stance);
  dbm::MotionDemand d = standing(Eigen::Vector3d(0, 0, 0.9));
  REQUIRE_THROWS_WITH(checker.canBreak("right_hand", d), Catch::Contains("no contact named 'right_hand'"));
  d.mass = 0;
  REQUIRE_THROWS_WITH(checker.check(d), Catch::Contains("mass must be finite and > 0, got 0"));
  d.mass = -70;
  REQUIRE_THROWS_AS(checker.check(d), std::invalid_argument);
  d = standing(Eigen::Vector3d(0, std::nan(""), 0.9));
  REQUIRE_THROWS_WITH(checker.check(d), Catch::Contains("com must be finite"));
  d = standing(Eigen::Vector3d(0, 0, 0.9));
  d.com_acceleration.x() = std::nan("");
  REQUIRE_THROWS_WITH(checker.comOffset(d), Catch::Contains("com_acceleration must be finite"));
  d = standing(Eigen::Vector3d(0, 0, 0.9));
  REQUIRE_THROWS_WITH(checker.comOffset(d, Eigen::Vector3d(0.1, -1, 0.1)), Catch::Contains("must be >= 0"));
  REQUIRE_THROWS_AS(checker.checkWithout(7, d), std::invalid_argument);
  REQUIRE_THROWS_WITH(dbm::MotionChecker(dbm::Stance()), Catch::Contains("no contacts"));
}

TEST_CASE("MotionChecker calls allocate no heap memory", "[feasibility][alloc]") {
  const dbm::Stance stance = slopeWithLedge(true, 0.2);
  dbm::MotionChecker checker(stance);
  dbm::MotionDemand d = standing(Eigen::Vector3d(0.15, 0, 0.75));
  checker.check(d);  // first calls size nothing new, but keep them out of the count anyway
  std::size_t allocations = 0;
  bool feasible = false, breakLeft = true, breakRight = false, offset = false;
  {
    dbm::test::AllocationScope scope;  // operator new and malloc
    d.com_acceleration.x() = 0.1;
    feasible = checker.check(d).feasible;
    breakLeft = checker.canBreak(2, d);
    breakRight = checker.canBreak(3, d);
    d.com.y() = 0.4;
    offset = checker.comOffset(d).feasible;
    allocations = scope.count();
  }
  CHECK(feasible);
  CHECK_FALSE(breakLeft);
  CHECK(breakRight);
  CHECK(offset);
  CHECK(allocations == 0);
}

namespace {

// The margin LP as stated, over (F, t) with the equalities G_C F = w, Ebar F = 0, solved cold
// by a fresh QPSolver: the reference for the checker's reduced form. broken >= 0 forces that
// contact's wrench to 0 and drops its rows.
dbm::MotionCheck fullMarginLp(const dbm::Stance& stance, const dbm::MotionDemand& d, int broken = -1) {
  const dbm::CompositeMatrix cm = stance.compositeMatrix();
  const int w = stance.wrenchSize(), nE = static_cast<int>(cm.E.rows()), nZ = static_cast<int>(cm.Z.rows());
  const double inf = std::numeric_limits<double>::infinity();
  const dbm::Vector6d wrench = d.requiredWrench();
  const double cap = std::max(1.0, wrench.head<3>().norm());
  dbm::QPProblem lp(w + 1, 6 + nE, nZ);  // H = 0; no upper sides, no bounds but t's
  lp.g(w) = -1.0;
  lp.A.topLeftCorner(6, w) = stance.contactMatrix(d.com);
  if (nE > 0) lp.A.block(6, 0, nE, w) = cm.E;
  lp.b.head<6>() = wrench;
  lp.C << cm.Z, -Eigen::VectorXd::Ones(nZ);
  lp.lower.setZero();
  lp.ub(w) = cap;
  if (broken >= 0) {
    const dbm::StanceRows rows = stance.rowRange(broken);
    lp.lower.segment(rows.inequality_offset, rows.inequality_count).setConstant(-inf);
    lp.lb.segment(rows.wrench_offset, rows.wrench_size).setZero();
    lp.ub.segment(rows.wrench_offset, rows.wrench_size).setZero();
  }
  dbm::QPSettings settings;
  settings.least_violation = false;
  dbm::QPSolver solver(w + 1, 6 + nE, nZ, settings);
  const dbm::QPResult& r = solver.solve(lp, dbm::QPChange::All);
  dbm::MotionCheck out;
  out.status = r.status;
  out.wrenches = r.x.head(w);
  out.margin = r.status == dbm::QPStatus::Optimal ? r.x(w) : -inf;
  out.feasible = out.margin >= -1e-9 * cap;
  return out;
}

dbm::Stance randomStance(std::mt19937& rng) {
  std::uniform_int_distribution<int> count(1, 4), kind(0, 2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), tilt(0.0, kPi / 3), height(0.0, 0.8), spot(-0.1, 0.1);
  dbm::Stance s;
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    dbm::Contact c = dbm::test::randomSurface(rng);
    const int k = kind(rng);
    if (k == 1) {
      c = dbm::Contact::line({spot(rng), spot(rng)}, {spot(rng) + 0.12, spot(rng)}, dbm::test::randomCone(rng),
                             dbm::test::randomReference(rng));
    } else if (k == 2) {
      c = dbm::Contact::point(dbm::test::randomCone(rng), {spot(rng), spot(rng)}, dbm::test::randomReference(rng));
    }
    // Normals within 60 degrees of vertical, contacts spread around the origin.
    const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt(rng), axis).toRotationMatrix();
    s.add("c" + std::to_string(i), c, R, Eigen::Vector3d(0.4 * unit(rng), 0.4 * unit(rng), height(rng)));
  }
  return s;
}

void requireSameCheck(const dbm::MotionCheck& got, const dbm::MotionCheck& ref, const dbm::Stance& stance,
                      const dbm::MotionDemand& d, int broken) {
  const double scale = std::max(1.0, d.requiredWrench().head<3>().norm());
  REQUIRE(ref.status != dbm::QPStatus::MaxIterations);
  if (ref.status == dbm::QPStatus::Infeasible) {
    CHECK(got.status == dbm::QPStatus::Infeasible);
    CHECK(got.margin == -std::numeric_limits<double>::infinity());
    CHECK_FALSE(got.feasible);
    return;
  }
  REQUIRE(got.status == dbm::QPStatus::Optimal);
  CHECK(std::abs(got.margin - ref.margin) <= 1e-6 * scale);
  if (std::abs(ref.margin) > 1e-6 * scale) CHECK(got.feasible == ref.feasible);
  // The wrenches achieve the margin and the demand, with the broken contact's at zero.
  const dbm::CompositeMatrix cm = stance.compositeMatrix();
  const Eigen::VectorXd& F = got.wrenches;
  CHECK((stance.contactMatrix(d.com) * F - d.requiredWrench()).lpNorm<Eigen::Infinity>() <= 1e-6 * scale);
  if (cm.E.rows() > 0) CHECK((cm.E * F).lpNorm<Eigen::Infinity>() <= 1e-6 * scale);
  for (int k = 0; k < stance.contactCount(); ++k) {
    const dbm::StanceRows rows = stance.rowRange(k);
    if (k == broken) {
      CHECK(F.segment(rows.wrench_offset, rows.wrench_size).isZero());
    } else {
      const Eigen::VectorXd zf = cm.Z.middleRows(rows.inequality_offset, rows.inequality_count) * F;
      CHECK(zf.minCoeff() >= got.margin - 1e-6 * scale);
    }
  }
}

}  // namespace

TEST_CASE("reduced margin LP: same margin as the full LP on random stances and demand sequences", "[feasibility]") {
  // One checker per stance through a sequence of demands: repeats and small drifts (the
  // previous active set stays optimal), jumps and CoM moves (it does not), broken contacts and
  // cold restarts; every answer against the LP over (F, t) solved from scratch.
  std::mt19937 rng(20260214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), mass(20.0, 100.0);
  int feasible = 0, infeasible = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const dbm::Stance stance = randomStance(rng);
    dbm::MotionChecker checker(stance);
    dbm::MotionDemand d;
    d.mass = mass(rng);
    d.com = Eigen::Vector3d(0.2 * unit(rng), 0.2 * unit(rng), 0.85 + 0.35 * unit(rng));
    for (int step = 0; step < 40; ++step) {
      const int what = step % 8;
      if (what == 0 || what == 5) {  // a jump
        d.com_acceleration = 2.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        d.angular_momentum_rate = 5.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      } else if (what == 3) {  // the CoM moves
        d.com += 0.05 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      } else if (what != 2) {  // a drift (what == 2: the same demand again)
        d.com_acceleration += 0.01 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        d.angular_momentum_rate += 0.02 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      }
      if (step == 20) checker.resetWarmStart();
      INFO("trial " << trial << ", step " << step);
      const dbm::MotionCheck ref = fullMarginLp(stance, d);
      requireSameCheck(checker.check(d), ref, stance, d, -1);
      (ref.status == dbm::QPStatus::Infeasible ? unreachable : ref.feasible ? feasible : infeasible)++;
      if (stance.contactCount() > 1 && what == 6) {
        std::uniform_int_distribution<int> pick(0, stance.contactCount() - 1);
        const int broken = pick(rng);
        requireSameCheck(checker.checkWithout(broken, d), fullMarginLp(stance, d, broken), stance, d, broken);
        requireSameCheck(checker.checkWithout(broken, d), fullMarginLp(stance, d, broken), stance, d, broken);
      }
    }
  }
  // The draws cover all three outcomes.
  CHECK(feasible > 50);
  CHECK(infeasible > 50);
  CHECK(unreachable > 50);
}
