// Determinism: two fresh controllers given the same ticks (the same states, task targets and
// contact changes) return bit-identical answers, tick by tick. The closed loops of dynbal.sim rely
// on it (a run of `dynbal scenario` is repeatable); an uninitialised read, an unordered container
// iterated or a wall-clock limit in the tick would break it. The humanoid stands with both soles
// and the left hand on a wall, tracks a lateral CoM sinusoid, lets go of the hand at tick 15 and
// puts it back at tick 30 (the controller's rows, levels and cascade are reshaped twice); the
// levels are the benchmark's with a JointLimits level under the contact stability, as in dynbal.sim.
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "control_test_helpers.hpp"

using namespace dbm;
using dbm::control::WholeBodyController;

namespace {

constexpr int kTicks = 45, kRelease = 15, kRegrasp = 30;

struct Tick {
  Eigen::VectorXd tau, qdd, wrenches;
};

// The states come from `states` when given (a replay), else from integrating the controller's own
// accelerations (recorded into `record`); `nudge`: the base starts one ulp higher.
std::vector<Tick> run(const std::vector<Eigen::VectorXd>* states, std::vector<Eigen::VectorXd>* record,
                      bool nudge = false) {
  const Model& model = test::humanoidModel();
  WholeBodyController ctrl(model);
  test::addStandardContacts(ctrl, 3);
  std::vector<control::Level> levels = test::benchmarkTasks(model);
  control::JointLimits limits;  // the closed loops' level under the contact stability (dynbal.sim.loop)
  limits.horizon = 0.2;
  levels.insert(levels.begin() + 2, limits);
  ctrl.setTasks(levels);
  const double dt = 1e-3, amplitude = 0.02, omega = 2 * M_PI * 0.5;
  Eigen::VectorXd q = test::standingConfiguration(model), v = Eigen::VectorXd::Zero(model.nv);
  Data data(model);
  const Eigen::Vector3d c0 = computeCenterOfMass(model, data, q);
  if (nudge) q[2] = std::nextafter(q[2], 1.0);
  std::vector<Tick> out;
  for (int k = 0; k < kTicks; ++k) {
    if (k == kRelease) ctrl.removeContact("left_hand_contact");
    if (k == kRegrasp)
      ctrl.addContact("left_hand_contact", Contact::point(FrictionCone::typeA(0.8, 8)), test::wallRotation());
    auto& com = ctrl.task<control::ComTask>("com");
    const double t = k * dt;
    com.target = c0 + Eigen::Vector3d(0.0, amplitude * (1.0 - std::cos(omega * t)), 0.0);
    com.velocity = Eigen::Vector3d(0.0, amplitude * omega * std::sin(omega * t), 0.0);
    com.acceleration = Eigen::Vector3d(0.0, amplitude * omega * omega * std::cos(omega * t), 0.0);
    if (states != nullptr) {
      q = (*states)[2 * k];
      v = (*states)[2 * k + 1];
    } else if (record != nullptr) {
      record->push_back(q);
      record->push_back(v);
    }
    const control::ControlOutput& o = ctrl.compute(q, v);
    out.push_back({o.tau, o.qdd, o.wrenches});
    v += dt * o.qdd;
    q = integrate(model, q, dt * v);
  }
  return out;
}

bool bitwiseEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("two fresh controllers given the same ticks answer bit for bit alike", "[control][determinism]") {
  std::vector<Eigen::VectorXd> states;
  const std::vector<Tick> first = run(nullptr, &states);
  const std::vector<Tick> second = run(nullptr, nullptr);
  const std::vector<Tick> replay = run(&states, nullptr);
  REQUIRE(first.size() == static_cast<std::size_t>(kTicks));
  REQUIRE(states.size() == 2 * first.size());
  for (int k = 0; k < kTicks; ++k) {
    INFO("tick " << k);
    // the hand's wrench (3 values) is there before the release and after the regrasp only
    CHECK(first[k].wrenches.size() == (k >= kRelease && k < kRegrasp ? 12 : 15));
    CHECK(first[k].tau.allFinite());
    CHECK(bitwiseEqual(first[k].tau, second[k].tau));
    CHECK(bitwiseEqual(first[k].qdd, second[k].qdd));
    CHECK(bitwiseEqual(first[k].wrenches, second[k].wrenches));
    CHECK(bitwiseEqual(first[k].tau, replay[k].tau));
    CHECK(bitwiseEqual(first[k].wrenches, replay[k].wrenches));
  }
  // the comparison sees rounding: one ulp in the start state changes the torques' bits
  const std::vector<Tick> nudged = run(nullptr, nullptr, true);
  int differing = 0;
  for (int k = 0; k < kTicks; ++k) differing += bitwiseEqual(first[k].tau, nudged[k].tau) ? 0 : 1;
  CHECK(differing > 0);
}
