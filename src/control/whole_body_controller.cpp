// The public class: input checks, the order of one tick, and the output.
#include <dbm/control/whole_body_controller.hpp>

#include <dbm/dynamics/configuration.hpp>

#include <chrono>
#include <cmath>

#include "../common/validate.hpp"
#include "cascade.hpp"
#include "contact_set.hpp"
#include "level_zero.hpp"
#include "reduced_problem.hpp"
#include "robot_terms.hpp"
#include "task_rows.hpp"

namespace dbm::control {

using dbm::detail::fail;
using dbm::detail::show;

namespace {

void checkSettings(const ControllerSettings& s) {
  auto positive = [](double value, const char* name) {
    if (!std::isfinite(value) || !(value > 0.0))
      fail(std::string("ControllerSettings::") + name + " must be finite and > 0, got " + show(value));
  };
  if (!(s.satisfied_tolerance >= 0.0) || !std::isfinite(s.satisfied_tolerance))
    fail("ControllerSettings::satisfied_tolerance must be finite and >= 0, got " + show(s.satisfied_tolerance));
  positive(s.force_weight, "force_weight");
  positive(s.level_regularization, "level_regularization");
  positive(s.rank_tolerance, "rank_tolerance");
  if (s.rank_tolerance >= 1.0) fail("ControllerSettings::rank_tolerance must be < 1, got " + show(s.rank_tolerance));
  QPSolver(1, 0, 0, s.qp);  // throws for QP settings out of range
}

}  // namespace

class WholeBodyController::Impl {
 public:
  Impl(const Model& m, const ControllerSettings& s)
      : model(m), settings(s), terms(model), contacts(model, s.hull_backend) {}

  Model model;
  ControllerSettings settings;
  detail::RobotTerms terms;
  detail::ContactSet contacts;
  std::vector<Level> levels;
  detail::TaskRows rows;
  detail::LevelZero zero;
  detail::ReducedProblem reduced;
  detail::Cascade cascade;
  Eigen::MatrixXd Jbar;
  Eigen::VectorXd jbar_dot_v;
  ControlOutput output;
  bool shaped = false;         // rows, level 0 and output match the contacts and tasks
  int cascade_dimension = -1;  // the dimension of u the cascade's workspaces are for
  bool have_answer = false;    // output.x is the last tick's answer on the same shapes
  Eigen::VectorXd start;       // that answer's coordinates on this tick's basis

  void checkState(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const {
    checkConfiguration(model, q, "q");
    if (v.size() != model.nv) fail("v must have size nv = " + show(model.nv) + ", got " + show(v.size()));
    if (!v.allFinite()) dbm::detail::requireFinite(v, "v");
    if (levels.empty()) fail("no tasks: call setTasks before compute or hierarchy");
    detail::TaskRows::checkTasks(levels, model);
    if (shaped) rows.checkShapes(levels);
  }

  void shape() {
    if (shaped) return;
    rows.allocate(levels, model, contacts);
    const detail::Sizes& sizes = rows.sizes();
    zero.allocate(sizes, model.floating_base);
    Jbar.setZero(sizes.nf, sizes.nv);
    jbar_dot_v.setZero(sizes.nf);
    output.tau.setZero(sizes.na);
    output.qdd.setZero(sizes.nv);
    output.wrenches.setZero(sizes.nf);
    output.x.setZero(sizes.nx());
    output.levels.clear();
    for (const Level& level : levels) output.levels.push_back({level.name, 0.0, true, true});
    cascade_dimension = -1;
    have_answer = false;
    shaped = true;
  }

  // The tick's rows and level 0 at (q, v).
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
    terms.compute(q, v);
    contacts.update(terms, Jbar, jbar_dot_v);
    rows.fill(levels, detail::TickState{model, terms, contacts, q, v});
    zero.compute(terms.inertia(), terms.nonlinearEffects(), Jbar, jbar_dot_v, settings.rank_tolerance);
  }

  void solve(detail::Cascade::Clock::time_point deadline) {
    const int d = zero.dimension();
    if (d != cascade_dimension) {
      reduced.allocate(rows, d);
      cascade.allocate(reduced, {settings.level_regularization, settings.rank_tolerance, settings.qp});
      cascade_dimension = d;
      start.setZero(d);
      have_answer = false;
    }
    reduced.fill(rows, zero, settings.force_weight);
    // The last answer's coordinates u on this tick's basis (least squares in the metric
    // |tau|^2 + |F|^2, on which the basis is orthonormal): the cascade's first QP starts near
    // its optimum, with the rows near their bounds there.
    const detail::Sizes& sizes = rows.sizes();
    if (have_answer && d > 0) {
      const Eigen::MatrixXd& phi = reduced.phi();
      output.x -= zero.x0();
      start.noalias() = phi.middleRows(sizes.nv, sizes.na).transpose() * output.x.segment(sizes.nv, sizes.na);
      start.noalias() += phi.bottomRows(sizes.nf).transpose() * output.x.tail(sizes.nf);
    }
    cascade.solve(reduced, deadline, have_answer && d > 0 ? &start : nullptr);
    output.levels_solved = cascade.solvedLevels();
    output.x = zero.x0();
    if (d > 0) output.x.noalias() += reduced.phi() * cascade.u();
    output.qdd = output.x.head(sizes.nv);
    output.tau = output.x.segment(sizes.nv, sizes.na);
    output.wrenches = output.x.tail(sizes.nf);
    have_answer = output.x.allFinite();
    for (std::size_t k = 0; k < output.levels.size(); ++k) {
      LevelReport& report = output.levels[k];
      report.residual = rows.residual(static_cast<int>(k), output.x);
      report.satisfied = report.residual <= settings.satisfied_tolerance;
      report.solved = static_cast<int>(k) < output.levels_solved;
    }
  }

