// Python bindings of the robot model and the rigid-body algorithms. Every function takes the
// configuration (and velocity) explicitly and recomputes the kinematics it needs, so calls are
// independent of each other; numpy arrays in, fresh numpy arrays out.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/robots.hpp>
#include <dbm/dynamics/model.hpp>

#include <stdexcept>

#include "bindings.hpp"

namespace py = pybind11;

namespace dynbal_bindings {
namespace {

using Vector = Eigen::Ref<const Eigen::VectorXd>;

dbm::Reference parseReference(const std::string& reference) {
  if (reference == "world_aligned") return dbm::Reference::WorldAligned;
  if (reference == "local") return dbm::Reference::Local;
  throw std::invalid_argument("reference must be 'world_aligned' or 'local', got '" + reference + "'");
}

Eigen::MatrixXd jacobian(const dbm::Model& model, dbm::Data& data, const Vector& q, int frame,
                         const std::string& reference) {
  const dbm::Reference ref = parseReference(reference);
  dbm::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(6, model.nv);
  dbm::frameJacobian(model, data, frame, ref, J);
  return J;
}

dbm::Vector6d accelerationBias(const dbm::Model& model, dbm::Data& data, const Vector& q, const Vector& v, int frame,
                               const std::string& reference) {
  const dbm::Reference ref = parseReference(reference);
  dbm::forwardKinematics(model, data, q, v);
  return dbm::frameAccelerationBias(model, data, frame, ref);
}

dbm::Vector6d velocity(const dbm::Model& model, dbm::Data& data, const Vector& q, const Vector& v, int frame,
                       const std::string& reference) {
  const dbm::Reference ref = parseReference(reference);
  dbm::forwardKinematics(model, data, q, v);
  return dbm::frameVelocity(model, data, frame, ref);
}

Eigen::Matrix4d placement(const dbm::Model& model, dbm::Data& data, const Vector& q, int frame) {
  dbm::forwardKinematics(model, data, q);
  return dbm::framePlacement(model, data, frame).matrix();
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
      .def_property_readonly("vertices", [](const dbm::ContactSite& s) { return Eigen::MatrixXd(s.vertices); },
                             "(n, 2) array of vertices in the frame's x-y plane, metres.")
      .def("__repr__", [](const dbm::ContactSite& s) {
        return "ContactSite('" + s.name + "', frame='" + s.frame + "', " + std::to_string(s.vertices.rows()) +
               " vertices)";
      });

  py::class_<dbm::Data>(m, "Data", "Preallocated workspace of the algorithms for one model (one per thread).")
      .def_property_readonly("H", [](const dbm::Data& d) { return d.H; }, "Joint-space inertia of the last crba/compute_all_terms.")
      .def_property_readonly("nle", [](const dbm::Data& d) { return d.nle; }, "h0 of the last nonlinear_effects/compute_all_terms.")
      .def_property_readonly("tau", [](const dbm::Data& d) { return d.tau; }, "Result of the last rnea.")
      .def_property_readonly("com", [](const dbm::Data& d) { return d.com; })
      .def_property_readonly("com_velocity", [](const dbm::Data& d) { return d.com_velocity; })
      .def_property_readonly("com_acceleration_bias", [](const dbm::Data& d) { return d.com_acceleration_bias; })
      .def_property_readonly("com_jacobian", [](const dbm::Data& d) { return Eigen::MatrixXd(d.Jcom); })
      .def_property_readonly("centroidal_momentum", [](const dbm::Data& d) { return d.centroidal_momentum; })
      .def_property_readonly("centroidal_momentum_matrix", [](const dbm::Data& d) { return Eigen::MatrixXd(d.Ag); });

  py::class_<dbm::Model>(m, "Model",
                         "Robot model: kinematic tree, inertias, limits and frames (Pinocchio conventions: "
                         "q = [base position, quaternion x y z w, joints], v = [base linear, base angular "
                         "(base frame), joints]).")
      .def_static(
          "from_urdf",
          [](const std::string& path, bool floating_base) {
            return dbm::Model::fromUrdf(path, dbm::UrdfOptions{floating_base});
          },
          py::arg("path"), py::arg("floating_base") = true,
          "Load a URDF file; floating_base adds a 6-DoF free joint 'root_joint' above the root link. "
          "Raises ValueError naming the file and the bad link or joint.")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, bool floating_base) {
            return dbm::Model::fromUrdfString(xml, dbm::UrdfOptions{floating_base});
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
      .def("neutral", &dbm::neutralConfiguration, "Base at the origin, identity orientation, joints at 0 (within limits).")
      .def("random_configuration", &dbm::randomConfiguration, py::arg("seed") = 0,
           "Joints uniform within limits, uniform base orientation, base position in [-1, 1]^3.")
      .def("data", [](const dbm::Model& mo) { return dbm::Data(mo); }, "A new workspace for this model.")
      .def("__repr__", [](const dbm::Model& mo) {
        return "Model('" + mo.name + "', nq=" + std::to_string(mo.nq) + ", nv=" + std::to_string(mo.nv) + ")";
      });

  m.def("crba", [](const dbm::Model& mo, dbm::Data& d, const Vector& q) { return Eigen::MatrixXd(dbm::crba(mo, d, q)); },
        py::arg("model"), py::arg("data"), py::arg("q"), "Joint-space inertia H(q), full and symmetric.");
  m.def("nonlinear_effects",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
          return Eigen::VectorXd(dbm::nonlinearEffects(mo, d, q, v));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "h0(q, v) = C(q, v) v + g(q).");
  m.def("rnea",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v, const Vector& a) {
          return Eigen::VectorXd(dbm::rnea(mo, d, q, v, a));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), "Inverse dynamics H a + h0.");
  m.def("gravity_torques",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q) { return Eigen::VectorXd(dbm::gravityTorques(mo, d, q)); },
        py::arg("model"), py::arg("data"), py::arg("q"), "g(q).");

