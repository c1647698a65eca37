#include <catch2/catch.hpp>
#include <dbm/geometry/stance.hpp>
#include <dbm/geometry/yaw_torque.hpp>

#include <Eigen/Geometry>
#include <limits>
#include <random>

#include "alloc_counter.hpp"

using namespace dbm;

namespace {

MatrixX2d foot() {
  MatrixX2d v(4, 2);
  v << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;
  return v;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Two feet, a hand pushing on a wall (point) and a forearm edge (line), at random placements.
Stance fourContacts(std::mt19937& rng) {
  const FrictionCone cone = FrictionCone::typeA(0.7, 4);
  Stance s;
  s.add("left_foot", Contact::surface(foot(), cone), randomRotation(rng), {0.0, 0.1, 0.0});
  s.add("right_foot", Contact::surface(foot(), cone), randomRotation(rng), {0.05, -0.1, 0.02});
  s.add("hand", Contact::point(cone), randomRotation(rng), {0.4, 0.2, 1.1});
  s.add("forearm", Contact::line({0.1, 0.0}, {-0.1, 0.0}, cone, {0.0, 0.0, 0.0}), randomRotation(rng),
        {0.3, -0.3, 1.0});
  return s;
}

}  // namespace

TEST_CASE("F_ext layout and block sizes follow add() order", "[stance]") {
  std::mt19937 rng(5);
  const Stance s = fourContacts(rng);
  CHECK(s.wrenchSize() == 6 + 6 + 3 + 6);
  CHECK(s.contact(2).offset == 12);
  CHECK(s.contact(2).size == 3);
  CHECK(s.contact(3).offset == 15);
  CHECK(s.inequalityCount() == 16 + 16 + 4 + static_cast<int>(s.contact(3).dbm.Z.rows()));
  CHECK(s.equalityCount() == 1);
}

TEST_CASE("the composite DBM is each contact's DBM on its contact-frame wrench", "[stance]") {
  std::mt19937 rng(9);
  const Stance s = fourContacts(rng);
  const CompositeMatrix zbar = s.compositeMatrix();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // World wrenches made of valid local wrenches pass; each block equals Z diag(R^T, R^T).
  Eigen::VectorXd F(s.wrenchSize());
  for (const PlacedContact& c : s.contacts()) {
    const auto U = c.contact.cone().spanForm();
    Eigen::Vector3d fLocal = U * Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng));
    if (c.size == 3) {
      F.segment<3>(c.offset) = c.rotation * fLocal;
      continue;
    }
    // Put the force at the first contact point so it is valid for surface and line alike.
    const Eigen::Vector3d r = Eigen::Vector3d(c.contact.vertices()(0, 0), c.contact.vertices()(0, 1), 0) -
                              c.contact.reference();
    F.segment<3>(c.offset) = c.rotation * fLocal;
    F.segment<3>(c.offset + 3) = c.rotation * r.cross(fLocal);
  }
  CHECK((zbar.Z * F).minCoeff() > -1e-12);
  CHECK((zbar.E * F).cwiseAbs().maxCoeff() < 1e-12);
  int row = 0;
  for (const PlacedContact& c : s.contacts()) {
    if (c.size == 3) {
      CHECK((zbar.Z.block(row, c.offset, 4, 3) - c.contact.cone().faceForm() * c.rotation.transpose()).norm() < 1e-14);
      row += 4;
      continue;
    }
    const Eigen::Index k = c.dbm.Z.rows();
    CHECK((zbar.Z.block(row, c.offset, k, 3) - c.dbm.Z.leftCols<3>() * c.rotation.transpose()).norm() < 1e-14);
    CHECK((zbar.Z.block(row, c.offset + 3, k, 3) - c.dbm.Z.rightCols<3>() * c.rotation.transpose()).norm() < 1e-14);
    row += static_cast<int>(k);
  }
  // A wall contact whose normal is world +x: pushing along +x is fine, pulling is not.
  Stance wall;
  Eigen::Matrix3d R;
  R << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // contact z axis = world x
  wall.add("palm", Contact::point(FrictionCone::typeA(0.5, 4)), R, {1, 0, 1});
  const Eigen::MatrixXd Zw = wall.compositeMatrix().Z;
  CHECK((Zw * Eigen::Vector3d(1, 0, 0)).minCoeff() > 0);
  CHECK((Zw * Eigen::Vector3d(-1, 0, 0)).minCoeff() < 0);
  CHECK((Zw * Eigen::Vector3d(1, 0, 0.6)).minCoeff() < 0);  // slides: 0.6 > mu / sqrt(2) for type A m = 4
  CHECK((Zw * Eigen::Vector3d(1, 0, 0.3)).minCoeff() > 0);
}

