// libFuzzer harness: dbm::control::WholeBodyController ticks on the built-in humanoid with a
// decoded contact set (soles, hands, partial soles, odd friction), task targets and gains, and
// random states (q, v), sometimes adversarial. Bad input must throw std::invalid_argument; a
// tick that returns must give finite values that satisfy level 0 (the equations of motion and
// the contact constraints) and, where it reports the torque-limit and contact-stability levels
// satisfied, the limits and the composite DBM.
#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>
#include <dbm/geometry.hpp>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_common.hpp"

namespace {

using dbm::fuzz::adversarialDouble;
using dbm::fuzz::mostlyInRange;
namespace control = dbm::control;

const dbm::Model& humanoid() {
  static const dbm::Model kModel = dbm::Model::humanoid();
  return kModel;
}

// Knees and elbows bent, soles near z = 0 (as the controller tests' standing configuration).
const Eigen::VectorXd& standing() {
  static const Eigen::VectorXd kStanding = [] {
    const dbm::Model& model = humanoid();
    Eigen::VectorXd config = dbm::neutralConfiguration(model);
    for (const std::string side : {"left", "right"}) {
      config[model.jointQIndex(side + "_hip_pitch")] = -0.3;
      config[model.jointQIndex(side + "_knee")] = 0.6;
      config[model.jointQIndex(side + "_ankle_pitch")] = -0.3;
      config[model.jointQIndex(side + "_shoulder_pitch")] = -0.4;
      config[model.jointQIndex(side + "_elbow")] = -0.8;
    }
    dbm::Data data(model);
    dbm::forwardKinematics(model, data, config);
    config[2] = -dbm::getFramePlacement(model, data, model.frameId("left_sole")).translation.z();
    return config;
  }();
  return kStanding;
}

dbm::FrictionCone decodeCone(FuzzedDataProvider& in) {
  const double mu = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? (in.ConsumeBool() ? 1e-3 : 1e3)
                                                              : mostlyInRange(in, 0.1, 1.5, 32);
  return dbm::FrictionCone::typeA(mu, in.ConsumeIntegralInRange<int>(3, 8));
}

void addContacts(FuzzedDataProvider& in, control::WholeBodyController& ctrl) {
  const dbm::Model& model = ctrl.model();
  const unsigned mask = in.ConsumeIntegral<std::uint8_t>();
  for (const char* sole : {"left_sole", "right_sole"}) {
    if (!(mask & (sole[0] == 'l' ? 1u : 2u))) continue;
    const dbm::Contact full = dbm::Contact::fromSite(model.contactSite(sole), decodeCone(in));
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
      case 0: ctrl.addContact(sole, full.partial({0, 1})); break;                                  // an edge
      case 1: ctrl.addContact(sole, full.partial({in.ConsumeIntegralInRange<int>(0, 4)})); break;  // a corner
      default: ctrl.addContact(sole, full);
    }
  }
  Eigen::Matrix3d wall;
  wall << 0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0;
  for (const char* hand : {"left_hand_contact", "right_hand_contact"}) {
    if (!(mask & (hand[0] == 'l' ? 4u : 8u))) continue;
    std::optional<Eigen::Matrix3d> rotation;
    if (in.ConsumeBool()) rotation = wall;
    if (in.ConsumeIntegralInRange<int>(0, 7) == 0) {  // any matrix: mostly not a rotation
      Eigen::Matrix3d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = mostlyInRange(in, -1.0, 1.0, 4);
      rotation = R;
    }
    ctrl.addContact(hand, dbm::Contact::point(decodeCone(in)), rotation);
  }
  if (mask & 16u) {  // a tiny (1 mm) polygon under the pelvis's frame
    dbm::MatrixX2d square(4, 2);
    square << 0.0, 0.0, 1e-3, 0.0, 1e-3, 1e-3, 0.0, 1e-3;
    ctrl.addContact("pelvis", dbm::Contact::surface(square, decodeCone(in)));
  }
}

