// dynbal.WholeBodyController, its settings, tasks and outputs: the whole-body controller of
// dbm/control (paper section 4). numpy arrays in, fresh numpy arrays out.
#include "bindings.hpp"

#include <dbm/control.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace py = pybind11;
namespace ctl = dbm::control;

namespace dynbal_bindings {
namespace {

using Vector = Eigen::Ref<const Eigen::VectorXd>;
using OptVector = std::optional<Eigen::VectorXd>;
using OptVector3 = std::optional<Eigen::Vector3d>;

// Every Python task object holds its C++ task through a shared_ptr (its pybind11 holder), so the
// controller can keep the very objects it hands out (PyController below).
template <class V>
struct SharedAlternatives;
template <class... T>
struct SharedAlternatives<std::variant<T...>> {
  using type = std::variant<std::shared_ptr<T>...>;  // NOLINT(readability-identifier-naming): the std trait spelling
};
using TaskHandle = SharedAlternatives<ctl::Task>::type;

// The task behind a Python object, as a fresh copy owned by a new handle; TypeError when the
// object is no task.
template <class T, class... Rest>
bool copyIf(const py::handle& object, TaskHandle& out) {
  if (py::isinstance<T>(object)) {
    out = std::make_shared<T>(object.cast<const T&>());
    return true;
  }
  if constexpr (sizeof...(Rest) > 0) return copyIf<Rest...>(object, out);
  return false;
}
template <class... T>
bool copyTask(const py::handle& object, TaskHandle& out, std::variant<T...>* /*alternatives*/) {
  return copyIf<T...>(object, out);
}
TaskHandle copiedTask(const py::handle& object, const std::string& where) {
  TaskHandle out;
  if (!copyTask(object, out, static_cast<ctl::Task*>(nullptr)))
    throw py::type_error(where +
                         " must be a task (TorqueLimits, ContactStability, ComTask, FrameTask, "
                         "OrientationTask, PostureTask, JointLimits or ContactWrenchTask) or a list of tasks, got " +
                         std::string(py::str(py::type::of(object).attr("__name__"))));
  return out;
}
ctl::Task valueOf(const TaskHandle& handle) {
  return std::visit([](const auto& task) { return ctl::Task(*task); }, handle);
}

template <class T>
std::string nameOf(const T& task) {
  return ctl::taskName(ctl::Task(task));
}

bool isSequence(const py::handle& object) {
  return py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object);
}

// TorqueLimits.limit: None (the model's effort limits), one number (every joint) or one per joint.
Eigen::VectorXd limitFrom(const py::object& limit) {
  if (limit.is_none()) return Eigen::VectorXd(0);
  if (py::isinstance<py::float_>(limit) || py::isinstance<py::int_>(limit))
    return Eigen::VectorXd::Constant(1, limit.cast<double>());
  return limit.cast<Eigen::VectorXd>();
}

// FrameTask.target: a 4 x 4 homogeneous matrix or a pair (R, p).
dbm::Transform transformFrom(const py::object& target) {
  if (isSequence(target) && py::len(target) == 2) {
    const py::sequence pair = target.cast<py::sequence>();
    return dbm::Transform(pair[0].cast<Eigen::Matrix3d>(), pair[1].cast<Eigen::Vector3d>());
  }
  const Eigen::Matrix4d M = target.cast<Eigen::Matrix4d>();
  if (!(M.bottomRows<1>().array() == Eigen::RowVector4d(0, 0, 0, 1).array()).all())
    throw py::value_error("FrameTask target: the last row of a 4 x 4 placement must be [0, 0, 0, 1]");
  return dbm::Transform(M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>());
}

// The Python face of one WholeBodyController.
//
// set_tasks copies the given tasks into task objects of its own; task(name) hands those out, and
// compute() first assigns their values to the controller's tasks (same sizes: no allocation).
// A reference straight into the C++ task list could outlive it (set_tasks replaces it); these
// objects stay valid whatever happens next (after another set_tasks they just no longer feed
// the controller).
//
// compute() and hierarchy() run without the GIL; the mutex keeps two Python threads out of one
// controller. Rule against deadlock: nobody waits for the mutex while holding the GIL (lock()).
class PyController {
 public:
  PyController(const dbm::Model& model, const ctl::ControllerSettings& settings) : ctrl_(model, settings) {}