TEST_CASE("G_C sums forces and their moments about the CoM", "[stance]") {
  std::mt19937 rng(13);
  const Stance s = fourContacts(rng);
  const Eigen::Vector3d com(0.02, 0.01, 0.9);
  const Eigen::MatrixXd G = s.contactMatrix(com);
  REQUIRE(G.rows() == 6);
  REQUIRE(G.cols() == s.wrenchSize());
  const Eigen::VectorXd F = Eigen::VectorXd::Random(s.wrenchSize());
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (const PlacedContact& c : s.contacts()) {
    const Eigen::Vector3d f = F.segment<3>(c.offset);
    force += f;
    moment += (c.referencePoint() - com).cross(f);
    if (c.size == 6) moment += F.segment<3>(c.offset + 3);
  }
  CHECK(((G * F).head<3>() - force).norm() < 1e-14);
  CHECK(((G * F).tail<3>() - moment).norm() < 1e-14);
}

TEST_CASE("composite and contact matrices allocate nothing into sized outputs", "[stance][alloc]") {
  std::mt19937 rng(17);
  const Stance s = fourContacts(rng);
  Eigen::MatrixXd Z(s.inequalityCount(), s.wrenchSize()), E(s.equalityCount(), s.wrenchSize()), G(6, s.wrenchSize());
  const Eigen::Vector3d com(0, 0, 0.9);
  test::AllocationScope scope;
  s.compositeMatrix(Z, E);
  s.contactMatrix(com, G);
  CHECK(scope.count() == 0);
}

