// libFuzzer harness: URDF text -> dbm::Model::fromUrdfString. Bad URDF must throw
// std::invalid_argument; a model that loads must be consistent and usable by the algorithms.
#include <dbm/dynamics.hpp>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider in(bytes, size);
  dbm::UrdfOptions options;
  options.floating_base = in.ConsumeBool();
  const std::string xml = in.ConsumeRemainingBytesAsString();
  dbm::Model model;
  try {
    model = dbm::Model::fromUrdfString(xml, options);
  } catch (const std::invalid_argument&) {
    return 0;  // documented: bad URDF
  }
  DBM_FUZZ_CHECK(model.finalized);
  DBM_FUZZ_CHECK(model.njoints >= 1 && model.nq >= 0 && model.nv >= 0 && model.nv <= model.nq);
  DBM_FUZZ_CHECK(static_cast<int>(model.parents.size()) == model.njoints);
  for (int i = 1; i < model.njoints; ++i) DBM_FUZZ_CHECK(model.parents[i] >= 0 && model.parents[i] < i);
  DBM_FUZZ_CHECK(model.lower_position_limit.size() == model.nq && model.upper_position_limit.size() == model.nq);
  DBM_FUZZ_CHECK(model.velocity_limit.size() == model.nv && model.effort_limit.size() == model.nv);
  DBM_FUZZ_CHECK(std::isfinite(model.total_mass) && model.total_mass >= 0.0);
  for (const dbm::Frame& frame : model.frames) DBM_FUZZ_CHECK(frame.joint >= 0 && frame.joint < model.njoints);
  for (const dbm::ContactSite& site : model.contact_sites) {
    DBM_FUZZ_CHECK(model.hasFrame(site.frame));
    DBM_FUZZ_CHECK(site.vertices.rows() >= 1 && dbm::fuzz::allFinite(site.vertices));
  }
  // The algorithms on the neutral configuration: a loaded model must not crash them.
  dbm::Data data(model);
  const Eigen::VectorXd q = dbm::neutralConfiguration(model);
  DBM_FUZZ_CHECK(q.size() == model.nq && dbm::fuzz::allFinite(q));
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv);
  dbm::forwardKinematics(model, data, q);
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) (void)dbm::getFramePlacement(model, data, f);
  if (model.total_mass > 0.0) (void)dbm::computeCenterOfMass(model, data, q);
  (void)dbm::rnea(model, data, q, v, v);
  (void)dbm::crba(model, data, q);
  return 0;
}
