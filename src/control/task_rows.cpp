#include "task_rows.hpp"

#include <dbm/dynamics/configuration.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "../common/validate.hpp"

namespace dbm::control::detail {

namespace {

using dbm::detail::fail;
using dbm::detail::show;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// Joints the posture and joint-limit tasks act on: everything but the floating base.
int jointCount(const Model& model) { return model.floating_base ? model.nv - 6 : model.nv; }

int maskRows(FrameMask mask) { return mask == FrameMask::Full ? 6 : 3; }

// Rotation vector of R (the log map), no allocation.
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

std::string taskLabel(const std::string& name) { return "task '" + name + "'"; }

// A task's field, named in a message only when a check fails (the checks run every tick).
struct TaskField {
  const std::string& task;
  const char* field;
  operator std::string() const { return taskLabel(task) + ": " + field; }  // NOLINT: used by requireRotation
};

void requireGain(double gain, const char* which, const std::string& task) {
  if (!std::isfinite(gain) || gain < 0.0)
    fail(taskLabel(task) + ": " + which + " must be finite and >= 0, got " + show(gain));
}

template <class Derived>
void requireFiniteIn(const Eigen::MatrixBase<Derived>& m, const char* what, const std::string& task) {
  if (!m.allFinite()) dbm::detail::requireFinite(m, (taskLabel(task) + ": " + what).c_str());
}

void requireOptionalSize(const Eigen::VectorXd& v, Eigen::Index size, const char* what, const std::string& task) {
  if (v.size() != 0 && v.size() != size)
    fail(taskLabel(task) + ": " + what + " must have " + show(size) + " entries (or none), got " + show(v.size()));
  requireFiniteIn(v, what, task);
}

void requireFrame(const Model& model, const std::string& frame, const std::string& task) {
  if (!model.hasFrame(frame)) fail(taskLabel(task) + ": unknown frame '" + frame + "'");
}

void checkTask(const Task& task, const Model& model) {
  const std::string& name = taskName(task);
  std::visit(Overloaded{
                 [&](const TorqueLimits& t) {
                   const int na = jointCount(model);
                   if (t.limit.size() != 0 && t.limit.size() != 1 && t.limit.size() != na)
                     fail(taskLabel(name) + ": limit must have 1 or " + show(na) + " entries (or none), got " +
                          show(t.limit.size()));
                   for (Eigen::Index i = 0; i < t.limit.size(); ++i)
                     if (!(t.limit[i] >= 0.0))
                       fail(taskLabel(name) + ": limit[" + show(i) + "] must be >= 0, got " + show(t.limit[i]));
                 },
                 [&](const ContactStability&) {},
                 [&](const ComTask& t) {
                   requireGain(t.kp, "kp", name);
                   requireGain(t.kd, "kd", name);
                   requireFiniteIn(t.acceleration, "acceleration", name);
                   requireFiniteIn(t.target, "target", name);
                   requireFiniteIn(t.velocity, "velocity", name);
                 },
                 [&](const FrameTask& t) {
                   requireFrame(model, t.frame, name);
                   requireGain(t.kp, "kp", name);
                   requireGain(t.kd, "kd", name);
                   const int rows = maskRows(t.mask);
                   requireOptionalSize(t.acceleration, rows, "acceleration", name);
                   requireOptionalSize(t.velocity, rows, "velocity", name);
                   requireFiniteIn(t.target.translation, "target position", name);
                   dbm::detail::requireRotation(t.target.rotation, TaskField{name, "target rotation"});
                 },
                 [&](const OrientationTask& t) {
                   requireFrame(model, t.frame, name);
                   requireGain(t.kp, "kp", name);
                   requireGain(t.kd, "kd", name);
                   requireFiniteIn(t.acceleration, "acceleration", name);
                   requireFiniteIn(t.velocity, "velocity", name);
                   dbm::detail::requireRotation(t.target, TaskField{name, "target"});
                 },
                 [&](const PostureTask& t) {
                   requireGain(t.kp, "kp", name);
                   requireGain(t.kd, "kd", name);
                   if (t.target.size() != 0 && t.target.size() != model.nq)
                     fail(taskLabel(name) + ": target must have nq = " + show(model.nq) + " entries (or none), got " +
                          show(t.target.size()));
                   if (t.target.size() != 0) {
                     try {
                       checkConfiguration(model, t.target, "target");
                     } catch (const std::invalid_argument& e) {
                       fail(taskLabel(name) + ": " + e.what());
                     }
                   }
                   requireOptionalSize(t.velocity, jointCount(model), "velocity", name);
                   requireOptionalSize(t.acceleration, jointCount(model), "acceleration", name);
                 },
                 [&](const JointLimits& t) {
                   if (!std::isfinite(t.horizon) || !(t.horizon > 0.0))
                     fail(taskLabel(name) + ": horizon must be finite and > 0, got " + show(t.horizon));
                 },
                 [&](const ContactWrenchTask& t) {
                   // Its name is set by setTasks; before that, the default it will get (built only to fail).
                   const auto label = [&] { return name.empty() ? "wrench_" + t.contact : name; };
                   if (t.contact.empty()) fail(taskLabel(label()) + ": contact must name a contact, got ''");
                   if (t.wrench.size() != 0 && t.wrench.size() != 3 && t.wrench.size() != 6)
                     fail(taskLabel(label()) + ": wrench must have 3 (point contact) or 6 entries (or none), got " +
                          show(t.wrench.size()));
                   if (!t.wrench.allFinite()) requireFiniteIn(t.wrench, "wrench", label());
                 },
             },
             task);
}

// The index of the contact a ContactWrenchTask names, with its wrench size checked.
int wrenchContact(const ContactWrenchTask& t, const ContactSet& contacts) {
  const std::vector<ContactLayout>& layout = contacts.layout();
  for (std::size_t i = 0; i < layout.size(); ++i) {
    if (layout[i].name != t.contact) continue;
    if (t.wrench.size() != 0 && t.wrench.size() != layout[i].size)
      fail(taskLabel(t.name) + ": wrench has " + show(t.wrench.size()) + " entries but contact '" + t.contact +
           "' has a wrench of " + show(layout[i].size));
    return static_cast<int>(i);
  }
  std::string known;
  for (const ContactLayout& c : layout) known += (known.empty() ? "" : ", ") + c.name;
  fail(taskLabel(t.name) + ": contact '" + t.contact +
       "' is not in the controller (contacts: " + (known.empty() ? std::string("none") : known) + ")");
}

RowBlock block(Segment segment, int column, int rows, int cols, bool equality, bool identity) {
  RowBlock out;
  out.segment = segment;
  out.column = column;
  out.rows = rows;
  out.cols = cols;
  out.equality = equality;
  out.identity = identity;
  if (!identity) out.matrix.setZero(rows, cols);
  if (equality) {
    out.b.setZero(rows);
  } else {
    out.lower.setConstant(rows, -kInf);
    out.upper.setConstant(rows, kInf);
  }
  return out;
}

// a_des = acceleration + kp * error + kd * (velocity - current velocity), with empty vectors as 0.
template <class Out>
void pd(Out&& out, const Eigen::Ref<const Eigen::VectorXd>& acceleration,
        const Eigen::Ref<const Eigen::VectorXd>& error, const Eigen::Ref<const Eigen::VectorXd>& velocity,
        const Eigen::Ref<const Eigen::VectorXd>& current, double kp, double kd) {
  out = kp * error - kd * current;
  if (acceleration.size()) out += acceleration;
  if (velocity.size()) out += kd * velocity;
}

}  // namespace

void TaskRows::checkTasks(const std::vector<Level>& levels, const Model& model) {
  if (levels.empty()) fail("the task list must have at least one level, got none");
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (levels[k].tasks.empty()) fail("level " + show(k + 1) + " of the task list has no task");
    for (const Task& t : levels[k].tasks) checkTask(t, model);
  }
}