  int addContact(const std::string& frame, const dbm::Contact& contact,
                 const std::optional<Eigen::Matrix3d>& surface_rotation) {
    const auto guard = lock();
    return ctrl_.addContact(frame, contact, surface_rotation);
  }
  void removeContact(const std::string& name) {
    const auto guard = lock();
    ctrl_.removeContact(name);
  }
  bool hasContact(const std::string& name) {
    const auto guard = lock();
    return ctrl_.hasContact(name);
  }
  py::list layout() {
    const auto guard = lock();
    py::list out;
    for (const ctl::ContactLayout& c : ctrl_.layout()) out.append(py::make_tuple(c.name, c.offset, c.size));
    return out;
  }
  dbm::Stance stance() {
    const auto guard = lock();
    return ctrl_.stance();
  }

  void setTasks(const py::object& entries) {
    if (!isSequence(entries))
      throw py::type_error("set_tasks takes a list of levels (a task or a list of tasks each), got " +
                           std::string(py::str(py::type::of(entries).attr("__name__"))));
    std::vector<ctl::Level> levels;
    std::vector<TaskHandle> handles;
    int index = 0;
    for (const py::handle entry : entries) {
      const std::string where = "set_tasks entry " + std::to_string(index++);
      ctl::Level level;
      if (isSequence(entry)) {
        int item = 0;
        for (const py::handle task : entry) {
          handles.push_back(copiedTask(task, where + " item " + std::to_string(item++)));
          level.tasks.push_back(valueOf(handles.back()));
        }
      } else {
        handles.push_back(copiedTask(entry, where));
        level.tasks.push_back(valueOf(handles.back()));
      }
      levels.push_back(std::move(level));
    }
    const auto guard = lock();
    ctrl_.setTasks(levels);  // throws, keeping the previous list (and bound_), for a bad one
    bound_.clear();
    for (const TaskHandle& handle : handles)
      bound_.push_back({handle, &ctrl_.task(std::visit([](const auto& t) { return nameOf(*t); }, handle))});
  }

  py::object task(const std::string& name) {
    const auto guard = lock();
    const ctl::Task* target = &ctrl_.task(name);  // std::invalid_argument (ValueError) for an unknown name
    for (const Bound& b : bound_)
      if (b.task == target) return std::visit([](const auto& t) { return py::cast(t); }, b.handle);
    throw py::value_error("task '" + name + "' is not one of set_tasks' tasks");  // unreachable in practice
  }

  ctl::ControlOutput compute(const Vector& q, const Vector& v, std::optional<double> time_budget) {
    const auto guard = lock();
    syncTasks();
    ctl::ControlOutput out;
    py::gil_scoped_release release;
    out = time_budget ? ctrl_.compute(q, v, *time_budget) : ctrl_.compute(q, v);
    return out;
  }
  ctl::ControlOutput output() {
    const auto guard = lock();
    return ctrl_.output();
  }
  std::vector<ctl::HierarchyLevel> hierarchy(const Vector& q, const Vector& v) {
    const auto guard = lock();
    syncTasks();
    py::gil_scoped_release release;
    return ctrl_.hierarchy(q, v);
  }

  /// f(the controller), under the mutex (a compute() may be running without the GIL).
  template <class F>
  auto read(F f) {
    const auto guard = lock();
    return f(static_cast<const ctl::WholeBodyController&>(ctrl_));
  }

 private:
  struct Bound {
    TaskHandle handle;  // the Python task object
    ctl::Task* task;    // the controller's copy it feeds
  };

  // The Python task objects' values into the controller's tasks (same sizes: plain copies).
  void syncTasks() {
    for (const Bound& b : bound_) std::visit([&](const auto& t) { *b.task = *t; }, b.handle);
  }

  // Waits for the mutex with the GIL released (its holder may be waiting for the GIL), then
  // returns holding both.
  std::unique_lock<std::mutex> lock() {
    {
      py::gil_scoped_release release;
      mutex_.lock();
    }
    return std::unique_lock<std::mutex>(mutex_, std::adopt_lock);
  }

