// libFuzzer harness: stance assembly. Up to five contacts (shapes, cones, rotations from
// quaternions or raw matrices, positions) are added to a dbm::Stance; then moved, removed, and
// their composite DBM and contact matrix computed. Bad input must throw std::invalid_argument.
// Oracles: a wrench made of forces inside every contact's friction pyramids satisfies
// Zbar F >= 0 and Ebar F = 0, and G_C F is the total force and moment about the CoM computed
// directly from the placements.
#include <dbm/geometry.hpp>

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"

namespace {

using dbm::fuzz::adversarialDouble;
using dbm::fuzz::mostlyInRange;

dbm::Contact decodeContact(FuzzedDataProvider& in) {
  const dbm::FrictionCone cone(mostlyInRange(in, 0.05, 2.0), in.ConsumeIntegralInRange<int>(3, 8),
                               in.ConsumeFloatingPointInRange<double>(0.0, 1.0));
  const Eigen::Vector3d reference(mostlyInRange(in, -0.1, 0.1), mostlyInRange(in, -0.1, 0.1),
                                  in.ConsumeBool() ? 0.0 : mostlyInRange(in, -0.1, 0.1));
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return dbm::Contact::point(cone, Eigen::Vector2d(mostlyInRange(in, -0.1, 0.1), mostlyInRange(in, -0.1, 0.1)));
    case 1:
      return dbm::Contact::line(Eigen::Vector2d(mostlyInRange(in, -0.1, 0.1), mostlyInRange(in, -0.1, 0.1)),
                                Eigen::Vector2d(mostlyInRange(in, -0.1, 0.1), mostlyInRange(in, -0.1, 0.1)), cone,
                                reference);
    default: {
      dbm::MatrixX2d points(in.ConsumeIntegralInRange<int>(3, 6), 2);
      for (int i = 0; i < points.rows(); ++i)
        points.row(i) << mostlyInRange(in, -0.1, 0.1), mostlyInRange(in, -0.1, 0.1);
      return dbm::Contact::surface(points, cone, reference);
    }
  }
}

Eigen::Matrix3d decodeRotation(FuzzedDataProvider& in) {
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) {  // a raw matrix: mostly not a rotation
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = mostlyInRange(in, -1.0, 1.0, 4);
    return R;
  }
  Eigen::Quaterniond quaternion(in.ConsumeFloatingPointInRange<double>(-1, 1),
                                in.ConsumeFloatingPointInRange<double>(-1, 1),
                                in.ConsumeFloatingPointInRange<double>(-1, 1),
                                in.ConsumeFloatingPointInRange<double>(-1, 1));
  if (quaternion.norm() < 1e-3) return Eigen::Matrix3d::Identity();
  return quaternion.normalized().toRotationMatrix();
}