void TaskRows::normalize(std::vector<Level>& levels, const Model& model) {
  checkTasks(levels, model);
  for (Level& level : levels)
    for (Task& task : level.tasks)
      if (auto* t = std::get_if<ContactWrenchTask>(&task); t && t->name.empty()) t->name = "wrench_" + t->contact;
  std::set<std::string> names;
  for (const Level& level : levels)
    for (const Task& t : level.tasks)
      if (!names.insert(taskName(t)).second)
        fail("two tasks are named '" + taskName(t) + "'; give them distinct names");
  const int nj = jointCount(model);
  for (Level& level : levels) {
    for (Task& task : level.tasks) {
      std::visit(Overloaded{
                     [&](TorqueLimits& t) {
                       const Eigen::VectorXd model_limit = model.effort_limit.tail(nj);
                       if (t.limit.size() == 0) t.limit = model_limit;
                       if (t.limit.size() == 1) t.limit = Eigen::VectorXd::Constant(nj, t.limit[0]);
                     },
                     [&](FrameTask& t) {
                       const int rows = maskRows(t.mask);
                       if (t.name.empty()) t.name = t.frame;
                       if (t.acceleration.size() == 0) t.acceleration.setZero(rows);
                       if (t.velocity.size() == 0) t.velocity.setZero(rows);
                     },
                     [&](OrientationTask& t) {
                       if (t.name.empty()) t.name = t.frame;
                     },
                     [&](PostureTask& t) {
                       if (t.target.size() == 0) t.target = neutralConfiguration(model);
                       if (t.velocity.size() == 0) t.velocity.setZero(nj);
                       if (t.acceleration.size() == 0) t.acceleration.setZero(nj);
                     },
                     [&](auto&) {},
                 },
                 task);
    }
    if (level.name.empty()) {
      for (const Task& t : level.tasks) level.name += (level.name.empty() ? "" : "+") + taskName(t);
    }
  }
}

