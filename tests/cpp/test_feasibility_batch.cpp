// checkMotionBatch and balanceMatrices: answers against the documented single-call ones on the
// flat double support, and bad input (shapes, NaN, threads) named in std::invalid_argument.
// Agreement with the single calls on random data, across thread counts: tests/cpp/test_threads.cpp.
#include <catch2/catch.hpp>

#include <dbm/feasibility/motion_batch.hpp>
#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/geometry/balance_matrix.hpp>

#include <cmath>
#include <limits>

namespace {

dbm::Stance flatFeet() {
  dbm::MatrixX2d corners(4, 2);
  corners << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;
  const dbm::Contact foot = dbm::Contact::surface(corners, dbm::FrictionCone::typeA(0.5, 4));
  dbm::Stance s;
  s.add("left_foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.1, 0));
  s.add("right_foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, -0.1, 0));
  return s;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

}  // namespace

TEST_CASE("checkMotionBatch: rest is feasible, 6 m/s^2 forward is not (mu = 0.5)", "[feasibility]") {
  const dbm::Stance s = flatFeet();
  Eigen::MatrixXd coms(3, 3), accs = Eigen::MatrixXd::Zero(3, 3), ldots = Eigen::MatrixXd::Zero(3, 3);
  coms << 0, 0, 0.9, 0, 0, 0.9, 0.5, 0, 0.9;  // the third CoM is outside the support polygon
  accs(1, 0) = 6.0;                           // |a_x| / g = 0.61 > mu
  const dbm::MotionCheckBatch b = dbm::checkMotionBatch(s, 60.0, coms, accs, ldots);
  REQUIRE(b.feasible(0));
  REQUIRE_FALSE(b.feasible(1));
  REQUIRE_FALSE(b.feasible(2));
  REQUIRE(b.margin(0) > 0);
  REQUIRE(b.margin(1) < 0);
  REQUIRE(b.wrenches.rows() == 3);
  REQUIRE(b.wrenches.cols() == s.wrenchSize());
  // The rest wrench holds the weight: the forces sum to m g.
  REQUIRE(b.wrenches(0, 2) + b.wrenches(0, 8) == Approx(60.0 * 9.81).epsilon(1e-9));
  const dbm::MotionCheckBatch empty =
      dbm::checkMotionBatch(s, 60.0, Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3), Eigen::MatrixXd(0, 3));
  REQUIRE(empty.margin.size() == 0);
}

TEST_CASE("checkMotionBatch and balanceMatrices: bad input names the argument", "[feasibility]") {
  const dbm::Stance s = flatFeet();
  const Eigen::MatrixXd ok = Eigen::MatrixXd::Zero(2, 3);
  Eigen::MatrixXd nan = ok;
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  using Catch::Matchers::Contains;
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 60, Eigen::MatrixXd::Zero(2, 2), ok, ok); }),
               Contains("coms must be N x 3"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 60, ok, Eigen::MatrixXd::Zero(3, 3), ok); }),
               Contains("com_accelerations must be 2 x 3"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 60, ok, ok, nan); }),
               Contains("angular_momentum_rates must be finite") && Contains("(1, 2)"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 0, ok, ok, ok); }), Contains("mass"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 60, nan, ok, ok); }), Contains("coms must be finite"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 60, ok, ok, ok, Eigen::Vector3d(0, 0, std::nan(""))); }),
               Contains("gravity"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(s, 60, ok, ok, ok, Eigen::Vector3d(0, 0, -9.81), -1); }),
               Contains("threads must be >= 0"));
  REQUIRE_THAT(messageOf([&] { dbm::checkMotionBatch(dbm::Stance(), 60, ok, ok, ok); }), Contains("no contacts"));
  const std::vector<dbm::Contact> contacts{dbm::Contact::point(dbm::FrictionCone::typeA(0.5, 4))};
  REQUIRE_THAT(messageOf([&] { dbm::balanceMatrices(contacts, dbm::HullBackend::Qhull, -2); }),
               Contains("threads must be >= 0"));
  REQUIRE(dbm::balanceMatrices({}).empty());
}