  ctl::WholeBodyController ctrl_;
  std::vector<Bound> bound_;
  std::mutex mutex_;
};

template <class T>
using TaskClass = py::class_<T, std::shared_ptr<T>>;

// Properties every PD task shares: gains and the desired-acceleration formula's inputs.
template <class T>
void defineGains(TaskClass<T>& c) {
  c.def_readwrite("kp", &T::kp, "proportional gain (>= 0)").def_readwrite("kd", &T::kd, "derivative gain (>= 0)");
}

template <class T>
void defineName(TaskClass<T>& c, const char* type) {
  c.def_property_readonly(
      "name", [](const T& t) { return nameOf(t); }, "the task's name (ctrl.task(name))");
  c.def("__repr__", [type](const T& t) { return std::string(type) + "(name='" + nameOf(t) + "')"; });
}

void bindTasks(py::module_& m) {
  TaskClass<ctl::TorqueLimits> torque(m, "TorqueLimits",
                                      "|tau| <= limit for every actuated joint (an inequality on tau, eq. 24).\n"
                                      "limit: None (the model's effort limits), one number for every joint, or one\n"
                                      "entry per actuated joint; entries >= 0 (0: a joint not driven; inf: no limit).");
  torque
      .def(py::init([](const py::object& limit, std::optional<std::string> name) {
             ctl::TorqueLimits t;
             t.limit = limitFrom(limit);
             if (name) t.name = *name;
             return t;
           }),
           py::kw_only(), py::arg("limit") = py::none(), py::arg("name") = py::none())
      .def_property(
          "limit", [](const ctl::TorqueLimits& t) { return t.limit; },
          [](ctl::TorqueLimits& t, const py::object& limit) { t.limit = limitFrom(limit); },
          "empty: the model's effort limits; one entry: every joint; else one per actuated joint");
  defineName(torque, "TorqueLimits");

  TaskClass<ctl::ContactStability> stability(m, "ContactStability",
                                             "Zbar F_ext >= 0 and Ebar F_ext = 0 with the composite DBM of the "
                                             "current\n"
                                             "contacts (eq. 16): every contact stays stable.");
  stability.def(py::init([](std::optional<std::string> name) {
                  ctl::ContactStability t;
                  if (name) t.name = *name;
                  return t;
                }),
                py::kw_only(), py::arg("name") = py::none());
  defineName(stability, "ContactStability");

  TaskClass<ctl::ComTask> com(m, "ComTask",
                              "Centre-of-mass acceleration (eq. 25): J_C qdd = a_des - Jdot_C v with\n"
                              "a_des = acceleration + kp (target - c) + kd (velocity - c_dot), world frame.");
  com.def(py::init([](const OptVector3& acceleration, const OptVector3& target, const OptVector3& velocity, double kp,
                      double kd, std::optional<std::string> name) {
            ctl::ComTask t;
            if (acceleration) t.acceleration = *acceleration;
            if (target) t.target = *target;
            if (velocity) t.velocity = *velocity;
            t.kp = kp;
            t.kd = kd;
            if (name) t.name = *name;
            return t;
          }),
          py::kw_only(), py::arg("acceleration") = py::none(), py::arg("target") = py::none(),
          py::arg("velocity") = py::none(), py::arg("kp") = 0.0, py::arg("kd") = 0.0, py::arg("name") = py::none())
      .def_readwrite("acceleration", &ctl::ComTask::acceleration, "feed-forward CoM acceleration (3,)")
      .def_readwrite("target", &ctl::ComTask::target, "CoM position (3,), used when kp > 0")
      .def_readwrite("velocity", &ctl::ComTask::velocity, "CoM velocity (3,), used when kd > 0");
  defineGains(com);
  defineName(com, "ComTask");

  TaskClass<ctl::FrameTask> frame(m, "FrameTask",
                                  "Acceleration of a model frame (eq. 26), world-aligned at the frame origin.\n"
                                  "mask 'full' (6 rows [linear; angular]), 'linear' or 'angular' (3 rows).\n"
                                  "acceleration, velocity: None (zero) or 3 / 6 entries as the mask says; target:\n"
                                  "the frame's world placement, a 4 x 4 matrix or a pair (R, p), used when kp > 0.\n"
                                  "Orientation errors are log(R_target R') in world axes. Frames may share a level.");
  frame
      .def(py::init([](const std::string& frame_name, const OptVector& acceleration, const std::string& mask,
                       const py::object& target, const OptVector& velocity, double kp, double kd,
                       std::optional<std::string> name) {
             ctl::FrameTask t;
             t.frame = frame_name;
             t.mask = ctl::parseFrameMask(mask);
             if (acceleration) t.acceleration = *acceleration;
             if (!target.is_none()) t.target = transformFrom(target);
             if (velocity) t.velocity = *velocity;
             t.kp = kp;
             t.kd = kd;
             if (name) t.name = *name;
             return t;
           }),
           py::arg("frame"), py::kw_only(), py::arg("acceleration") = py::none(), py::arg("mask") = "full",
           py::arg("target") = py::none(), py::arg("velocity") = py::none(), py::arg("kp") = 0.0, py::arg("kd") = 0.0,
           py::arg("name") = py::none())
      .def_readonly("frame", &ctl::FrameTask::frame)
      .def_property_readonly(
          "mask", [](const ctl::FrameTask& t) { return std::string(ctl::toString(t.mask)); },
          "'full', 'linear' or 'angular'")
      .def_property(
          "acceleration", [](const ctl::FrameTask& t) { return t.acceleration; },
          [](ctl::FrameTask& t, const OptVector& a) { t.acceleration = a ? *a : Eigen::VectorXd(0); },
          "feed-forward acceleration (empty: zero)")
      .def_property(
          "velocity", [](const ctl::FrameTask& t) { return t.velocity; },
          [](ctl::FrameTask& t, const OptVector& v) { t.velocity = v ? *v : Eigen::VectorXd(0); },
          "target velocity (empty: zero)")
      .def_property(
          "target", [](const ctl::FrameTask& t) { return t.target.matrix(); },
          [](ctl::FrameTask& t, const py::object& target) { t.target = transformFrom(target); },
          "target placement as a 4 x 4 matrix (set it from a 4 x 4 matrix or a pair (R, p))");
  defineGains(frame);
  defineName(frame, "FrameTask");

  TaskClass<ctl::OrientationTask> orientation(m, "OrientationTask",
                                              "Angular acceleration of a frame, e.g. the trunk (eq. 27), with the\n"
                                              "orientation error log(target R') in world axes.");
  orientation
      .def(py::init([](const std::string& frame_name, const std::optional<Eigen::Matrix3d>& target,
                       const OptVector3& velocity, const OptVector3& acceleration, double kp, double kd,
                       std::optional<std::string> name) {
             ctl::OrientationTask t;
             t.frame = frame_name;
             if (target) t.target = *target;
             if (velocity) t.velocity = *velocity;
             if (acceleration) t.acceleration = *acceleration;
             t.kp = kp;
             t.kd = kd;
             if (name) t.name = *name;
             return t;
           }),
           py::arg("frame"), py::kw_only(), py::arg("target") = py::none(), py::arg("velocity") = py::none(),
           py::arg("acceleration") = py::none(), py::arg("kp") = 0.0, py::arg("kd") = 0.0, py::arg("name") = py::none())
      .def_readonly("frame", &ctl::OrientationTask::frame)
      .def_readwrite("target", &ctl::OrientationTask::target, "target rotation (3, 3), world")
      .def_readwrite("velocity", &ctl::OrientationTask::velocity, "target angular velocity (3,), world")
      .def_readwrite("acceleration", &ctl::OrientationTask::acceleration, "feed-forward angular acceleration (3,)");
  defineGains(orientation);
  defineName(orientation, "OrientationTask");

  TaskClass<ctl::PostureTask> posture(m, "PostureTask",
                                      "Joint accelerations (eq. 28): qdd_j = acceleration + kp (target - q)_j +\n"
                                      "kd (velocity - v_j) for the joints (not the floating base). target: a\n"
                                      "configuration (nq) or None (the neutral one); velocity, acceleration: nv - 6\n"
                                      "entries (nv for a fixed base) or None (zero).");
  posture
      .def(py::init([](const OptVector& target, const OptVector& velocity, const OptVector& acceleration, double kp,
                       double kd, std::optional<std::string> name) {
             ctl::PostureTask t;
             if (target) t.target = *target;
             if (velocity) t.velocity = *velocity;
             if (acceleration) t.acceleration = *acceleration;
             t.kp = kp;
             t.kd = kd;
             if (name) t.name = *name;
             return t;
           }),
           py::kw_only(), py::arg("target") = py::none(), py::arg("velocity") = py::none(),
           py::arg("acceleration") = py::none(), py::arg("kp") = 0.0, py::arg("kd") = 0.0, py::arg("name") = py::none())
      .def_property(
          "target", [](const ctl::PostureTask& t) { return t.target; },
          [](ctl::PostureTask& t, const OptVector& q) { t.target = q ? *q : Eigen::VectorXd(0); },
          "target configuration (empty: the model's neutral one)")
      .def_property(
          "velocity", [](const ctl::PostureTask& t) { return t.velocity; },
          [](ctl::PostureTask& t, const OptVector& v) { t.velocity = v ? *v : Eigen::VectorXd(0); },
          "target joint velocities (empty: zero)")
      .def_property(
          "acceleration", [](const ctl::PostureTask& t) { return t.acceleration; },
          [](ctl::PostureTask& t, const OptVector& a) { t.acceleration = a ? *a : Eigen::VectorXd(0); },
          "feed-forward joint accelerations (empty: zero)");
  defineGains(posture);
  defineName(posture, "PostureTask");

  TaskClass<ctl::JointLimits> limits(m, "JointLimits",
                                     "Joint position and velocity limits as acceleration bounds over a horizon h:\n"
                                     "q + h v + h^2/2 qdd in [q_min, q_max] and v + h qdd in [-v_max, v_max].");
  limits
      .def(py::init([](double horizon, std::optional<std::string> name) {
             ctl::JointLimits t;
             t.horizon = horizon;
             if (name) t.name = *name;
             return t;
           }),
           py::arg("horizon") = ctl::JointLimits().horizon, py::kw_only(), py::arg("name") = py::none())
      .def_readwrite("horizon", &ctl::JointLimits::horizon, "seconds, > 0");
  defineName(limits, "JointLimits");

  TaskClass<ctl::ContactWrenchTask> wrench(
      m, "ContactWrenchTask",
      "The wrench of one contact in F_ext's layout (ctrl.layout: world-frame force, and for a line or\n"
      "surface contact the moment about its reference point) equal to `wrench`: 3 entries (point\n"
      "contact), 6 (line, surface) or None (zero). Below the motion tasks it is met with the internal\n"
      "forces the stance leaves free; ramped from the contact's last wrench to zero it unloads a contact\n"
      "before remove_contact, so the other contacts' wrenches do not jump. The contact must be in the\n"
      "controller when a tick is computed. Default name: 'wrench_' + contact.");
  wrench
      .def(py::init([](const std::string& contact, const OptVector& value, std::optional<std::string> name) {
             ctl::ContactWrenchTask t;
             t.contact = contact;
             if (value) t.wrench = *value;
             t.name = name ? *name : "wrench_" + contact;
             return t;
           }),
           py::arg("contact"), py::kw_only(), py::arg("wrench") = py::none(), py::arg("name") = py::none())
      .def_readonly("contact", &ctl::ContactWrenchTask::contact)
      .def_property(
          "wrench", [](const ctl::ContactWrenchTask& t) { return t.wrench; },
          [](ctl::ContactWrenchTask& t, const OptVector& w) { t.wrench = w ? *w : Eigen::VectorXd(0); },
          "desired wrench (3,) or (6,); empty: zero");
  defineName(wrench, "ContactWrenchTask");
}

void bindResults(py::module_& m) {
  py::class_<ctl::LevelReport>(m, "LevelReport", "One task level of a tick's answer.")
      .def_readonly("name", &ctl::LevelReport::name)
      .def_readonly("residual", &ctl::LevelReport::residual,
                    "|A x - b|^2 + |max(0, C x - upper)|^2 + |max(0, lower - C x)|^2 on hierarchy()'s matrices")
      .def_readonly("satisfied", &ctl::LevelReport::satisfied, "residual <= settings.satisfied_tolerance")
      .def_readonly("solved", &ctl::LevelReport::solved,
                    "the tick solved this level (False only below where a time_budget stopped it)")
      .def("__repr__", [](const ctl::LevelReport& r) {
        return "LevelReport('" + r.name + "', residual=" + py::str(py::float_(r.residual)).cast<std::string>() +
               ", satisfied=" + (r.satisfied ? "True" : "False") + (r.solved ? "" : ", solved=False") + ")";
      });

  py::class_<ctl::ControlOutput>(m, "ControlOutput",
                                 "The answer of one tick (a copy, safe to keep); x = [qdd; tau; F_ext].")
      .def_readonly("tau", &ctl::ControlOutput::tau, "actuated joint torques (nv - 6, or nv for a fixed base)")
      .def_readonly("qdd", &ctl::ControlOutput::qdd, "joint-space accelerations (nv)")
      .def_readonly("wrenches", &ctl::ControlOutput::wrenches, "F_ext in add_contact order (see layout)")
      .def_readonly("x", &ctl::ControlOutput::x, "[qdd; tau; F_ext]")
      .def_readonly("levels", &ctl::ControlOutput::levels, "one LevelReport per task level (level 0 not listed)")
      .def_readonly("levels_solved", &ctl::ControlOutput::levels_solved,
                    "task levels solved, from the first: all unless a time_budget stopped the tick")
      .def_readonly("solve_time", &ctl::ControlOutput::solve_time, "seconds for the whole tick (C++)")
      .def("__repr__", [](const ctl::ControlOutput& o) {
        return "ControlOutput(levels=" + std::to_string(o.levels.size()) +
               ", solve_time=" + py::str(py::float_(o.solve_time)).cast<std::string>() + ")";
      });

  py::class_<ctl::HierarchyLevel>(m, "HierarchyLevel",
                                  "One level of a tick's problem on x = [qdd; tau; F_ext]: A x = b and\n"
                                  "lower <= C x <= upper (absent bounds are +-inf; no rows: shape (0, len(x))).")
      .def_readonly("name", &ctl::HierarchyLevel::name)
      .def_readonly("A", &ctl::HierarchyLevel::A)
      .def_readonly("b", &ctl::HierarchyLevel::b)
      .def_readonly("C", &ctl::HierarchyLevel::C)
      .def_readonly("lower", &ctl::HierarchyLevel::lower)
      .def_readonly("upper", &ctl::HierarchyLevel::upper)
      .def("__repr__", [](const ctl::HierarchyLevel& l) {
        return "HierarchyLevel('" + l.name + "', equalities=" + std::to_string(l.A.rows()) +
               ", inequalities=" + std::to_string(l.C.rows()) + ")";
      });
}

void bindSettings(py::module_& m) {
  py::class_<ctl::ControllerSettings>(
      m, "ControllerSettings", "Tolerances and weights of WholeBodyController (include/dbm/control/settings.hpp).")
      .def(py::init<>())
      .def_readwrite("satisfied_tolerance", &ctl::ControllerSettings::satisfied_tolerance,
                     "a level is satisfied when its residual is at most this")
      .def_readwrite("force_weight", &ctl::ControllerSettings::force_weight,
                     "tie-break: minimise |tau|^2 + force_weight |F_ext|^2 (> 0)")
      .def_readwrite("level_regularization", &ctl::ControllerSettings::level_regularization,
                     "relative weight of the tie-break inside each equality level's QP (> 0)")
      .def_readwrite("rank_tolerance", &ctl::ControllerSettings::rank_tolerance,
                     "singular values below this (relative) count as zero")
      .def_property(
          "hull_backend", [](const ctl::ControllerSettings& s) { return std::string(dbm::toString(s.hull_backend)); },
          [](ctl::ControllerSettings& s, const std::string& name) { s.hull_backend = dbm::parseHullBackend(name); },
          "'qhull' or 'cgal': the convex-hull engine of the contacts' DBMs")
      .def_readwrite("qp", &ctl::ControllerSettings::qp, "settings of the internal QP solves");
}

}  // namespace