void TaskRows::allocate(const std::vector<Level>& levels, const Model& model, const ContactSet& contacts) {
  const int nj = jointCount(model);
  sizes_ = {model.nv, nj, contacts.wrenchSize()};
  J6_.setZero(6, model.nv);
  error_.setZero(model.nv);
  int widest = 0;
  levels_.clear();
  wrenchContacts_.clear();
  inequalityRows_ = 0;
  for (const Level& level : levels) {
    LevelRows rows;
    rows.name = level.name;
    for (const Task& task : level.tasks) {
      std::visit(
          Overloaded{
              [&](const TorqueLimits&) { rows.blocks.push_back(block(Segment::Torque, 0, nj, nj, false, true)); },
              [&](const ContactStability&) {
                for (int i = 0; i < contacts.count(); ++i) {
                  const StanceRows r = contacts.stance().rowRange(i);
                  rows.blocks.push_back(
                      block(Segment::Wrench, r.wrench_offset, r.inequality_count, r.wrench_size, false, false));
                  rows.blocks.back().lower.setZero();
                  if (r.equality_count > 0)
                    rows.blocks.push_back(
                        block(Segment::Wrench, r.wrench_offset, r.equality_count, r.wrench_size, true, false));
                }
              },
              [&](const ComTask&) { rows.blocks.push_back(block(Segment::Acceleration, 0, 3, model.nv, true, false)); },
              [&](const FrameTask& t) {
                rows.blocks.push_back(block(Segment::Acceleration, 0, maskRows(t.mask), model.nv, true, false));
              },
              [&](const OrientationTask&) {
                rows.blocks.push_back(block(Segment::Acceleration, 0, 3, model.nv, true, false));
              },
              [&](const PostureTask&) {
                rows.blocks.push_back(block(Segment::Acceleration, model.nv - nj, nj, nj, true, true));
              },
              [&](const JointLimits&) {
                rows.blocks.push_back(block(Segment::Acceleration, model.nv - nj, nj, nj, false, true));
                rows.blocks.push_back(block(Segment::Acceleration, model.nv - nj, nj, nj, false, true));
              },
              [&](const ContactWrenchTask& t) {
                const ContactLayout& c = contacts.layout()[static_cast<std::size_t>(wrenchContact(t, contacts))];
                wrenchContacts_.push_back(t.contact);
                rows.blocks.push_back(block(Segment::Wrench, c.offset, c.size, c.size, true, true));
              },
          },
          task);
    }
    for (const RowBlock& b : rows.blocks) {
      (b.equality ? rows.equality_rows : rows.inequality_rows) += b.rows;
      widest = std::max(widest, b.rows);
    }
    inequalityRows_ += rows.inequality_rows > 0 ? rows.inequality_rows + rows.equality_rows : 0;
    levels_.push_back(std::move(rows));
  }
  values_.setZero(widest);
}

void TaskRows::checkShapes(const std::vector<Level>& levels) const {
  std::size_t wrench = 0;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    std::size_t b = 0;
    for (const Task& task : levels[k].tasks) {
      if (const auto* t = std::get_if<ContactWrenchTask>(&task)) {
        if (t->contact != wrenchContacts_[wrench++])
          fail(taskLabel(t->name) + ": its contact changed to '" + t->contact +
               "' after setTasks; call setTasks again to change a task's contact");
      }
      if (const auto* t = std::get_if<FrameTask>(&task)) {
        if (levels_[k].blocks[b].rows != maskRows(t->mask))
          fail(taskLabel(taskName(task)) + ": its mask changed to '" + toString(t->mask) +
               "' after setTasks; call setTasks again to change a task's rows");
      }
      b += std::visit(Overloaded{[&](const ContactStability&) -> std::size_t {
                                   std::size_t n = 0;
                                   while (b + n < levels_[k].blocks.size() &&
                                          levels_[k].blocks[b + n].segment == Segment::Wrench)
                                     ++n;
                                   return n;
                                 },
                                 [](const JointLimits&) -> std::size_t { return 2; },
                                 [](const auto&) -> std::size_t { return 1; }},
                      task);
    }
  }
}