std::vector<control::Level> decodeTasks(FuzzedDataProvider& in, const dbm::Model& model) {
  control::TorqueLimits limits;
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: limits.limit = Eigen::VectorXd::Constant(1, mostlyInRange(in, 0.0, 200.0)); break;
    case 1:
      limits.limit = Eigen::VectorXd::Constant(model.nv - 6, 150.0);
      limits.limit[in.ConsumeIntegralInRange<int>(0, model.nv - 7)] = 0.0;  // a failed motor
      break;
    default: break;  // the model's effort limits
  }
  control::ComTask com;
  com.kp = mostlyInRange(in, 0.0, 100.0);
  com.kd = mostlyInRange(in, 0.0, 30.0);
  for (int k = 0; k < 3; ++k) com.target[k] = mostlyInRange(in, -0.2, 0.2) + (k == 2 ? 0.9 : 0.0);
  for (int k = 0; k < 3; ++k) com.acceleration[k] = mostlyInRange(in, -5.0, 5.0);
  control::FrameTask hand;
  hand.frame = "left_hand_contact";
  hand.mask = static_cast<control::FrameMask>(in.ConsumeIntegralInRange<int>(0, 2));
  hand.acceleration = Eigen::VectorXd::Zero(hand.mask == control::FrameMask::Full ? 6 : 3);
  for (Eigen::Index k = 0; k < hand.acceleration.size(); ++k) hand.acceleration[k] = mostlyInRange(in, -5.0, 5.0);
  control::OrientationTask trunk;
  trunk.frame = "pelvis";
  trunk.kp = mostlyInRange(in, 0.0, 200.0);
  trunk.kd = mostlyInRange(in, 0.0, 40.0);
  control::PostureTask posture;
  posture.target = standing();
  posture.kp = mostlyInRange(in, 0.0, 100.0);
  posture.kd = mostlyInRange(in, 0.0, 30.0);
  control::JointLimits jointLimits;
  jointLimits.horizon = mostlyInRange(in, 0.001, 0.2);
  std::vector<control::Level> levels{limits, control::ContactStability{}};
  if (in.ConsumeBool()) levels.emplace_back(jointLimits);
  if (in.ConsumeBool())
    levels.emplace_back(control::Level{com, hand});
  else {
    levels.emplace_back(com);
    levels.emplace_back(hand);
  }
  levels.emplace_back(trunk);
  levels.emplace_back(posture);
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {  // a contact's wrench, last; maybe a contact not there
    static const char* const contacts[] = {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact",
                                           "pelvis"};
    control::ContactWrenchTask wrench;
    wrench.contact = contacts[in.ConsumeIntegralInRange<int>(0, 4)];
    wrench.wrench = Eigen::VectorXd::Zero(in.ConsumeBool() ? 6 : 3);
    for (Eigen::Index k = 0; k < wrench.wrench.size(); ++k) wrench.wrench[k] = mostlyInRange(in, -300.0, 300.0);
    levels.emplace_back(wrench);
  }
  return levels;
}

void decodeState(FuzzedDataProvider& in, const dbm::Model& model, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  q = standing();
  const double spread = in.ConsumeFloatingPointInRange<double>(0.0, 1.0);
  for (int i = 7; i < model.nq; ++i)
    q[i] = std::min(std::max(q[i] + spread * mostlyInRange(in, -1.0, 1.0, 64), model.lower_position_limit[i]),
                    model.upper_position_limit[i]);
  if (in.ConsumeBool()) {  // a random base orientation and position
    Eigen::Vector4d quaternion;
    for (int k = 0; k < 4; ++k) quaternion[k] = in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
    if (quaternion.norm() > 1e-3) q.segment<4>(3) = quaternion.normalized();
    for (int k = 0; k < 3; ++k) q[k] += mostlyInRange(in, -1.0, 1.0, 64);
  }
  if (in.ConsumeIntegralInRange<int>(0, 31) == 0)
    q[in.ConsumeIntegralInRange<int>(0, model.nq - 1)] = adversarialDouble(in);
  v.setZero(model.nv);
  const double speed = in.ConsumeBool() ? 1.0 : 20.0;
  for (int i = 0; i < model.nv; ++i) v[i] = mostlyInRange(in, -speed, speed, 256);
}

