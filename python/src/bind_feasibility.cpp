// dynbal.check_motion, can_break, com_offset and MotionChecker: paper section 3 (eq. 19-21).
#include "bindings.hpp"
#include "gil.hpp"

#include <dbm/feasibility/motion_batch.hpp>
#include <dbm/feasibility/motion_checker.hpp>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;

namespace dynbal_bindings {
namespace {
// A 3-vector argument of the feasibility calls (called per control tick, so the conversion
// matters): a float64 numpy array of shape (3,), or a list or tuple of three floats or ints, is
// read directly; anything else goes through pybind11's Eigen caster (same rules and errors).
struct Vec3Arg {
  Eigen::Vector3d v;
};
}  // namespace
}  // namespace dynbal_bindings

namespace pybind11::detail {
template <>
struct type_caster<dynbal_bindings::Vec3Arg> {
  using Eigen3 = type_caster<Eigen::Vector3d>;
  PYBIND11_TYPE_CASTER(dynbal_bindings::Vec3Arg, Eigen3::name);

  bool load(handle src, bool convert) {
    if (loadDirect(src)) return true;
    Eigen3 eigen;
    if (!eigen.load(src, convert)) return false;
    value.v = static_cast<Eigen::Vector3d&>(eigen);
    return true;
  }
  static handle cast(const dynbal_bindings::Vec3Arg& src, return_value_policy policy, handle parent) {
    return Eigen3::cast(src.v, policy, parent);
  }

 private:
  bool loadDirect(handle src) {
    if (isinstance<array_t<double>>(src)) {  // native float64 (any strides)
      const auto a = reinterpret_borrow<array>(src);
      if (a.ndim() != 1 || a.shape(0) != 3) return false;
      const char* data = static_cast<const char*>(a.data());
      for (int i = 0; i < 3; ++i) std::memcpy(&value.v[i], data + i * a.strides(0), sizeof(double));
      return true;
    }
    if (!PyList_CheckExact(src.ptr()) && !PyTuple_CheckExact(src.ptr())) return false;
    if (PySequence_Fast_GET_SIZE(src.ptr()) != 3) return false;
    PyObject** items = PySequence_Fast_ITEMS(src.ptr());
    for (int i = 0; i < 3; ++i) {
      if (PyFloat_CheckExact(items[i])) {
        value.v[i] = PyFloat_AS_DOUBLE(items[i]);
      } else if (PyLong_CheckExact(items[i])) {
        value.v[i] = PyLong_AsDouble(items[i]);
        if (value.v[i] == -1.0 && PyErr_Occurred()) {  // too large for a double: let numpy decide
          PyErr_Clear();
          return false;
        }
      } else {
        return false;
      }
    }
    return true;
  }
};
}  // namespace pybind11::detail

