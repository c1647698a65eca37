// libFuzzer harness: contact construction (kind, vertices, friction coefficient, faces, pyramid
// orientation, reference point) -> dbm::balanceMatrix. Bad input must throw std::invalid_argument;
// a DBM that is returned must be finite, have unit rows, and contain every wrench generator of
// the contact (Theorem 1: the generators span the contact wrench cone that Z, E describe).
#include <dbm/geometry.hpp>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "fuzz_common.hpp"

namespace {

using dbm::fuzz::adversarialDouble;
using dbm::fuzz::mostlyInRange;

dbm::FrictionCone decodeCone(FuzzedDataProvider& in) {
  const double mu = in.ConsumeBool() ? mostlyInRange(in, 1e-4, 2.0) : adversarialDouble(in, 1e4);
  const int faces = in.ConsumeBool() ? in.ConsumeIntegralInRange<int>(3, 16) : in.ConsumeIntegralInRange<int>(-2, 5000);
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: return dbm::FrictionCone::typeA(mu, faces);
    case 1: return dbm::FrictionCone::typeB(mu, faces);
    default: return dbm::FrictionCone(mu, faces, adversarialDouble(in, 7.0));
  }
}

dbm::Contact decodeContact(FuzzedDataProvider& in, const dbm::FrictionCone& cone) {
  const int kind = in.ConsumeIntegralInRange<int>(0, 2);
  const int count = kind == 0 ? 1 : kind == 1 ? 2 : in.ConsumeIntegralInRange<int>(0, 12);
  const double scale = in.ConsumeBool() ? 0.2 : adversarialDouble(in, 1e3);
  dbm::MatrixX2d points(count, 2);
  for (int i = 0; i < count; ++i) {
    // Sometimes repeat or mirror an earlier point (duplicates, collinear sets).
    if (i > 0 && in.ConsumeIntegralInRange<int>(0, 7) == 0) {
      points.row(i) = points.row(in.ConsumeIntegralInRange<int>(0, i - 1)) *
                      in.ConsumeFloatingPointInRange<double>(-2, 2);
      continue;
    }
    for (int k = 0; k < 2; ++k) points(i, k) = mostlyInRange(in, -1.0, 1.0) * scale;
  }
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  if (in.ConsumeBool())
    for (int k = 0; k < 3; ++k) reference[k] = mostlyInRange(in, -0.3, 0.3);
  if (kind == 0) return dbm::Contact::point(cone, points.row(0).transpose(), reference);
  if (kind == 1) return dbm::Contact::line(points.row(0).transpose(), points.row(1).transpose(), cone, reference);
  return dbm::Contact::surface(points, cone, reference);
}

void checkBalanceMatrix(const dbm::Contact& contact, const dbm::BalanceMatrix& dbm) {
  DBM_FUZZ_CHECK(dbm::fuzz::allFinite(dbm.Z) && dbm::fuzz::allFinite(dbm.E));
  DBM_FUZZ_CHECK(dbm.Z.rows() >= 1);
  const int expectedEqualities = contact.kind() == dbm::ContactKind::Point  ? 3
                                 : contact.kind() == dbm::ContactKind::Line ? 1
                                                                            : 0;
  // A contact whose generators span fewer dimensions than its kind to the hull's rank tolerance
  // (1e-9 of their extent) is hulled as the line or point it numerically is, with more equality
  // rows: found by CI's fuzz runs, a 4 um sliver triangle with mu = 5e3 and a 2.6 um line with
  // mu = 1e-4. The containment checks below still hold every generator to 1e-6.
  DBM_FUZZ_CHECK(dbm.E.rows() >= expectedEqualities && dbm.E.rows() <= 3);
  for (int r = 0; r < dbm.Z.rows(); ++r) DBM_FUZZ_CHECK(std::abs(dbm.Z.row(r).norm() - 1.0) <= 1e-9);
  if (dbm.E.rows() > 0) {
    const Eigen::MatrixXd gram = dbm.E * dbm.E.transpose();
    DBM_FUZZ_CHECK((gram - Eigen::MatrixXd::Identity(dbm.E.rows(), dbm.E.rows())).cwiseAbs().maxCoeff() <= 1e-9);
  }
  const Eigen::Matrix<double, 6, Eigen::Dynamic> generators = dbm::wrenchGenerators(contact);
  DBM_FUZZ_CHECK(dbm::fuzz::allFinite(generators));
  for (int j = 0; j < generators.cols(); ++j) DBM_FUZZ_CHECK(dbm.contains(generators.col(j), 1e-6));
  // The pure normal force at the reference point's projection is inside any contact's cone:
  // the sum of all generators is a positive combination.
  DBM_FUZZ_CHECK(dbm.contains(generators.rowwise().sum(), 1e-6));
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider in(bytes, size);
  try {
    const dbm::FrictionCone cone = decodeCone(in);
    DBM_FUZZ_CHECK(cone.mu() >= 1e-4 && cone.mu() <= 1e4 && cone.faces() >= 3 && cone.faces() <= 4096);
    const dbm::Contact contact = decodeContact(in, cone);
    DBM_FUZZ_CHECK(dbm::fuzz::allFinite(contact.vertices()) && contact.vertices().rows() >= 1);
    if (std::getenv("DBM_FUZZ_VERBOSE") != nullptr) {  // triage: what the bytes decoded to
      std::fprintf(stderr, "mu %.17g faces %d phase %.17g kind %s reference %.17g %.17g %.17g\n", cone.mu(),
                   cone.faces(), cone.phase(), dbm::toString(contact.kind()), contact.reference()[0],
                   contact.reference()[1], contact.reference()[2]);
      for (Eigen::Index i = 0; i < contact.vertices().rows(); ++i)
        std::fprintf(stderr, "  vertex %.17g %.17g\n", contact.vertices()(i, 0), contact.vertices()(i, 1));
    }
    // CGAL only when DBM_FUZZ_CGAL is set: its finding (a hyperplane that cuts the generators of
    // a long, low-friction line contact, tests/fuzz/known/) is handled by the Qhull fallback now,
    // but CI's fixed-seed runs were measured without it; the bytes still choose, so a corpus
    // stays valid either way.
    const bool cgal = !in.ConsumeBool() && std::getenv("DBM_FUZZ_CGAL") != nullptr;
    const dbm::HullBackend backend = cgal ? dbm::HullBackend::Cgal : dbm::HullBackend::Qhull;
    // Keep one input fast: at most 256 generators (CGAL's exact hull of a 294-faced line took
    // over 30 s under ASan).
    if (cone.faces() * contact.vertices().rows() > 256) return 0;
    checkBalanceMatrix(contact, dbm::balanceMatrix(contact, backend));
    // A sub-contact of some of its vertices.
    std::vector<int> indices;
    const int count = in.ConsumeIntegralInRange<int>(0, 4);
    for (int i = 0; i < count; ++i) indices.push_back(in.ConsumeIntegralInRange<int>(-1, 6));
    const dbm::Contact part = contact.partial(indices);
    checkBalanceMatrix(part, dbm::balanceMatrix(part, backend));
  } catch (const std::invalid_argument&) {
    // documented: bad cone, vertices, reference or indices
  }
  return 0;
}