namespace {
// A task's right-hand sides and finite bounds of this tick, checked before they reach the QP
// solver, so that an absurd target, gain or state is reported as the task's, not as the
// solver's internal vectors. 1e100 is far beyond any physical acceleration or torque and far
// below the solver's own limit (1e150) after the reduced problem's scaling.
constexpr double kHugeRow = 1e100;

void requireModerateEntries(const Eigen::VectorXd& v, bool boundsMayBeInfinite, const char* what, const Task& task) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double x = v[i];
    if (boundsMayBeInfinite && std::isinf(x)) continue;
    if (!std::isfinite(x) || std::abs(x) > kHugeRow)
      fail(taskLabel(taskName(task)) + ": its " + what + " [" + show(i) + "] this tick is " + show(x) +
           " (not finite or beyond 1e100): its target, gains or the state are too large");
  }
}

void requireModerateRows(const std::vector<RowBlock>& blocks, std::size_t first, std::size_t last, const Task& task) {
  for (std::size_t i = first; i < last; ++i) {
    const RowBlock& r = blocks[i];
    if (r.equality) {
      requireModerateEntries(r.b, false, "desired value", task);
    } else {
      requireModerateEntries(r.lower, true, "lower bound", task);
      requireModerateEntries(r.upper, true, "upper bound", task);
    }
  }
}
}  // namespace

void TaskRows::fill(const std::vector<Level>& levels, const TickState& s) {
  const RobotTerms& terms = s.terms;
  const int nv = sizes_.nv, nj = sizes_.na;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    std::size_t b = 0;
    for (const Task& task : levels[k].tasks) {
      const std::size_t first = b;
      std::visit(Overloaded{
                     [&](const TorqueLimits& t) {
                       RowBlock& r = levels_[k].blocks[b++];
                       if (t.limit.size() == 1) {
                         r.upper.setConstant(t.limit[0]);
                       } else if (t.limit.size() == 0) {
                         r.upper = s.model.effort_limit.tail(nj);
                       } else {
                         r.upper = t.limit;
                       }
                       r.lower = -r.upper;
                     },
                     [&](const ContactStability&) {
                       for (int i = 0; i < s.contacts.count(); ++i) {
                         RowBlock& z = levels_[k].blocks[b++];
                         const bool withE = s.contacts.stance().rowRange(i).equality_count > 0;
                         if (withE) {
                           RowBlock& e = levels_[k].blocks[b++];
                           s.contacts.stabilityRows(i, z.matrix, e.matrix);
                         } else {
                           s.contacts.stabilityRows(i, z.matrix, z.matrix.topRows(0));
                         }
                       }
                     },
                     [&](const ComTask& t) {
                       RowBlock& r = levels_[k].blocks[b++];
                       r.matrix = terms.comJacobian();
                       const Eigen::Vector3d error = t.target - terms.com();
                       pd(r.b, t.acceleration, error, t.velocity, terms.comVelocity(), t.kp, t.kd);
                       r.b -= terms.comBias();
                     },
                     [&](const FrameTask& t) {
                       RowBlock& r = levels_[k].blocks[b++];
                       const int frame = s.model.frameId(t.frame);
                       const PointMotion m = terms.point(frame, Eigen::Vector3d::Zero(), J6_);
                       const Transform X = terms.placement(frame);
                       Vector6d error;
                       error.head<3>() = t.target.translation - X.translation;
                       error.tail<3>() = rotationVector(t.target.rotation * X.rotation.transpose());
                       const int first = t.mask == FrameMask::Angular ? 3 : 0, rows = r.rows;
                       r.matrix = J6_.middleRows(first, rows);
                       pd(r.b, t.acceleration, error.segment(first, rows), t.velocity, m.velocity.segment(first, rows),
                          t.kp, t.kd);
                       r.b -= m.bias.segment(first, rows);
                     },
                     [&](const OrientationTask& t) {
                       RowBlock& r = levels_[k].blocks[b++];
                       const int frame = s.model.frameId(t.frame);
                       const PointMotion m = terms.point(frame, Eigen::Vector3d::Zero(), J6_);
                       const Eigen::Vector3d error =
                           rotationVector(t.target * terms.placement(frame).rotation.transpose());
                       r.matrix = J6_.bottomRows<3>();
                       pd(r.b, t.acceleration, error, t.velocity, m.velocity.tail<3>(), t.kp, t.kd);
                       r.b -= m.bias.tail<3>();
                     },
                     [&](const PostureTask& t) {
                       RowBlock& r = levels_[k].blocks[b++];
                       terms.configurationError(s.q, t.target, error_);
                       pd(r.b, t.acceleration, error_.tail(nj), t.velocity, s.v.tail(nj), t.kp, t.kd);
                     },
                     [&](const JointLimits& t) {
                       RowBlock& position = levels_[k].blocks[b++];
                       RowBlock& velocity = levels_[k].blocks[b++];
                       const double h = t.horizon;
                       for (int j = 0; j < nj; ++j) {
                         const int iv = nv - nj + j;
                         // Joints after the floating base have one coordinate each (nq = nv there).
                         const int iq = s.model.nq - nj + j;
                         const double q = s.q[iq], v = s.v[iv];
                         position.lower[j] = 2.0 * (s.model.lower_position_limit[iq] - q - h * v) / (h * h);
                         position.upper[j] = 2.0 * (s.model.upper_position_limit[iq] - q - h * v) / (h * h);
                         velocity.lower[j] = (-s.model.velocity_limit[iv] - v) / h;
                         velocity.upper[j] = (s.model.velocity_limit[iv] - v) / h;
                       }
                     },
                     [&](const ContactWrenchTask& t) {
                       RowBlock& r = levels_[k].blocks[b++];
                       if (t.wrench.size() == 0) {
                         r.b.setZero();
                       } else if (t.wrench.size() == r.rows) {
                         r.b = t.wrench;
                       } else {
                         fail(taskLabel(t.name) + ": wrench has " + show(t.wrench.size()) + " entries but contact '" +
                              t.contact + "' has a wrench of " + show(r.rows));
                       }
                     },
                 },
                 task);
      // ContactStability's bounds (0 and +inf) are set once in allocate(): nothing of the tick's.
      if (!std::holds_alternative<ContactStability>(task)) requireModerateRows(levels_[k].blocks, first, b, task);
    }
  }
}