void bindControl(py::module_& m) {
  bindSettings(m);
  bindTasks(m);
  bindResults(m);

  py::class_<PyController>(m, "WholeBodyController",
                           "The whole-body controller (paper section 4, Algorithm 1): at every tick, torques\n"
                           "that keep every contact stable and meet a strict priority list of tasks.\n\n"
                           "ctrl = WholeBodyController(model); ctrl.add_contact('left_sole', contact); ...\n"
                           "ctrl.set_tasks([TorqueLimits(), ContactStability(), ComTask(...), ...])\n"
                           "out = ctrl.compute(q, v)   # out.tau, out.qdd, out.wrenches, out.levels\n\n"
                           "The problem of a tick is on x = [qdd; tau; F_ext]; level 0 is the dynamics\n"
                           "H qdd + h0 = S' tau + Jbar' F_ext and Jbar qdd + Jbardot v = 0, then one level per\n"
                           "entry of the task list; each level is optimal among the answers optimal for the\n"
                           "levels above it (see include/dbm/control/whole_body_controller.hpp).")
      .def(py::init([](const dbm::Model& model, const std::optional<ctl::ControllerSettings>& settings) {
             return std::make_unique<PyController>(model, settings ? *settings : ctl::ControllerSettings());
           }),
           py::arg("model"), py::arg("settings") = py::none(), "Copies the model.")
      .def_property_readonly(
          "model", [](PyController& c) { return c.read([](const auto& w) { return w.model(); }); },
          "a copy of the model")
      .def_property_readonly(
          "settings", [](PyController& c) { return c.read([](const auto& w) { return w.settings(); }); },
          "a copy of the settings")
      .def("add_contact", &PyController::addContact, py::arg("frame"), py::arg("contact"),
           py::arg("surface_rotation") = py::none(),
           "Adds a contact held by the model frame `frame` (also its name), at that frame's placement\n"
           "at the current q. A point contact's friction pyramid is oriented by surface_rotation (a\n"
           "world rotation whose z axis is the surface normal), by default by the frame's rotation.\n"
           "Takes effect at the next tick; returns the contact's index. ValueError (nothing changed)\n"
           "for an unknown frame, a duplicate name, a surface_rotation that is no rotation or given\n"
           "for a line or surface contact.")
      .def("remove_contact", &PyController::removeContact, py::arg("name"),
           "Removes the named contact (ValueError when there is none); takes effect at the next tick.")
      .def("has_contact", &PyController::hasContact, py::arg("name"))
      .def_property_readonly("layout", &PyController::layout,
                             "[(name, offset, size)]: where each contact's wrench sits in F_ext (size 3 for a\n"
                             "point contact's force, 6 for a line or surface contact's force and moment)")
      .def_property_readonly("stance", &PyController::stance,
                             "a copy of the contacts with their DBMs, placed as at the last tick (or as added)")
      .def("set_tasks", &PyController::setTasks, py::arg("levels"),
           "Replaces the task list: one entry per priority level, highest first, each a task or a\n"
           "list of tasks sharing the level. The tasks are copied. ValueError (the previous list\n"
           "stays) for an empty list or level, unknown frames, duplicate names, negative gains,\n"
           "targets or limits of the wrong size; TypeError for an entry that is no task.")
      .def("task", &PyController::task, py::arg("name"),
           "The controller's own task of that name: change its targets or gains in place between\n"
           "ticks (name, frame and mask are fixed); compute() reads it. ValueError for an unknown name.")
      .def("compute", &PyController::compute, py::arg("q"), py::arg("v"), py::arg("time_budget") = py::none(),
           "One tick at state (q, v): the lexicographically optimal x = [qdd; tau; F_ext] and every\n"
           "level's residual (a ControlOutput). Runs without the GIL. ValueError (nothing changed) for\n"
           "q or v of the wrong size or not finite, no task list, or tasks made invalid in place.\n"
           "time_budget (seconds, > 0): an anytime tick. Once it is spent no further level starts and the\n"
           "answer holds the levels solved so far (out.levels_solved); the dynamics, torque limits and\n"
           "contact stability above the first equality level always hold. ValueError for <= 0 or NaN.")
      .def_property_readonly("output", &PyController::output, "the last tick's answer (a copy)")
      .def("hierarchy", &PyController::hierarchy, py::arg("q"), py::arg("v"),
           "The problem compute(q, v) solves, as a list of HierarchyLevel (level 0, the dynamics, then\n"
           "one per task-list entry) on x = [qdd; tau; F_ext]. Changes neither the answer nor the warm\n"
           "starts.")
      .def_property_readonly(
          "acceleration_size",
          [](PyController& c) { return c.read([](const auto& w) { return w.accelerationSize(); }); }, "len(qdd) = nv")
      .def_property_readonly(
          "torque_size", [](PyController& c) { return c.read([](const auto& w) { return w.torqueSize(); }); },
          "len(tau): nv - 6 (floating base) or nv")
      .def_property_readonly(
          "wrench_size", [](PyController& c) { return c.read([](const auto& w) { return w.wrenchSize(); }); },
          "len(F_ext)")
      .def("__repr__", [](PyController& c) {
        return c.read([](const ctl::WholeBodyController& w) {
          return "WholeBodyController('" + w.model().name + "', contacts=" + std::to_string(w.layout().size()) +
                 ", levels=" + std::to_string(w.levels().size()) + ")";
        });
      });
}

}  // namespace dynbal_bindings