namespace dynbal_bindings {

namespace {
using Vec3 = Eigen::Vector3d;

// A C++ message with MotionDemand's field names turned into this module's argument names.
std::string withArgumentNames(std::string message) {
  // (the batch's plurals follow: com_accelerations -> com_accs, angular_momentum_rates -> angmom_rates)
  const std::pair<const char*, const char*> names[] = {{"com_acceleration", "com_acc"},
                                                       {"angular_momentum_rate", "angmom_rate"}};
  for (const auto& [field, argument] : names)
    for (std::size_t at = message.find(field); at != std::string::npos; at = message.find(field, at))
      message.replace(at, std::strlen(field), argument);
  return message;
}

// The demand, checked here so that a bad one is named by its Python argument.
dbm::MotionDemand demandFrom(double mass, const Vec3Arg& com, const Vec3Arg& acc, const Vec3Arg& ldot,
                             const Vec3Arg& gravity) {
  dbm::MotionDemand d;
  d.mass = mass;
  d.com = com.v;
  d.com_acceleration = acc.v;
  d.angular_momentum_rate = ldot.v;
  d.gravity = gravity.v;
  try {
    d.validate();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(withArgumentNames(e.what()));
  }
  return d;
}

// bound=None: free; a number: the same box on every axis; three numbers: one per axis.
Vec3 boxFrom(const py::object& bound) {
  if (bound.is_none()) return Vec3::Constant(dbm::kInf);
  if (py::isinstance<py::float_>(bound) || py::isinstance<py::int_>(bound)) return Vec3::Constant(bound.cast<double>());
  return bound.cast<Vec3>();
}

#define DYNBAL_DEMAND_ARGS                                                                    \
  py::kw_only(), py::arg("mass"), py::arg("com"), py::arg("com_acc") = Vec3Arg{Vec3::Zero()}, \
                                                  py::arg("angmom_rate") = Vec3Arg {          \
    Vec3::Zero()                                                                              \
  }
#define DYNBAL_GRAVITY_ARG \
  py::arg("gravity") = Vec3Arg { Vec3(0, 0, -9.81) }
}  // namespace

void bindFeasibility(py::module_& m) {
  py::class_<dbm::MotionCheck>(m, "MotionCheck", "Outcome of the margin LP (eq. 19 with a margin).")
      .def_readonly("feasible", &dbm::MotionCheck::feasible, "a valid F_ext exists (margin >= -tolerance)")
      .def_readonly("margin", &dbm::MotionCheck::margin,
                    "largest t with Zbar F_ext >= t (unit rows), capped at max(1, |m (a - g)|); -inf when the "
                    "equalities cannot hold")
      .def_readonly("wrenches", &dbm::MotionCheck::wrenches, "F_ext achieving the margin, in the stance's add() order")
      .def_property_readonly("status", [](const dbm::MotionCheck& c) { return std::string(dbm::toString(c.status)); })
      .def("__repr__", [](const dbm::MotionCheck& c) {
        return std::string("MotionCheck(feasible=") + (c.feasible ? "True" : "False") +
               ", margin=" + std::to_string(c.margin) + ")";
      });

  py::class_<dbm::ComOffset>(m, "ComOffset", "Outcome of eq. 21 with the smallest CoM shift.")
      .def_readonly("feasible", &dbm::ComOffset::feasible, "some shift (within the bound) makes the motion feasible")
      .def_readonly("delta", &dbm::ComOffset::delta, "the smallest shift r_D - r_C (zeros when infeasible)")
      .def_readonly("wrenches", &dbm::ComOffset::wrenches, "F_ext for the shifted CoM")
      .def_property_readonly("status", [](const dbm::ComOffset& c) { return std::string(dbm::toString(c.status)); })
      .def("__repr__", [](const dbm::ComOffset& c) {
        return std::string("ComOffset(feasible=") + (c.feasible ? "True" : "False") + ")";
      });

  py::class_<dbm::MotionChecker>(m, "MotionChecker",
                                 "Feasibility programs on one stance with preallocated LP/QP workspaces\n"
                                 "(no heap allocation per call in C++; consecutive calls warm-start).")
      .def(py::init([](const dbm::Stance& stance, double tolerance) {
             const dbm::Stance copy = stance;  // taken with the GIL: the programs are built without it
             return withoutGil([&] { return dbm::MotionChecker(copy, tolerance); });
           }),
           py::arg("stance"), py::arg("tolerance") = 1e-9)
      .def(
          "check",
          [](dbm::MotionChecker& c, double mass, const Vec3Arg& com, const Vec3Arg& acc, const Vec3Arg& ldot,
             const Vec3Arg& g) {
            const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
            return exclusively(&c, [&] { return c.check(d); });
          },
          DYNBAL_DEMAND_ARGS, DYNBAL_GRAVITY_ARG)
      .def(
          "can_break",
          [](dbm::MotionChecker& c, const std::string& name, double mass, const Vec3Arg& com, const Vec3Arg& acc,
             const Vec3Arg& ldot, const Vec3Arg& g) {
            const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
            return exclusively(&c, [&] { return c.canBreak(name, d); });
          },
          py::arg("name"), DYNBAL_DEMAND_ARGS, DYNBAL_GRAVITY_ARG)
      .def(
          "check_without",
          [](dbm::MotionChecker& c, const std::string& name, double mass, const Vec3Arg& com, const Vec3Arg& acc,
             const Vec3Arg& ldot, const Vec3Arg& g) {
            const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
            return exclusively(&c, [&] { return c.checkWithout(c.stance().indexOf(name), d); });
          },
          py::arg("name"), DYNBAL_DEMAND_ARGS, DYNBAL_GRAVITY_ARG)
      .def(
          "com_offset",
          [](dbm::MotionChecker& c, double mass, const Vec3Arg& com, const Vec3Arg& acc, const Vec3Arg& ldot,
             const py::object& bound, const Vec3Arg& g) {
            const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
            const Vec3 box = boxFrom(bound);
            return exclusively(&c, [&] { return c.comOffset(d, box); });
          },
          DYNBAL_DEMAND_ARGS, py::arg("bound") = py::none(), DYNBAL_GRAVITY_ARG);

  m.def(
      "check_motion",
      [](const dbm::Stance& s, double mass, const Vec3Arg& com, const Vec3Arg& acc, const Vec3Arg& ldot,
         const Vec3Arg& g) {
        const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
        const dbm::Stance copy = s;
        return withoutGil([&] { return dbm::checkMotion(copy, d); });
      },
      py::arg("stance"), DYNBAL_DEMAND_ARGS, DYNBAL_GRAVITY_ARG,
      "Is the CoM motion feasible on the stance (LP 19)? Returns feasible, margin and one F_ext.");
  py::class_<dbm::MotionCheckBatch>(m, "MotionCheckBatch",
                                    "Outcomes of check_motion_batch: numpy arrays with one entry (row) per demand.")
      .def_property_readonly(
          "feasible", [](const dbm::MotionCheckBatch& b) { return Eigen::Array<bool, Eigen::Dynamic, 1>(b.feasible); },
          "(N,) bool: MotionCheck.feasible of each demand")
      .def_property_readonly(
          "margin", [](const dbm::MotionCheckBatch& b) { return Eigen::VectorXd(b.margin); },
          "(N,): MotionCheck.margin of each demand (-inf when the equalities cannot hold)")
      .def_property_readonly(
          "wrenches", [](const dbm::MotionCheckBatch& b) { return Eigen::MatrixXd(b.wrenches); },
          "(N, len(F_ext)): MotionCheck.wrenches of each demand")
      .def_property_readonly(
          "status",
          [](const dbm::MotionCheckBatch& b) {
            std::vector<std::string> out;
            out.reserve(b.status.size());
            for (const dbm::QPStatus st : b.status) out.emplace_back(dbm::toString(st));
            return out;
          },
          "MotionCheck.status of each demand")
      .def("__len__", [](const dbm::MotionCheckBatch& b) { return b.margin.size(); })
      .def("__repr__", [](const dbm::MotionCheckBatch& b) {
        return "MotionCheckBatch(" + std::to_string(b.margin.size()) + " demands, " +
               std::to_string(b.feasible.count()) + " feasible)";
      });

  m.def(
      "check_motion_batch",
      [](const dbm::Stance& s, double mass, const Eigen::MatrixXd& coms, const std::optional<Eigen::MatrixXd>& accs,
         const std::optional<Eigen::MatrixXd>& ldots, std::optional<int> threads, const Vec3Arg& g, double tolerance,
         bool warm_start) {
        const Eigen::MatrixXd zeros = Eigen::MatrixXd::Zero(coms.rows(), 3);
        const dbm::Stance copy = s;
        try {
          return withoutGil([&] {
            return dbm::checkMotionBatch(copy, mass, coms, accs ? *accs : zeros, ldots ? *ldots : zeros, g.v,
                                         threads ? *threads : 0, tolerance, warm_start);
          });
        } catch (const std::invalid_argument& e) {
          throw py::value_error(withArgumentNames(e.what()));
        }
      },
      py::arg("stance"), py::arg("mass"), py::arg("coms"), py::arg("com_accs") = py::none(),
      py::arg("angmom_rates") = py::none(), py::kw_only(), py::arg("threads") = py::none(), DYNBAL_GRAVITY_ARG,
      py::arg("tolerance") = 1e-9, py::arg("warm_start") = false,
      "check_motion for N demands on one stance: row i of coms, com_accs and angmom_rates ((N, 3) arrays;\n"
      "None: zeros) with the shared mass and gravity. Entry i equals MotionChecker(stance, tolerance).check\n"
      "of demand i on a fresh checker (each demand starts cold, so the answer does not depend on threads;\n"
      "warm_start=True starts each LP from the previous demand's active set on its worker: faster along a\n"
      "trajectory, the same margins up to rounding, possibly other optimal wrenches).\n"
      "Runs on C++ worker threads (threads: their number, None or 0 for all cores), without the GIL.\n"
      "Returns a MotionCheckBatch of numpy arrays. ValueError naming the argument (and row) for a shape\n"
      "other than (N, 3), NaN or inf, mass <= 0 or threads < 0.");

  m.def(
      "can_break",
      [](const dbm::Stance& s, const std::string& name, double mass, const Vec3Arg& com, const Vec3Arg& acc,
         const Vec3Arg& ldot, const Vec3Arg& g) {
        const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
        const dbm::Stance copy = s;
        return withoutGil([&] { return dbm::canBreak(copy, name, d); });
      },
      py::arg("stance"), py::arg("name"), DYNBAL_DEMAND_ARGS, DYNBAL_GRAVITY_ARG,
      "Does the motion stay feasible without the named contact?");
  m.def(
      "com_offset",
      [](const dbm::Stance& s, double mass, const Vec3Arg& com, const Vec3Arg& acc, const Vec3Arg& ldot,
         const py::object& bound, const Vec3Arg& g) {
        const dbm::MotionDemand d = demandFrom(mass, com, acc, ldot, g);
        const Vec3 box = boxFrom(bound);
        const dbm::Stance copy = s;
        return withoutGil([&] { return dbm::comOffset(copy, d, box); });
      },
      py::arg("stance"), DYNBAL_DEMAND_ARGS, py::arg("bound") = py::none(), DYNBAL_GRAVITY_ARG,
      "The smallest CoM shift making the motion feasible (eq. 21); bound: None, a number or 3 numbers\n"
      "(|delta_i| <= bound_i).");
}

}  // namespace dynbal_bindings
