// Python bindings of the robot model and the rigid-body algorithms, with the C++ naming rule
// (dbm/dynamics.hpp): functions taking q run a pass and write data, get_* read the last pass,
// data.* are read-only views of what the last pass wrote. Functions return fresh numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/dynamics/robots.hpp>

#include <stdexcept>
#include <string>
#include <variant>

#include "bindings.hpp"
#include "gil.hpp"

namespace py = pybind11;

namespace dynbal_bindings {
namespace {

using Vector = Eigen::Ref<const Eigen::VectorXd>;

dbm::Reference parseReference(const std::string& reference) {
  if (reference == "world_aligned") return dbm::Reference::WorldAligned;
  if (reference == "local") return dbm::Reference::Local;
  throw std::invalid_argument("reference must be 'world_aligned' or 'local', got '" + reference + "'");
}

// A frame is given by name or by index.
using FrameArg = std::variant<int, std::string>;

int frameIndex(const dbm::Model& model, const FrameArg& frame) {
  if (const int* index = std::get_if<int>(&frame)) return *index;  // range checked by the C++ call
  return model.frameId(std::get<std::string>(frame));
}

// The get_* readers; the compute_frame_* conveniences run forwardKinematics and then call them.
Eigen::Matrix4d placement(const dbm::Model& model, const dbm::Data& data, const FrameArg& frame) {
  return dbm::getFramePlacement(model, data, frameIndex(model, frame)).matrix();
}

dbm::Vector6d velocity(const dbm::Model& model, const dbm::Data& data, const FrameArg& frame,
                       dbm::Reference reference) {
  return dbm::getFrameVelocity(model, data, frameIndex(model, frame), reference);
}

Eigen::MatrixXd jacobian(const dbm::Model& model, const dbm::Data& data, const FrameArg& frame,
                         dbm::Reference reference) {
  Eigen::MatrixXd J(6, model.nv);  // every entry written by getFrameJacobian, returned without a copy
  dbm::getFrameJacobian(model, data, frameIndex(model, frame), reference, J);
  return J;
}

dbm::Vector6d accelerationBias(const dbm::Model& model, const dbm::Data& data, const FrameArg& frame,
                               dbm::Reference reference) {
  return dbm::getFrameAccelerationBias(model, data, frameIndex(model, frame), reference);
}

// An old name kept working: calls `replacement` with the same arguments after a DeprecationWarning.
void defineDeprecatedAlias(py::module_& m, const char* name, const char* replacement) {
  const py::object target = m.attr(replacement);
  const std::string message = std::string("dynbal.") + name + " is deprecated, use dynbal." + replacement +
                              " (same arguments)";
  m.def(
      name,
      [target, message](py::args args, py::kwargs kwargs) {
        if (PyErr_WarnEx(PyExc_DeprecationWarning, message.c_str(), 1) < 0) throw py::error_already_set();
        return target(*args, **kwargs);
      },
      ("Deprecated alias of " + std::string(replacement) + ".").c_str());
}

dbm::Model humanoidModel() {
  // The Python side knows where the package data lives (next to the installed package).
  const std::string path = py::module_::import("dynbal.robots").attr("humanoid_urdf_path")().cast<std::string>();
  return dbm::Model::fromUrdf(path);
}

}  // namespace

void bindDynamics(py::module_& m) {
  py::class_<dbm::ContactSite>(m, "ContactSite",
                               "A contact site declared with the model: a convex polygon (counter-clockwise) in the "
                               "x-y plane of `frame`; z = 0 is the contact surface and +z points into the robot. "
                               "One vertex means a point contact.")
      .def_readonly("name", &dbm::ContactSite::name)
      .def_readonly("frame", &dbm::ContactSite::frame)
      .def_property_readonly(
          "vertices", [](const dbm::ContactSite& s) { return Eigen::MatrixXd(s.vertices); },
          "(n, 2) array of vertices in the frame's x-y plane, metres.")
      .def("__repr__", [](const dbm::ContactSite& s) {
        return "ContactSite('" + s.name + "', frame='" + s.frame + "', " + std::to_string(s.vertices.rows()) +
               " vertices)";
      });

  // Read-only views of Data's buffers (no copy; they keep data alive). Data never reallocates,
  // so a view stays valid, and shows what the latest pass wrote: .copy() keeps a value.
  py::class_<dbm::Data>(m, "Data",
                        "Preallocated workspace of the algorithms for one model (one per thread). Its array "
                        "properties are read-only views of what the last pass wrote (the next pass overwrites them).")
      .def_property_readonly(
          "H", [](const dbm::Data& d) -> const Eigen::MatrixXd& { return d.H; },
          "Joint-space inertia of the last crba / compute_inertia_matrix / compute_all_terms.")
      .def_property_readonly(
          "nle", [](const dbm::Data& d) -> const Eigen::VectorXd& { return d.nle; },
          "h0 of the last nonlinear_effects / compute_all_terms.")
      .def_property_readonly(
          "tau", [](const dbm::Data& d) -> const Eigen::VectorXd& { return d.tau; },
          "Result of the last rnea / gravity_torques.")
      .def_property_readonly("com", [](const dbm::Data& d) -> const Eigen::Vector3d& { return d.com; })
      .def_property_readonly("com_velocity",
                             [](const dbm::Data& d) -> const Eigen::Vector3d& { return d.com_velocity; })
      .def_property_readonly("com_acceleration_bias",
                             [](const dbm::Data& d) -> const Eigen::Vector3d& { return d.com_acceleration_bias; })
      .def_property_readonly("com_jacobian",
                             [](const dbm::Data& d) -> const Eigen::Matrix<double, 3, Eigen::Dynamic>& {
                               return d.Jcom;
                             })
      .def_property_readonly("centroidal_momentum",
                             [](const dbm::Data& d) -> const dbm::Vector6d& { return d.centroidal_momentum; })
      .def_property_readonly("centroidal_momentum_matrix",
                             [](const dbm::Data& d) -> const Eigen::Matrix<double, 6, Eigen::Dynamic>& {
                               return d.Ag;
                             });

  py::class_<dbm::Model>(m, "Model",
                         "Robot model: kinematic tree, inertias, limits and frames (Pinocchio conventions: "
                         "q = [base position, quaternion x y z w, joints], v = [base linear, base angular "
                         "(base frame), joints]).")
      .def_static(
          "from_urdf",
          [](const std::string& path, bool floating_base) {
            return withoutGil([&] { return dbm::Model::fromUrdf(path, dbm::UrdfOptions{floating_base}); });
          },
          py::arg("path"), py::arg("floating_base") = true,
          "Load a URDF file; floating_base adds a 6-DoF free joint 'root_joint' above the root link. "
          "Raises ValueError naming the file and the bad link or joint.")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, bool floating_base) {
            return withoutGil([&] { return dbm::Model::fromUrdfString(xml, dbm::UrdfOptions{floating_base}); });
          },
          py::arg("xml"), py::arg("floating_base") = true, "Load a URDF given as text.")
      .def_static("humanoid", &humanoidModel, "The built-in 33-DoF humanoid (75 kg, 1.75 m, Winter's tables).")
      .def_readonly("nq", &dbm::Model::nq)
      .def_readonly("nv", &dbm::Model::nv)
      .def_readonly("njoints", &dbm::Model::njoints, "Joints including the world (index 0).")
      .def_readonly("name", &dbm::Model::name)
      .def_readonly("floating_base", &dbm::Model::floating_base)
      .def_readonly("total_mass", &dbm::Model::total_mass)
      .def_property_readonly("gravity", [](const dbm::Model& mo) { return mo.gravity; })
      .def_property_readonly("joint_names", &dbm::Model::jointNames, "Joints with degrees of freedom, in q/v order.")
      .def_property_readonly("frame_names", &dbm::Model::frameNames)
      .def_readonly("contact_sites", &dbm::Model::contact_sites)
      .def("contact_site", &dbm::Model::contactSite, py::arg("name"), py::return_value_policy::copy)
      .def_readonly("lower_position_limit", &dbm::Model::lower_position_limit)
      .def_readonly("upper_position_limit", &dbm::Model::upper_position_limit)
      .def_readonly("velocity_limit", &dbm::Model::velocity_limit)
      .def_readonly("effort_limit", &dbm::Model::effort_limit)
      .def("joint_q_index", &dbm::Model::jointQIndex, py::arg("name"), "First index of the joint in q.")
      .def("joint_v_index", &dbm::Model::jointVIndex, py::arg("name"), "First index of the joint in v.")
      .def("frame_id", &dbm::Model::frameId, py::arg("name"))
      .def("has_frame", &dbm::Model::hasFrame, py::arg("name"))
      .def(
          "add_frame",
          [](dbm::Model& mo, const std::string& name, const std::string& parent, const Eigen::Vector3d& translation,
             const Eigen::Matrix3d& rotation) {
            return mo.addFrame(name, parent, dbm::Transform(rotation, translation));
          },
          py::arg("name"), py::arg("parent_frame"), py::arg("translation") = Eigen::Vector3d::Zero(),
          py::arg("rotation") = Eigen::Matrix3d::Identity(),
          "Add a frame rigidly attached to parent_frame at (rotation, translation); returns its index.")
      .def("neutral", &dbm::neutralConfiguration,
           "Base at the origin, identity orientation, joints at 0 (within limits).")
      .def("random_configuration", &dbm::randomConfiguration, py::arg("seed") = 0,
           "Joints uniform within limits, uniform base orientation, base position in [-1, 1]^3.")
      .def(
          "data", [](const dbm::Model& mo) { return dbm::Data(mo); }, "A new workspace for this model.")
      .def("__repr__", [](const dbm::Model& mo) {
        return "Model('" + mo.name + "', nq=" + std::to_string(mo.nq) + ", nv=" + std::to_string(mo.nv) + ")";
      });

  // ---- passes over the whole model: they take q (and v) and write data ----
  m.def(
      "forward_kinematics",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
        exclusively(&d, [&] { dbm::forwardKinematics(mo, d, q); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"),
      "Joint placements and motion subspaces at q, for get_frame_placement / get_frame_jacobian.");
  m.def(
      "forward_kinematics",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
        exclusively(&d, [&] { dbm::forwardKinematics(mo, d, q, v); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
      "As forward_kinematics(model, data, q), plus velocities and q̈ = 0 accelerations, for get_frame_velocity "
      "and get_frame_acceleration_bias.");
  m.def(
      "compute_all_terms",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
        exclusively(&d, [&] { dbm::computeAllTerms(mo, d, q, v); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
      "One tick: forward_kinematics(q, v), then data.H, data.nle, data.com*, data.centroidal_* from it; the "
      "get_* functions read any frame afterwards.");
  m.def(
      "crba",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
        return exclusively(&d, [&] { return Eigen::MatrixXd(dbm::crba(mo, d, q)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "Joint-space inertia H(q), full and symmetric.");
  m.def(
      "compute_inertia_matrix",
      [](const dbm::Model& mo, dbm::Data& d) {
        return exclusively(&d, [&] { return Eigen::MatrixXd(dbm::computeInertiaMatrix(mo, d)); });
      },
      py::arg("model"), py::arg("data"), "H from the last forward_kinematics pass (crba without the pass).");
  m.def(
      "nonlinear_effects",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
        return exclusively(&d, [&] { return Eigen::VectorXd(dbm::nonlinearEffects(mo, d, q, v)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "h0(q, v) = C(q, v) v + g(q).");
  m.def(
      "rnea",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v, const Vector& a) {
        return exclusively(&d, [&] { return Eigen::VectorXd(dbm::rnea(mo, d, q, v, a)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), "Inverse dynamics H a + h0.");
  m.def(
      "gravity_torques",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
        return exclusively(&d, [&] { return Eigen::VectorXd(dbm::gravityTorques(mo, d, q)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "g(q).");

  // ---- frames: get_* read the last pass; compute_frame_* run forward_kinematics first ----
  // reference: 'world_aligned' (world axes at the frame origin) or 'local' (the frame's axes).
  m.def("get_frame_placement", &placement, py::arg("model"), py::arg("data"), py::arg("frame"),
        "4 x 4 placement of the frame (name or index) in the world, from the last pass.");
  m.def(
      "get_frame_velocity",
      [](const dbm::Model& mo, const dbm::Data& d, const FrameArg& frame, const std::string& reference) {
        return velocity(mo, d, frame, parseReference(reference));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("reference") = "world_aligned",
      "Spatial velocity [linear; angular] of the frame, from the last pass with v; reference 'world_aligned' "
      "(world axes at the frame origin) or 'local' (the frame's axes).");
  m.def(
      "get_frame_jacobian",
      [](const dbm::Model& mo, const dbm::Data& d, const FrameArg& frame, const std::string& reference) {
        return jacobian(mo, d, frame, parseReference(reference));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("reference") = "world_aligned",
      "6 x nv frame Jacobian, rows [linear; angular], from the last pass; reference 'world_aligned' or 'local'.");
  m.def(
      "get_frame_acceleration_bias",
      [](const dbm::Model& mo, const dbm::Data& d, const FrameArg& frame, const std::string& reference) {
        return accelerationBias(mo, d, frame, parseReference(reference));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("reference") = "world_aligned",
      "J̇ v: classical acceleration [linear; angular] of the frame when q̈ = 0, from the last pass with v; "
      "reference 'world_aligned' or 'local'.");
  m.def(
      "compute_frame_placement",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const FrameArg& frame) {
        return exclusively(&d, [&] {
          dbm::forwardKinematics(mo, d, q);
          return placement(mo, d, frame);
        });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"),
      "forward_kinematics(q), then get_frame_placement.");
  m.def(
      "compute_frame_velocity",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v, const FrameArg& frame,
         const std::string& reference) {
        const dbm::Reference ref = parseReference(reference);  // before the pass: bad input leaves data alone
        return exclusively(&d, [&] {
          dbm::forwardKinematics(mo, d, q, v);
          return velocity(mo, d, frame, ref);
        });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("frame"),
      py::arg("reference") = "world_aligned", "forward_kinematics(q, v), then get_frame_velocity.");
  m.def(
      "compute_frame_jacobian",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const FrameArg& frame, const std::string& reference) {
        const dbm::Reference ref = parseReference(reference);
        return exclusively(&d, [&] {
          dbm::forwardKinematics(mo, d, q);
          return jacobian(mo, d, frame, ref);
        });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"), py::arg("reference") = "world_aligned",
      "forward_kinematics(q), then get_frame_jacobian: one pass per call, so for several frames run one pass "
      "and call get_frame_jacobian.");
  m.def(
      "compute_frame_acceleration_bias",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v, const FrameArg& frame,
         const std::string& reference) {
        const dbm::Reference ref = parseReference(reference);
        return exclusively(&d, [&] {
          dbm::forwardKinematics(mo, d, q, v);
          return accelerationBias(mo, d, frame, ref);
        });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("frame"),
      py::arg("reference") = "world_aligned", "forward_kinematics(q, v), then get_frame_acceleration_bias.");

  // ---- centre of mass and centroidal momentum: with q (and v) they run forward_kinematics
  // first, without they start from the last pass ----
  m.def("total_mass", &dbm::totalMass, py::arg("model"));
  m.def(
      "compute_center_of_mass",
      [](const dbm::Model& mo, dbm::Data& d) {
        return exclusively(&d, [&] { return Eigen::Vector3d(dbm::computeCenterOfMass(mo, d)); });
      },
      py::arg("model"), py::arg("data"),
      "Centre of mass in the world from the last pass (with v, also data.com_velocity).");
  m.def(
      "compute_center_of_mass",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
        return exclusively(&d, [&] { return Eigen::Vector3d(dbm::computeCenterOfMass(mo, d, q)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "Centre of mass in the world.");
  m.def(
      "compute_center_of_mass_velocity",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
        return exclusively(&d, [&] { return Eigen::Vector3d(dbm::computeCenterOfMassVelocity(mo, d, q, v)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "Velocity of the centre of mass.");
  m.def(
      "compute_center_of_mass_jacobian",
      [](const dbm::Model& mo, dbm::Data& d) {
        return exclusively(&d, [&] { return Eigen::MatrixXd(dbm::computeCenterOfMassJacobian(mo, d)); });
      },
      py::arg("model"), py::arg("data"), "3 x nv Jacobian of the centre of mass, from the last pass.");
  m.def(
      "compute_center_of_mass_jacobian",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
        return exclusively(&d, [&] { return Eigen::MatrixXd(dbm::computeCenterOfMassJacobian(mo, d, q)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "3 x nv Jacobian of the centre of mass.");
  m.def(
      "compute_center_of_mass_acceleration_bias",
      [](const dbm::Model& mo, dbm::Data& d) {
        return exclusively(&d, [&] { return Eigen::Vector3d(dbm::computeCenterOfMassAccelerationBias(mo, d)); });
      },
      py::arg("model"), py::arg("data"), "J̇_C v from the last pass with v.");
  m.def(
      "compute_center_of_mass_acceleration_bias",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
        return exclusively(&d, [&] { return Eigen::Vector3d(dbm::computeCenterOfMassAccelerationBias(mo, d, q, v)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "J̇_C v: CoM acceleration when q̈ = 0.");
  m.def(
      "compute_centroidal_momentum",
      [](const dbm::Model& mo, dbm::Data& d) {
        return exclusively(&d, [&] { return dbm::Vector6d(dbm::computeCentroidalMomentum(mo, d)); });
      },
      py::arg("model"), py::arg("data"), "Centroidal momentum from the last pass with v.");
  m.def(
      "compute_centroidal_momentum",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
        return exclusively(&d, [&] { return dbm::Vector6d(dbm::computeCentroidalMomentum(mo, d, q, v)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
      "[linear; angular about the CoM] momentum in world axes.");
  m.def(
      "compute_centroidal_momentum_matrix",
      [](const dbm::Model& mo, dbm::Data& d) {
        return exclusively(&d, [&] { return Eigen::MatrixXd(dbm::computeCentroidalMomentumMatrix(mo, d)); });
      },
      py::arg("model"), py::arg("data"), "6 x nv A_G from the last pass.");
  m.def(
      "compute_centroidal_momentum_matrix",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
        return exclusively(&d, [&] { return Eigen::MatrixXd(dbm::computeCentroidalMomentumMatrix(mo, d, q)); });
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "6 x nv A_G with centroidal momentum = A_G v.");

  // The names before the compute/get rule: each ran a pass without saying so.
  for (const auto& [old_name, new_name] : {std::pair{"frame_placement", "compute_frame_placement"},
                                           {"frame_velocity", "compute_frame_velocity"},
                                           {"frame_jacobian", "compute_frame_jacobian"},
                                           {"frame_acceleration_bias", "compute_frame_acceleration_bias"},
                                           {"com", "compute_center_of_mass"},
                                           {"com_velocity", "compute_center_of_mass_velocity"},
                                           {"com_jacobian", "compute_center_of_mass_jacobian"},
                                           {"com_acceleration_bias", "compute_center_of_mass_acceleration_bias"},
                                           {"centroidal_momentum", "compute_centroidal_momentum"},
                                           {"centroidal_momentum_matrix", "compute_centroidal_momentum_matrix"}})
    defineDeprecatedAlias(m, old_name, new_name);
  m.def("integrate", py::overload_cast<const dbm::Model&, const Vector&, const Vector&>(&dbm::integrate),
        py::arg("model"), py::arg("q"), py::arg("v"), "q ⊕ v (the base moves on SE(3)).");
  m.def("difference", py::overload_cast<const dbm::Model&, const Vector&, const Vector&>(&dbm::difference),
        py::arg("model"), py::arg("q0"), py::arg("q1"), "q1 ⊖ q0: the v with integrate(q0, v) = q1.");
  m.def("neutral", &dbm::neutralConfiguration, py::arg("model"));
  m.def("random_configuration", &dbm::randomConfiguration, py::arg("model"), py::arg("seed") = 0);
  m.def("_humanoid_urdf_path_from_library", &dbm::humanoidUrdfPath);
  m.def(
      "humanoid_urdf_path",
      [] { return py::module_::import("dynbal.robots").attr("humanoid_urdf_path")().cast<std::string>(); },
      "Path of the built-in humanoid's URDF: $DBM_HUMANOID_URDF, else the copy inside the installed dynbal "
      "package, else share/dbm of the C++ install, else the source tree.");
}

}  // namespace dynbal_bindings