TEST_CASE("stances reject bad placements and names", "[stance][bad-input]") {
  const Contact c = Contact::surface(foot(), FrictionCone::typeA(0.5, 4));
  Stance s;
  Eigen::Matrix3d reflection = Eigen::Matrix3d::Identity();
  reflection(2, 2) = -1;
  CHECK_THROWS_WITH(s.add("a", c, reflection, Eigen::Vector3d::Zero()), Catch::Contains("not a rotation"));
  CHECK_THROWS_AS(s.add("a", c, 2.0 * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), std::invalid_argument);
  Eigen::Matrix3d withNan = Eigen::Matrix3d::Identity();
  withNan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(s.add("a", c, withNan, Eigen::Vector3d::Zero()), std::invalid_argument);
  CHECK_THROWS_AS(s.add("a", c, Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(s.add("", c, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), std::invalid_argument);
  s.add("a", c, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  CHECK_THROWS_WITH(s.add("a", c, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), Catch::Contains("already"));
  CHECK_THROWS_WITH(s.indexOf("b"), Catch::Contains("'b'"));
  CHECK_THROWS_AS(s.without("b"), std::invalid_argument);
  CHECK(s.without("a").contactCount() == 0);
  CHECK_THROWS_AS(s.contactMatrix(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0)),
                  std::invalid_argument);
  // A DBM computed about another reference point does not fit the contact.
  const BalanceMatrix other =
      balanceMatrix(Contact::surface(foot(), FrictionCone::typeA(0.5, 4), Eigen::Vector3d(0.1, 0, 0)));
  CHECK_THROWS_WITH(s.add("b", c, other, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                    Catch::Contains("reference"));
}

TEST_CASE("the yaw-torque range is exactly what the DBM admits", "[yaw]") {
  const BalanceMatrix d = balanceMatrix(Contact::surface(foot(), FrictionCone::typeA(0.9, 8)));
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> x(-0.12, 0.12), y(-0.06, 0.06), f(-0.5, 0.5);
  int nonEmpty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector2d cop(x(rng), y(rng)), ft(f(rng), f(rng));
    const TorqueInterval t = yawTorqueRange(d, cop, ft, 1.0);
    const auto wrench = [&](double mz) {
      Vector6d w;
      w << ft, 1.0, cop.y(), -cop.x(), mz;
      return w;
    };
    if (t.empty) {
      // No torque works: scan a wide range.
      for (double tau = -0.5; tau <= 0.5; tau += 0.001) CHECK_FALSE(d.contains(wrench(tau)));
      continue;
    }
    ++nonEmpty;
    CHECK(d.contains(wrench(t.lower)));
    CHECK(d.contains(wrench(t.upper)));
    CHECK(d.contains(wrench(0.5 * (t.lower + t.upper))));
    CHECK_FALSE(d.contains(wrench(t.upper + 1e-6)));
    CHECK_FALSE(d.contains(wrench(t.lower - 1e-6)));
  }
  CHECK(nonEmpty > 50);
  // At the centre with no tangential force the range is symmetric.
  const TorqueInterval centre = yawTorqueRange(d, {0, 0}, {0, 0}, 1.0);
  CHECK(centre.upper == Approx(-centre.lower).epsilon(1e-9));
  CHECK_THROWS_AS(yawTorqueRange(d, {0, 0}, {0, 0}, -1.0), std::invalid_argument);
  // The torque about the normal through the CoP is a property of the contact, not of the point
  // its DBM takes moments about: Mz differs by the normal moment of F about the two points.
  const BalanceMatrix shifted =
      balanceMatrix(Contact::surface(foot(), FrictionCone::typeA(0.9, 8), Eigen::Vector3d(0.03, -0.01, 0.0)));
  for (const Eigen::Vector2d cop : {Eigen::Vector2d(0.05, 0.02), Eigen::Vector2d(-0.08, -0.03)}) {
    const Eigen::Vector2d ft(0.2, -0.1);
    const TorqueInterval a = yawTorqueRange(d, cop, ft, 1.0), b = yawTorqueRange(shifted, cop, ft, 1.0);
    REQUIRE_FALSE(a.empty);
    REQUIRE_FALSE(b.empty);
    const double shift = -(0.03 * ft.y() + 0.01 * ft.x());  // -(ref x F)_z with ref = (0.03, -0.01, 0)
    CHECK(a.lower + shift == Approx(b.lower).margin(1e-9));
    CHECK(a.upper + shift == Approx(b.upper).margin(1e-9));
  }
}

TEST_CASE("setPlacement moves a contact as a fresh stance would place it, without allocating", "[stance]") {
  std::mt19937 rng(11);
  Stance moved = fourContacts(rng);
  const Eigen::Matrix3d R = randomRotation(rng);
  const Eigen::Vector3d p(0.2, -0.4, 0.3);
  // The oracle: the same contacts added afresh with the hand at (R, p).
  Stance fresh;
  for (const PlacedContact& c : moved.contacts())
    fresh.add(c.name, c.contact, c.dbm, c.name == "hand" ? R : c.rotation, c.name == "hand" ? p : c.position);

  const Eigen::MatrixXd G0 = moved.contactMatrix({0.0, 0.0, 0.9});
  Eigen::MatrixXd Z = moved.compositeMatrix().Z, E = moved.compositeMatrix().E, G = G0;
  {
    test::AllocationScope scope;
    moved.setPlacement("hand", R, p);
    moved.compositeMatrix(Z, E);
    moved.contactMatrix({0.0, 0.0, 0.9}, G);
    CHECK(scope.count() == 0);
  }
  CHECK((Z - fresh.compositeMatrix().Z).cwiseAbs().maxCoeff() == 0.0);
  CHECK((E - fresh.compositeMatrix().E).cwiseAbs().maxCoeff() == 0.0);
  CHECK((G - fresh.contactMatrix({0.0, 0.0, 0.9})).cwiseAbs().maxCoeff() == 0.0);
  CHECK((G - G0).cwiseAbs().maxCoeff() > 0.1);  // the hand's moment arm did change

  CHECK_THROWS_WITH(moved.setPlacement(7, R, p), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(moved.setPlacement("knee", R, p), Catch::Contains("knee"));
  CHECK_THROWS_WITH(moved.setPlacement("hand", 2.0 * R, p), Catch::Contains("rotation of contact 'hand'"));
  CHECK_THROWS_WITH(moved.setPlacement("hand", R, Eigen::Vector3d(0.0, std::nan(""), 0.0)),
                    Catch::Contains("position of contact 'hand'"));
  Eigen::Matrix3d bad = R;
  bad(1, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(moved.setPlacement(0, bad, p), Catch::Contains("must be finite"));
  CHECK((moved.contact(2).position - p).norm() == 0.0);  // a rejected move leaves the contact where it was
}

TEST_CASE("rowRange gives each contact's slice of F_ext, Zbar and Ebar", "[stance]") {
  std::mt19937 rng(12);
  const Stance s = fourContacts(rng);
  const CompositeMatrix zbar = s.compositeMatrix();
  int wrench = 0, z = 0, e = 0;
  for (int i = 0; i < s.contactCount(); ++i) {
    const StanceRows r = s.rowRange(i);
    CHECK(r.wrench_offset == wrench);
    CHECK(r.inequality_offset == z);
    CHECK(r.equality_offset == e);
    const PlacedContact& c = s.contact(i);
    const bool point = c.contact.kind() == ContactKind::Point;
    CHECK(r.wrench_size == (point ? 3 : 6));
    CHECK(r.inequality_count == (point ? c.contact.cone().faces() : c.dbm.Z.rows()));
    CHECK(r.equality_count == (point ? 0 : c.dbm.E.rows()));
    // The block is exactly where the contact's rows are nonzero.
    const auto block = zbar.Z.block(r.inequality_offset, r.wrench_offset, r.inequality_count, r.wrench_size);
    CHECK(block.cwiseAbs().maxCoeff() > 0.0);
    const auto rows = zbar.Z.middleRows(r.inequality_offset, r.inequality_count);
    CHECK(rows.cwiseAbs().sum() == Approx(block.cwiseAbs().sum()));
    wrench += r.wrench_size;
    z += r.inequality_count;
    e += r.equality_count;
  }
  CHECK(wrench == s.wrenchSize());
  CHECK(z == s.inequalityCount());
  CHECK(e == s.equalityCount());
  CHECK_THROWS_WITH(s.rowRange(-1), Catch::Contains("out of range"));
}

TEST_CASE("Contact::fromSite gives the contact of a site's polygon", "[stance]") {
  const FrictionCone cone = FrictionCone::typeA(0.5, 4);
  ContactSite sole{"left_sole", "left_foot", foot()};
  const Contact surface = Contact::fromSite(sole, cone);
  CHECK(surface.kind() == ContactKind::Surface);
  CHECK(surface.vertices().rows() == 4);
  CHECK(surface.reference().norm() == 0.0);
  ContactSite hand{"hand", "hand_frame", MatrixX2d(1, 2)};
  hand.vertices << 0.01, -0.02;
  const Contact point = Contact::fromSite(hand, cone);
  CHECK(point.kind() == ContactKind::Point);
  CHECK(point.vertices().row(0) == hand.vertices.row(0));
  ContactSite edge{"edge", "f", foot().topRows(2)};
  CHECK(Contact::fromSite(edge, cone).kind() == ContactKind::Line);
  ContactSite empty{"nothing", "f", MatrixX2d(0, 2)};
  CHECK_THROWS_WITH(Contact::fromSite(empty, cone), Catch::Contains("nothing"));
}
