// Bindings of the DBM core: friction pyramids, contacts, balance matrices, stances.
#include <dbm/geometry.hpp>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "gil.hpp"

namespace py = pybind11;

namespace dynbal_bindings {

namespace {

dbm::FrictionCone makeCone(double mu, int faces, const std::string& orientation, std::optional<double> phase) {
  if (phase) return dbm::FrictionCone(mu, faces, *phase);
  if (orientation == "A") return dbm::FrictionCone::typeA(mu, faces);
  if (orientation == "B") return dbm::FrictionCone::typeB(mu, faces);
  throw std::invalid_argument("orientation must be 'A' or 'B' (or give phase=<radians>), got '" + orientation + "'");
}

Eigen::Vector3d orZero(const std::optional<Eigen::Vector3d>& v) { return v ? *v : Eigen::Vector3d::Zero(); }

dbm::HullBackend backendFrom(const std::string& name) { return dbm::parseHullBackend(name); }

int stanceIndex(const dbm::Stance& s, const std::variant<int, std::string>& contact) {
  if (const int* index = std::get_if<int>(&contact)) return *index;  // range-checked by the stance
  return s.indexOf(std::get<std::string>(contact));
}

}  // namespace

void bindGeometry(py::module_& m) {
  py::class_<dbm::FrictionCone>(m, "FrictionCone",
                                "An m-faced friction pyramid inscribed in the Coulomb cone |F_t| <= mu F_z.\n\n"
                                "orientation 'A' puts the edges at 2*pi*(k - 1/2)/m (faces parallel to the x and y\n"
                                "axes when m is divisible by 4); 'B' puts them at 2*pi*(k - 1)/m; phase=<radians>\n"
                                "sets the angle of the first edge directly.")
      .def(py::init(&makeCone), py::arg("mu"), py::arg("faces") = 4, py::arg("orientation") = "A",
           py::arg("phase") = py::none())
      .def_property_readonly("mu", &dbm::FrictionCone::mu)
      .def_property_readonly("faces", &dbm::FrictionCone::faces)
      .def_property_readonly("phase", &dbm::FrictionCone::phase, "Angle of the first edge (radians).")
      .def("edge", &dbm::FrictionCone::edge, py::arg("k"), "Edge k: (mu cos t_k, mu sin t_k, 1).")
      .def("span_form", &dbm::FrictionCone::spanForm, "U (3 x m): F is in the pyramid iff F = U a with a >= 0.")
      .def("face_form", &dbm::FrictionCone::faceForm, "S (m x 3), unit rows: F is in the pyramid iff S F >= 0.")
      .def_property_readonly("volume_fraction", &dbm::FrictionCone::volumeFraction,
                             "Share of the cone's volume the pyramid keeps.")
      .def_property_readonly("force_fraction", &dbm::FrictionCone::forceFraction,
                             "Share of the maximal tangential force kept in the worst direction.")
      .def("__repr__", [](const dbm::FrictionCone& c) {
        return "FrictionCone(mu=" + std::to_string(c.mu()) + ", faces=" + std::to_string(c.faces()) +
               ", phase=" + std::to_string(c.phase()) + ")";
      });

  py::class_<dbm::Contact>(m, "Contact",
                           "A point, line or surface contact in its own frame (z along the normal, points in z = 0).\n"
                           "Build one with SurfaceContact, LineContact or PointContact.")
      .def_property_readonly(
          "kind", [](const dbm::Contact& c) { return std::string(dbm::toString(c.kind())); },
          "'point', 'line' or 'surface'.")
      .def_property_readonly("vertices", &dbm::Contact::vertices,
                             "Contact points (n x 2); for a surface, the hull corners counter-clockwise.")
      .def_property_readonly("reference", &dbm::Contact::reference, "Point moments are taken about (contact frame).")
      .def_property_readonly("cone", &dbm::Contact::cone)
      .def_static("from_site", &dbm::Contact::fromSite, py::arg("site"), py::arg("cone"),
                  "The contact of a model's ContactSite in the site's frame (1 vertex: point, 2: line, more: surface).")
      .def("partial", &dbm::Contact::partial, py::arg("vertex_indices"),
           "A contact on some of this contact's vertices (1: point, 2: line, >= 3: surface).")
      .def("__repr__", [](const dbm::Contact& c) {
        return "Contact(kind='" + std::string(dbm::toString(c.kind())) +
               "', vertices=" + std::to_string(c.vertices().rows()) + ")";
      });

  m.def(
      "SurfaceContact",
      [](const dbm::MatrixX2d& vertices, const dbm::FrictionCone& cone, std::optional<Eigen::Vector3d> reference) {
        return dbm::Contact::surface(vertices, cone, orZero(reference));
      },
      py::arg("vertices"), py::arg("cone"), py::arg("reference") = py::none(),
      "A planar contact whose perimeter is the convex hull of >= 3 points (n x 2), not all collinear.");
  m.def(
      "LineContact",
      [](const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>& points, const dbm::FrictionCone& cone,
         std::optional<Eigen::Vector3d> reference) {
        return dbm::Contact::line(points.row(0).transpose(), points.row(1).transpose(), cone, orZero(reference));
      },
      py::arg("points"), py::arg("cone"), py::arg("reference") = py::none(),
      "A contact along the segment between two distinct points (2 x 2).");
  m.def(
      "PointContact",
      [](const dbm::FrictionCone& cone, std::optional<Eigen::Vector2d> location,
         std::optional<Eigen::Vector3d> reference) {
        return dbm::Contact::point(cone, location ? *location : Eigen::Vector2d::Zero(), orZero(reference));
      },
      py::arg("cone"), py::arg("location") = py::none(), py::arg("reference") = py::none(),
      "A single contact point (default: the frame origin).");

  py::class_<dbm::BalanceMatrix>(m, "BalanceMatrix",
                                 "Z w >= 0 and E w = 0 exactly when w = [Fx, Fy, Fz, Mx, My, Mz] (contact frame,\n"
                                 "moments about the contact's reference point) can be made of forces at the contact\n"
                                 "points inside their friction pyramids.")
      .def_readonly("Z", &dbm::BalanceMatrix::Z, "(k, 6) unit inequality rows, one per hull facet.")
      .def_readonly("E", &dbm::BalanceMatrix::E, "(e, 6) orthonormal equality rows; (0, 6) for a surface contact.")
      .def_readonly("reference", &dbm::BalanceMatrix::reference, "Point (contact frame) the moments are about.")
      .def("contains", &dbm::BalanceMatrix::contains, py::arg("wrench"), py::arg("tol") = dbm::kContainsTolerance,
           "True when Z w >= -tol max(1, |w|) and |E w| <= tol max(1, |w|).")
      .def("margin", &dbm::BalanceMatrix::margin, py::arg("wrench"), "min(Z w): distance to the nearest facet row.")
      .def("__repr__", [](const dbm::BalanceMatrix& b) {
        return "BalanceMatrix(Z: " + std::to_string(b.Z.rows()) + " x 6, E: " + std::to_string(b.E.rows()) + " x 6)";
      });

  m.def(
      "balance_matrix",
      [](const dbm::Contact& contact, const std::string& backend) {
        const dbm::HullBackend b = backendFrom(backend);
        const dbm::Contact copy = contact;  // what runs without the GIL is this call's own
        return withoutGil([&] { return dbm::balanceMatrix(copy, b); });
      },
      py::arg("contact"), py::arg("backend") = "qhull",
      "The Dynamic Balance Matrix of a contact; backend 'qhull' (default) or 'cgal' (exact predicates).\n"
      "Runs without the GIL.");
  m.def(
      "balance_matrices",
      [](const std::vector<dbm::Contact>& contacts, const std::string& backend, std::optional<int> threads) {
        const dbm::HullBackend b = backendFrom(backend);
        return withoutGil([&] { return dbm::balanceMatrices(contacts, b, threads ? *threads : 0); });
      },
      py::arg("contacts"), py::arg("backend") = "qhull", py::kw_only(), py::arg("threads") = py::none(),
      "balance_matrix of each contact, in order, computed on C++ worker threads (threads: their number,\n"
      "None or 0 for all cores). Runs without the GIL.");
  m.def("wrench_generators", &dbm::wrenchGenerators, py::arg("contact"),
        "(6, n*m) generators [u; r x u] of the contact wrench cone, point-major.");

  py::class_<dbm::CompositeMatrix>(m, "CompositeMatrix", "Zbar F_ext >= 0 and Ebar F_ext = 0 (eq. 16).")
      .def_readonly("Z", &dbm::CompositeMatrix::Z)
      .def_readonly("E", &dbm::CompositeMatrix::E)
      .def("__iter__", [](const dbm::CompositeMatrix& c) { return py::iter(py::make_tuple(c.Z, c.E)); });

  py::class_<dbm::StanceRows>(m, "StanceRows", "Where one contact sits in F_ext, Zbar and Ebar.")
      .def_readonly("wrench_offset", &dbm::StanceRows::wrench_offset)
      .def_readonly("wrench_size", &dbm::StanceRows::wrench_size)
      .def_readonly("inequality_offset", &dbm::StanceRows::inequality_offset)
      .def_readonly("inequality_count", &dbm::StanceRows::inequality_count)
      .def_readonly("equality_offset", &dbm::StanceRows::equality_offset)
      .def_readonly("equality_count", &dbm::StanceRows::equality_count)
      .def("__repr__", [](const dbm::StanceRows& r) {
        return "StanceRows(wrench=[" + std::to_string(r.wrench_offset) + ", +" + std::to_string(r.wrench_size) +
               "), Z=[" + std::to_string(r.inequality_offset) + ", +" + std::to_string(r.inequality_count) + "), E=[" +
               std::to_string(r.equality_offset) + ", +" + std::to_string(r.equality_count) + "))";
      });

  py::class_<dbm::Stance>(m, "Stance",
                          "Contacts placed in the world. F_ext stacks, in add() order, each contact's world-frame\n"
                          "force (3) and, for line and surface contacts, its world-frame moment (3) about the\n"
                          "contact's reference point; point contacts carry their force alone.")
      .def(py::init([](const std::string& backend) { return dbm::Stance(backendFrom(backend)); }),
           py::arg("backend") = "qhull")
      .def(
          "add",
          [](dbm::Stance& s, const dbm::Contact& contact, std::optional<Eigen::Matrix3d> rotation,
             std::optional<Eigen::Vector3d> position, std::optional<std::string> name,
             std::optional<dbm::BalanceMatrix> dbm) {
            const std::string n = name ? *name : "contact" + std::to_string(s.contactCount());
            const Eigen::Matrix3d R = rotation ? *rotation : Eigen::Matrix3d::Identity();
            const Eigen::Vector3d p = orZero(position);
            if (dbm) return s.add(n, contact, *dbm, R, p);
            // The hull without the GIL, on a copy of the contact; the stance itself only ever
            // changes with the GIL held, so calls that copy it under the GIL see it whole.
            const dbm::Contact copy = contact;
            const dbm::HullBackend backend = s.backend();
            const dbm::BalanceMatrix computed = withoutGil([&] { return dbm::balanceMatrix(copy, backend); });
            return s.add(n, contact, computed, R, p);
          },
          py::arg("contact"), py::arg("rotation") = py::none(), py::arg("position") = py::none(),
          py::arg("name") = py::none(), py::arg("dbm") = py::none(),
          "Places a contact (rotation: contact axes in world coordinates; position: frame origin).\n"
          "Its DBM is computed unless given. Without a name it is called 'contact<index>'. Returns its index.")
      .def(
          "set_placement",
          [](dbm::Stance& s, const std::variant<int, std::string>& contact, const Eigen::Matrix3d& rotation,
             const Eigen::Vector3d& position) { s.setPlacement(stanceIndex(s, contact), rotation, position); },
          py::arg("contact"), py::arg("rotation"), py::arg("position"),
          "Moves a contact (name or index) to a new placement; its DBM and layout stay.")
      .def(
          "row_range",
          [](const dbm::Stance& s, const std::variant<int, std::string>& contact) {
            return s.rowRange(stanceIndex(s, contact));
          },
          py::arg("contact"), "Where a contact (name or index) sits in F_ext, Zbar and Ebar (a StanceRows).")
      .def("without", &dbm::Stance::without, py::arg("name"), "A copy without the named contact.")
      .def("index_of", &dbm::Stance::indexOf, py::arg("name"))
      .def_property_readonly("names",
                             [](const dbm::Stance& s) {
                               std::vector<std::string> names;
                               for (const auto& c : s.contacts()) names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly(
          "layout",
          [](const dbm::Stance& s) {
            py::list out;
            for (const auto& c : s.contacts()) out.append(py::make_tuple(c.name, c.offset, c.size));
            return out;
          },
          "[(name, offset, size)] of each contact's slice of F_ext.")
      .def(
          "balance_matrix",
          [](const dbm::Stance& s, const std::string& name) { return s.contact(s.indexOf(name)).dbm; }, py::arg("name"),
          "The named contact's DBM (contact frame).")
      .def(
          "reference_point",
          [](const dbm::Stance& s, const std::string& name) { return s.contact(s.indexOf(name)).referencePoint(); },
          py::arg("name"),
          "World point the named contact's wrench refers to (moment reference; a point contact's location).")
      .def_property_readonly("wrench_size", &dbm::Stance::wrenchSize, "len(F_ext).")
      .def("__len__", &dbm::Stance::contactCount)
      .def("composite_matrix", py::overload_cast<>(&dbm::Stance::compositeMatrix, py::const_),
           "Zbar and Ebar on F_ext (a CompositeMatrix; unpacks as Z, E).")
      .def("contact_matrix", py::overload_cast<const Eigen::Vector3d&>(&dbm::Stance::contactMatrix, py::const_),
           py::arg("com"), "G_C (6 x len(F_ext)): the total contact wrench about com.");

  m.def(
      "yaw_torque_range",
      [](const dbm::BalanceMatrix& dbm, const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>& cops,
         const Eigen::Vector2d& tangential, double normal) {
        const Eigen::Index n = cops.rows();
        Eigen::VectorXd lower(n), upper(n);
        for (Eigen::Index i = 0; i < n; ++i) {
          const dbm::TorqueInterval t = dbm::yawTorqueRange(dbm, cops.row(i).transpose(), tangential, normal);
          lower(i) = t.empty ? std::numeric_limits<double>::quiet_NaN() : t.lower;
          upper(i) = t.empty ? std::numeric_limits<double>::quiet_NaN() : t.upper;
        }
        return py::make_tuple(lower, upper);
      },
      py::arg("dbm"), py::arg("cop"), py::arg("tangential_force") = Eigen::Vector2d::Zero(),
      py::arg("normal_force") = 1.0,
      "Interval (lower, upper) of torque about the contact normal through each centre of pressure\n"
      "(cop: (n, 2) array) for the given tangential force and F_z; NaN where that CoP is impossible.");
}

}  // namespace dynbal_bindings