  // Level 0 as plain matrices: [H  -S'  -Jbar'] x = -h0 and [Jbar 0 0] x = -Jbardot v.
  HierarchyLevel physics() const {
    const detail::Sizes& sizes = rows.sizes();
    const int nv = sizes.nv, na = sizes.na, nf = sizes.nf;
    HierarchyLevel out;
    out.name = "dynamics";
    out.A.setZero(nv + nf, sizes.nx());
    out.A.topLeftCorner(nv, nv) = terms.inertia();
    out.A.block(nv - na, nv, na, na) = -Eigen::MatrixXd::Identity(na, na);
    out.A.block(0, nv + na, nv, nf) = -Jbar.transpose();
    out.A.bottomLeftCorner(nf, nv) = Jbar;
    out.b.resize(nv + nf);
    out.b.head(nv) = -terms.nonlinearEffects();
    out.b.tail(nf) = -jbar_dot_v;
    out.C.setZero(0, sizes.nx());
    out.lower.resize(0);
    out.upper.resize(0);
    return out;
  }
};

WholeBodyController::WholeBodyController(const Model& model, const ControllerSettings& settings) {
  checkSettings(settings);
  impl_ = std::make_unique<Impl>(model, settings);
}
WholeBodyController::~WholeBodyController() = default;
WholeBodyController::WholeBodyController(WholeBodyController&&) noexcept = default;
WholeBodyController& WholeBodyController::operator=(WholeBodyController&&) noexcept = default;

const Model& WholeBodyController::model() const { return impl_->model; }
const ControllerSettings& WholeBodyController::settings() const { return impl_->settings; }

int WholeBodyController::addContact(const std::string& frame, const Contact& contact,
                                    const std::optional<Eigen::Matrix3d>& surface_rotation) {
  const int index = impl_->contacts.add(frame, contact, surface_rotation);
  impl_->shaped = false;
  return index;
}

void WholeBodyController::removeContact(const std::string& name) {
  impl_->contacts.remove(name);
  impl_->shaped = false;
}

bool WholeBodyController::hasContact(const std::string& name) const { return impl_->contacts.has(name); }
const std::vector<ContactLayout>& WholeBodyController::layout() const { return impl_->contacts.layout(); }
const Stance& WholeBodyController::stance() const { return impl_->contacts.stance(); }

void WholeBodyController::setTasks(const std::vector<Level>& levels) {
  std::vector<Level> copy = levels;
  detail::TaskRows::normalize(copy, impl_->model);
  impl_->levels = std::move(copy);
  impl_->shaped = false;
}

const std::vector<Level>& WholeBodyController::levels() const { return impl_->levels; }

Task& WholeBodyController::task(const std::string& name) {
  for (Level& level : impl_->levels)
    for (Task& t : level.tasks)
      if (taskName(t) == name) return t;
  std::string known;
  for (const Level& level : impl_->levels)
    for (const Task& t : level.tasks) known += (known.empty() ? "" : ", ") + taskName(t);
  fail("no task named '" + name + "' (tasks: " + (known.empty() ? "none" : known) + ")");
}

void WholeBodyController::throwWrongTaskType(const std::string& name) {
  fail("task '" + name + "' is not of the requested type");
}

const ControlOutput& WholeBodyController::compute(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                  const Eigen::Ref<const Eigen::VectorXd>& v) {
  return compute(q, v, kInf);
}

const ControlOutput& WholeBodyController::compute(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                  const Eigen::Ref<const Eigen::VectorXd>& v, double time_budget) {
  using Clock = detail::Cascade::Clock;
  const auto start = Clock::now();
  if (!(time_budget > 0.0)) fail("time_budget must be > 0 (seconds; infinity: none), got " + show(time_budget));
  Impl& s = *impl_;
  s.checkState(q, v);
  s.shape();
  s.evaluate(q, v);
  // A budget beyond a day is no budget (and would overflow the clock's duration).
  const bool timed = time_budget < 86400.0;
  s.solve(timed ? start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(time_budget))
                : Clock::time_point::max());
  s.output.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s.output;
}

const ControlOutput& WholeBodyController::output() const { return impl_->output; }

std::vector<HierarchyLevel> WholeBodyController::hierarchy(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           const Eigen::Ref<const Eigen::VectorXd>& v) {
  Impl& s = *impl_;
  s.checkState(q, v);
  s.shape();
  s.evaluate(q, v);
  std::vector<HierarchyLevel> out;
  out.push_back(s.physics());
  for (int k = 0; k < static_cast<int>(s.levels.size()); ++k) out.push_back(s.rows.dense(k));
  return out;
}

int WholeBodyController::accelerationSize() const { return impl_->model.nv; }
int WholeBodyController::torqueSize() const {
  return impl_->model.floating_base ? impl_->model.nv - 6 : impl_->model.nv;
}
int WholeBodyController::wrenchSize() const { return impl_->contacts.wrenchSize(); }

}  // namespace dbm::control
