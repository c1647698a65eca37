// A controller loop on an installed dbm: the built-in humanoid stands on flat ground and sways
// its CoM sideways for 2 s at 1 kHz; every tick's accelerations are integrated (the simplest
// simulation, contacts held). Prints the tick times and the largest contact-wrench violation of
// the DBMs; exits with 1 when a contact wrench left its DBM or the CoM lost its target.
#include "standing_humanoid.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <vector>

int main() try {
  const dbm::Model model = dbm::Model::humanoid();
  Eigen::VectorXd q = standing::configuration(model);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv);
  standing::Scene scene;
  scene.hands = 0;  // both soles only
  dbm::control::WholeBodyController ctrl = standing::controller(model, q, scene);

  const double dt = 1e-3;
  const int ticks = 2000;
  dbm::Data data(model);
  const standing::ComSway sway{dbm::computeCenterOfMass(model, data, q), 0.03, 0.5};
  auto& com = ctrl.task<dbm::control::ComTask>("com");  // changed in place at every tick
  standing::Integrator integrator(model, dt);
  Eigen::MatrixXd Z, E;
  std::vector<double> tick_ms;
  tick_ms.reserve(ticks);
  double violation = 0.0, com_error = 0.0;

  for (int k = 0; k < ticks; ++k) {
    sway.apply(k * dt, com);
    const auto start = std::chrono::steady_clock::now();
    const dbm::control::ControlOutput& out = ctrl.compute(q, v);
    tick_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    violation = std::max(violation, standing::dbmViolation(ctrl.stance(), out.wrenches, Z, E));
    if (k >= 100) com_error = std::max(com_error, (dbm::computeCenterOfMass(model, data, q) - com.target).norm());
    integrator.step(out.qdd, q, v);
  }

  std::sort(tick_ms.begin(), tick_ms.end());
  const double median = tick_ms[ticks / 2], p99 = tick_ms[ticks * 99 / 100], worst = tick_ms.back();
  std::printf("controller_loop: %d ticks at 1 kHz; tick median %.3f ms, p99 %.3f ms, max %.3f ms\n", ticks, median, p99,
              worst);
  std::printf("controller_loop: largest DBM violation %.3g N, largest CoM error %.3f mm (after 0.1 s)\n", violation,
              1e3 * com_error);
  return violation <= 1e-6 && com_error < 3e-3 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "controller_loop: %s\n", e.what());
  return 1;
}