namespace {
// The block's rows applied to its segment of x.
template <class Out>
void applyBlock(const RowBlock& r, const Sizes& sizes, const Eigen::Ref<const Eigen::VectorXd>& x, Out&& out) {
  const auto z = x.segment(sizes.start(r.segment) + r.column, r.cols);
  if (r.identity)
    out = z;
  else
    out.noalias() = r.matrix * z;
}
}  // namespace

double TaskRows::residual(int level, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double sum = 0.0;
  for (const RowBlock& r : levels_[static_cast<std::size_t>(level)].blocks) {
    const auto z = x.segment(sizes_.start(r.segment) + r.column, r.cols);
    auto values = values_.head(r.rows);
    if (r.identity)
      values = z;
    else
      values.noalias() = r.matrix * z;
    for (int i = 0; i < r.rows; ++i) {
      const double value = values[i];
      if (r.equality) {
        sum += (value - r.b[i]) * (value - r.b[i]);
      } else {
        const double over = std::max(0.0, value - r.upper[i]), under = std::max(0.0, r.lower[i] - value);
        sum += over * over + under * under;
      }
    }
  }
  return sum;
}

HierarchyLevel TaskRows::dense(int level) const {
  const LevelRows& rows = levels_[static_cast<std::size_t>(level)];
  HierarchyLevel out;
  out.name = rows.name;
  const int nx = sizes_.nx();
  out.A.setZero(rows.equality_rows, nx);
  out.b.setZero(rows.equality_rows);
  out.C.setZero(rows.inequality_rows, nx);
  out.lower.setZero(rows.inequality_rows);
  out.upper.setZero(rows.inequality_rows);
  int ie = 0, ii = 0;
  for (const RowBlock& r : rows.blocks) {
    Eigen::MatrixXd& M = r.equality ? out.A : out.C;
    int& row = r.equality ? ie : ii;
    auto target = M.block(row, sizes_.start(r.segment) + r.column, r.rows, r.cols);
    if (r.identity)
      target.setIdentity();
    else
      target = r.matrix;
    if (r.equality) {
      out.b.segment(row, r.rows) = r.b;
    } else {
      out.lower.segment(row, r.rows) = r.lower;
      out.upper.segment(row, r.rows) = r.upper;
    }
    row += r.rows;
  }
  return out;
}

}  // namespace dbm::control::detail