  const char* reference_doc = "reference: 'world_aligned' (world axes at the frame origin) or 'local' (frame axes).";
  m.def("frame_jacobian", &jacobian, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"),
        py::arg("reference") = "world_aligned", reference_doc);
  m.def(
      "frame_jacobian",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const std::string& frame, const std::string& reference) {
        return jacobian(mo, d, q, mo.frameId(frame), reference);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"), py::arg("reference") = "world_aligned",
      "6 x nv frame Jacobian, rows [linear; angular].");
  m.def("frame_acceleration_bias", &accelerationBias, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
        py::arg("frame"), py::arg("reference") = "world_aligned", reference_doc);
  m.def(
      "frame_acceleration_bias",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v, const std::string& frame,
         const std::string& reference) { return accelerationBias(mo, d, q, v, mo.frameId(frame), reference); },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("frame"),
      py::arg("reference") = "world_aligned",
      "J̇ v: classical acceleration [linear; angular] of the frame when the joint accelerations are 0.");
  m.def("frame_velocity", &velocity, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("frame"),
        py::arg("reference") = "world_aligned", reference_doc);
  m.def(
      "frame_velocity",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v, const std::string& frame,
         const std::string& reference) { return velocity(mo, d, q, v, mo.frameId(frame), reference); },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("frame"),
      py::arg("reference") = "world_aligned", "Spatial velocity [linear; angular] of the frame.");
  m.def("frame_placement", &placement, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"));
  m.def(
      "frame_placement",
      [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const std::string& frame) {
        return placement(mo, d, q, mo.frameId(frame));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"), "4 x 4 placement of the frame in the world.");

  m.def("total_mass", &dbm::totalMass, py::arg("model"));
  m.def("com", [](const dbm::Model& mo, dbm::Data& d, const Vector& q) { return Eigen::Vector3d(dbm::centerOfMass(mo, d, q)); },
        py::arg("model"), py::arg("data"), py::arg("q"), "Centre of mass in the world.");
  m.def("com_velocity",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
          return Eigen::Vector3d(dbm::centerOfMassVelocity(mo, d, q, v));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"));
  m.def("com_jacobian",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
          return Eigen::MatrixXd(dbm::centerOfMassJacobian(mo, d, q));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), "3 x nv Jacobian of the centre of mass.");
  m.def("com_acceleration_bias",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
          return Eigen::Vector3d(dbm::centerOfMassAccelerationBias(mo, d, q, v));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "J̇_C v: CoM acceleration when q̈ = 0.");
  m.def("centroidal_momentum",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q, const Vector& v) {
          return dbm::Vector6d(dbm::centroidalMomentum(mo, d, q, v));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
        "[linear; angular about the CoM] momentum in world axes.");
  m.def("centroidal_momentum_matrix",
        [](const dbm::Model& mo, dbm::Data& d, const Vector& q) {
          return Eigen::MatrixXd(dbm::centroidalMomentumMatrix(mo, d, q));
        },
        py::arg("model"), py::arg("data"), py::arg("q"), "6 x nv A_G with centroidal momentum = A_G v.");
  m.def("compute_all_terms", &dbm::computeAllTerms, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
        "One tick: fills data.H, data.nle, data.com*, data.centroidal_* from one forward pass.");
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