// A wrench of the contact (its frame) made of forces inside its friction pyramids.
dbm::Vector6d insideWrench(FuzzedDataProvider& in, const dbm::Contact& contact) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> generators = dbm::wrenchGenerators(contact);
  dbm::Vector6d w = dbm::Vector6d::Zero();
  for (int j = 0; j < generators.cols(); ++j)
    w += in.ConsumeFloatingPointInRange<double>(0.0, 10.0) * generators.col(j);
  return w;
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider in(bytes, size);
  try {
    dbm::Stance stance(in.ConsumeBool() ? dbm::HullBackend::Qhull : dbm::HullBackend::Cgal);
    const int count = in.ConsumeIntegralInRange<int>(1, 5);
    bool moderate = true;  // every position within 1e6: the matrices must then be finite
    for (int i = 0; i < count; ++i) {
      const dbm::Contact contact = decodeContact(in);
      const Eigen::Matrix3d R = decodeRotation(in);
      const double scale = in.ConsumeBool() ? 1.0 : 1e4;
      const Eigen::Vector3d p(mostlyInRange(in, -scale, scale), mostlyInRange(in, -scale, scale),
                              mostlyInRange(in, -scale, scale));
      const std::string name = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? "c0" : "c" + std::to_string(i);
      if (i > 0 && in.ConsumeIntegralInRange<int>(0, 3) == 0)
        stance.add(name, contact, stance.contact(0).dbm, R, p);  // a shared DBM, maybe of another shape
      else
        stance.add(name, contact, R, p);
      moderate = moderate && p.cwiseAbs().maxCoeff() <= 1e6;
    }
    if (in.ConsumeBool())
      stance.setPlacement(in.ConsumeIntegralInRange<int>(-1, count), decodeRotation(in),
                          Eigen::Vector3d(mostlyInRange(in, -1, 1), mostlyInRange(in, -1, 1),
                                          mostlyInRange(in, -1, 1)));
    if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
      const std::string name = "c" + std::to_string(in.ConsumeIntegralInRange<int>(0, count));
      stance = stance.without(name);
      if (stance.contactCount() == 0) return 0;
    }
    for (const dbm::PlacedContact& c : stance.contacts())
      moderate = moderate && c.position.cwiseAbs().maxCoeff() <= 1e6;

    const dbm::CompositeMatrix composite = stance.compositeMatrix();
    DBM_FUZZ_CHECK(composite.Z.rows() == stance.inequalityCount() && composite.Z.cols() == stance.wrenchSize());
    DBM_FUZZ_CHECK(composite.E.rows() == stance.equalityCount() && composite.E.cols() == stance.wrenchSize());
    const Eigen::Vector3d com(mostlyInRange(in, -2, 2), mostlyInRange(in, -2, 2), mostlyInRange(in, -2, 2));
    const Eigen::MatrixXd G = stance.contactMatrix(com);
    DBM_FUZZ_CHECK(G.rows() == 6 && G.cols() == stance.wrenchSize());
    if (!moderate || !com.allFinite()) return 0;
    DBM_FUZZ_CHECK(dbm::fuzz::allFinite(composite.Z) && dbm::fuzz::allFinite(composite.E) && dbm::fuzz::allFinite(G));

    // F_ext from forces inside each contact's pyramids (only when each contact's DBM is its own:
    // a shared DBM of another shape describes other wrenches).
    Eigen::VectorXd F = Eigen::VectorXd::Zero(stance.wrenchSize());
    dbm::Vector6d total = dbm::Vector6d::Zero();
    double magnitude = 1.0;
    for (int i = 0; i < stance.contactCount(); ++i) {
      const dbm::PlacedContact& c = stance.contact(i);
      const dbm::Vector6d local = insideWrench(in, c.contact);
      const Eigen::Vector3d force = c.rotation * local.head<3>();
      F.segment<3>(c.offset) = force;
      if (c.size == 6) F.segment<3>(c.offset + 3) = c.rotation * local.tail<3>();
      // About the CoM: the force at the reference point, plus the moment about it.
      const Eigen::Vector3d moment =
          (c.referencePoint() - com).cross(force) +
          (c.size == 6 ? Eigen::Vector3d(c.rotation * local.tail<3>()) : Eigen::Vector3d::Zero());
      total.head<3>() += force;
      total.tail<3>() += moment;
      magnitude = std::max(magnitude, local.norm() * (1.0 + c.referencePoint().norm() + com.norm()));
    }
    const Eigen::VectorXd residual = G * F - total;
    DBM_FUZZ_CHECK(residual.cwiseAbs().maxCoeff() <= 1e-9 * magnitude);
    bool ownShapes = true;
    for (const dbm::PlacedContact& c : stance.contacts()) {
      const dbm::BalanceMatrix own = dbm::balanceMatrix(c.contact, stance.backend());
      ownShapes = ownShapes && own.Z.rows() == c.dbm.Z.rows() && (own.Z - c.dbm.Z).cwiseAbs().maxCoeff() <= 1e-9;
    }
    if (ownShapes && stance.inequalityCount() > 0) {
      DBM_FUZZ_CHECK((composite.Z * F).minCoeff() >= -1e-7 * magnitude);
      if (stance.equalityCount() > 0) DBM_FUZZ_CHECK((composite.E * F).cwiseAbs().maxCoeff() <= 1e-7 * magnitude);
    }
  } catch (const std::invalid_argument&) {
    // documented: bad contact, name, rotation, position or index
  }
  return 0;
}