void checkOutput(control::WholeBodyController& ctrl, const control::ControlOutput& out, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& v, bool budgeted) {
  const int levelCount = static_cast<int>(ctrl.levels().size());
  DBM_FUZZ_CHECK(out.tau.size() == ctrl.torqueSize() && out.qdd.size() == ctrl.accelerationSize());
  DBM_FUZZ_CHECK(out.wrenches.size() == ctrl.wrenchSize());
  DBM_FUZZ_CHECK(dbm::fuzz::allFinite(out.x) && dbm::fuzz::allFinite(out.tau) && dbm::fuzz::allFinite(out.qdd) &&
                 dbm::fuzz::allFinite(out.wrenches));
  DBM_FUZZ_CHECK(static_cast<int>(out.levels.size()) == levelCount);
  DBM_FUZZ_CHECK(out.levels_solved <= levelCount && (budgeted || out.levels_solved == levelCount));
  if (std::getenv("DBM_FUZZ_VERBOSE") != nullptr) {  // triage
    std::fprintf(stderr, "|q| %g |v| %g |x| %g contacts %d\n", q.cwiseAbs().maxCoeff(), v.cwiseAbs().maxCoeff(),
                 out.x.cwiseAbs().maxCoeff(), ctrl.stance().contactCount());
    const std::vector<control::HierarchyLevel> levels = ctrl.hierarchy(q, v);
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const control::HierarchyLevel& l = levels[k];
      std::fprintf(stderr, "level %s: residual %g |b| %g |A| %g |C| %g\n", l.name.c_str(),
                   k == 0 ? 0.0 : out.levels[k - 1].residual, l.b.size() ? l.b.cwiseAbs().maxCoeff() : 0.0,
                   l.A.size() ? l.A.cwiseAbs().maxCoeff() : 0.0, l.C.size() ? l.C.cwiseAbs().maxCoeff() : 0.0);
    }
  }
  // Residuals are squared norms: they may overflow to +inf when a level's targets (or the state)
  // reach 1e150 and beyond, but never be NaN or negative, and must be finite for moderate data.
  const std::vector<control::HierarchyLevel> problem = ctrl.hierarchy(q, v);
  const auto moderate = [](const Eigen::VectorXd& values) {
    for (Eigen::Index i = 0; i < values.size(); ++i)
      if (std::isfinite(values[i]) && std::abs(values[i]) > 1e100) return false;
    return true;
  };
  for (int k = 0; k < levelCount; ++k) {
    const double residual = out.levels[k].residual;
    DBM_FUZZ_CHECK(!std::isnan(residual) && residual >= 0.0);
    const control::HierarchyLevel& level = problem[k + 1];
    if (moderate(level.b) && moderate(level.lower) && moderate(level.upper) && moderate(out.x))
      DBM_FUZZ_CHECK(std::isfinite(residual));
  }
  // Level 0, from the problem's own matrices: the answer satisfies it to rounding, or, when
  // redundant contacts make it inconsistent (J rank-deficient with J qdd = -Jdot v unreachable:
  // found by this session's CI fuzz run, rank 56 of 57 rows), reaches its least-squares optimum,
  // here from Eigen's complete orthogonal decomposition (not the controller's QR path).
  const control::HierarchyLevel& zero = problem.front();
  const double scale = 1.0 + zero.b.cwiseAbs().maxCoeff() + zero.A.cwiseAbs().maxCoeff() * out.x.cwiseAbs().maxCoeff();
  const double physics = (zero.A * out.x - zero.b).norm();
  if (physics > 1e-6 * scale) {
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(zero.A);
    const double best = (zero.A * cod.solve(zero.b) - zero.b).norm();
    DBM_FUZZ_CHECK(physics <= best + 1e-6 * scale);
  }
  // Torque limits (level 1) and contact stability (level 2), when reported satisfied: a residual
  // below satisfied_tolerance (1e-8) leaves each row at most 1e-4 outside its bounds.
  for (int k = 0; k < 2; ++k) {
    if (!out.levels[k].satisfied) continue;
    const control::HierarchyLevel& level = problem[k + 1];
    if (level.C.rows() == 0) continue;
    const Eigen::VectorXd cx = level.C * out.x;
    const double tol = 1e-4 + 1e-9 * (1.0 + cx.cwiseAbs().maxCoeff());
    DBM_FUZZ_CHECK((level.lower - cx).maxCoeff() <= tol && (cx - level.upper).maxCoeff() <= tol);
  }
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider in(bytes, size);
  const dbm::Model& model = humanoid();
  try {
    control::ControllerSettings settings;
    if (in.ConsumeIntegralInRange<int>(0, 7) == 0) settings.force_weight = adversarialDouble(in, 1.0);
    if (in.ConsumeIntegralInRange<int>(0, 7) == 0) settings.rank_tolerance = adversarialDouble(in, 1e-6);
    control::WholeBodyController ctrl(model, settings);
    addContacts(in, ctrl);
    ctrl.setTasks(decodeTasks(in, model));
    Eigen::VectorXd q, v;
    for (int tick = 0; tick < 3 && in.remaining_bytes() > 0; ++tick) {
      decodeState(in, model, q, v);
      try {
        if (in.ConsumeIntegralInRange<int>(0, 7) == 0) {
          const double budget = in.ConsumeBool() ? adversarialDouble(in, 1e-3) : 1e-6;
          checkOutput(ctrl, ctrl.compute(q, v, budget), q, v, true);
        } else {
          checkOutput(ctrl, ctrl.compute(q, v), q, v, false);
        }
      } catch (const std::invalid_argument&) {
        // documented: q or v of the wrong size or not finite, a bad time budget, a wrench task's
        // contact that is not there or of another wrench size
      }
      if (in.ConsumeIntegralInRange<int>(0, 3) == 0)
        ctrl.task<control::ComTask>("com").kp = mostlyInRange(in, -1.0, 50.0);
    }
  } catch (const std::invalid_argument&) {
    // documented: settings out of range, bad contacts, tasks
  }
  return 0;
}
