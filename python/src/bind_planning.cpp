// dynbal.ContactTarget, PostureGenerator and the contact planner: postures and contact
// sequences (paper sections 3 and 5), C++ namespace dbm::planning.
#include "bindings.hpp"
#include "gil.hpp"

#include <dbm/planning.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace dynbal_bindings {

namespace {

using dbm::planning::ContactTarget;
using dbm::planning::PostureGenerator;
using dbm::planning::PostureOptions;
using dbm::planning::PostureRequest;
using dbm::planning::PostureResult;

dbm::planning::HessianApproximation hessianFrom(const std::string& name) {
  if (name == "finite-differences") return dbm::planning::HessianApproximation::FiniteDifferences;
  if (name == "limited-memory") return dbm::planning::HessianApproximation::LimitedMemory;
  throw std::invalid_argument("hessian must be 'finite-differences' or 'limited-memory', got '" + name + "'");
}

const char* hessianName(dbm::planning::HessianApproximation h) {
  return h == dbm::planning::HessianApproximation::FiniteDifferences ? "finite-differences" : "limited-memory";
}

// com=None: free; (3,): a target (cost com_weight); (2, 3): a box [lower; upper] (a constraint).
void setCom(PostureRequest& request, const std::optional<Eigen::MatrixXd>& com) {
  if (!com) return;
  const Eigen::MatrixXd& c = *com;
  if (c.size() == 3 && (c.rows() == 1 || c.cols() == 1)) {
    request.com_target = Eigen::Map<const Eigen::VectorXd>(c.data(), 3);
    return;
  }
  if (c.rows() == 2 && c.cols() == 3) {
    request.com_lower = c.row(0).transpose();
    request.com_upper = c.row(1).transpose();
    return;
  }
  throw std::invalid_argument("com must be None, a target of shape (3,) or a box [lower, upper] of shape (2, 3), got " +
                              std::to_string(c.rows()) + " x " + std::to_string(c.cols()));
}

// World, planner and scenes.
void bindContactPlanning(py::module_& m) {
  using dbm::planning::ContactPlan;
  using dbm::planning::Phase;
  using dbm::planning::PlannerOptions;
  using dbm::planning::PlanStep;
  using dbm::planning::Scene;
  using dbm::planning::Surface;
  using dbm::planning::World;

  py::class_<Surface>(m, "Surface",
                      "A convex polygon in the x-y plane of its frame (z: its normal), with a friction coefficient.")
      .def_readonly("name", &Surface::name)
      .def_property_readonly(
          "vertices", [](const Surface& s) { return Eigen::MatrixXd(s.vertices); },
          "(n, 2) corners, counter-clockwise, surface frame")
      .def_readonly("rotation", &Surface::rotation)
      .def_readonly("position", &Surface::position)
      .def_readonly("mu", &Surface::mu)
      .def_property_readonly("normal", &Surface::normal)
      .def("__repr__", [](const Surface& s) { return "Surface('" + s.name + "', mu=" + std::to_string(s.mu) + ")"; });

  py::class_<World>(m, "World", "The surfaces a contact plan moves over.")
      .def(py::init<>())
      .def("add_surface", &World::addSurface, py::arg("name"), py::arg("vertices"),
           py::arg("rotation") = Eigen::Matrix3d::Identity(), py::arg("position") = Eigen::Vector3d::Zero(),
           py::arg("mu") = 1.0,
           "vertices: (n, 2) or (n, 3) with z = 0, a convex polygon in the surface frame (either order);\n"
           "rotation: the frame's axes in world coordinates (z: the normal); position: its origin.")
      .def_property_readonly("surfaces", &World::surfaces)
      .def("surface", &World::surface, py::arg("name"), py::return_value_policy::copy)
      .def(
          "surface_at",
          [](const World& w, const Eigen::Vector3d& point, double distance) -> std::optional<std::string> {
            const auto i = w.surfaceAt(point, distance);
            if (!i) return std::nullopt;
            return w.surfaces()[*i].name;
          },
          py::arg("point"), py::arg("distance") = 1e-3,
          "Name of the surface a world point lies on (nearest plane; ties: the last added), or None.")
      .def("__len__", [](const World& w) { return w.surfaces().size(); });

  py::class_<PlannerOptions>(m, "PlannerOptions", "Settings of plan_contacts and plan_phases.")
      .def(py::init([](py::kwargs kwargs) {
        PlannerOptions o;
        py::object self = py::cast(o);
        for (auto item : kwargs) {
          const std::string key = py::str(item.first);
          if (!py::hasattr(self, key.c_str())) throw py::type_error("PlannerOptions has no field '" + key + "'");
          self.attr(key.c_str()) = item.second;
        }
        return self.cast<PlannerOptions>();
      }))
      .def_readwrite("direction", &PlannerOptions::direction, "world direction of travel; zeros: the robot's right")
      .def_readwrite("reference", &PlannerOptions::reference, "posture to stay close to (empty: the start posture)")
      .def_readwrite("start_q", &PlannerOptions::start_q, "posture of the start stance (empty: solved)")
      .def_readwrite("com_lean", &PlannerOptions::com_lean,
                     "the CoM task: (lean across, lean along) the direction of travel, m, from the next lift's\n"
                     "support (along) and all contacts (across); NaN: free CoM")
      .def_readwrite("landing_tolerance", &PlannerOptions::landing_tolerance)
      .def_readwrite("max_reorders", &PlannerOptions::max_reorders)
      .def_readwrite("posture", &PlannerOptions::posture);

  py::class_<PlanStep>(m, "PlanStep", "One limb move of a ContactPlan.")
      .def_readonly("limb", &PlanStep::limb, "contact site that moved")
      .def_readonly("surface", &PlanStep::surface, "surface it landed on")
      .def_readonly("target", &PlanStep::target, "where it landed (a ContactTarget with the surface's mu)")
      .def_readonly("q", &PlanStep::q, "posture after the step")
      .def_readonly("margin_before", &PlanStep::margin_before,
                    "check_motion margin of the other contacts before the lift (N)")
      .def_readonly("reordered", &PlanStep::reordered, "True when the cycle's order was changed")
      .def_readonly("reason", &PlanStep::reason, "why the order was changed ('' otherwise)")
      .def_readonly("posture", &PlanStep::posture, "the posture generator's full answer")
      .def("__repr__", [](const PlanStep& s) {
        return "PlanStep('" + s.limb + "' -> '" + s.surface + "'" + (s.reordered ? ", reordered" : "") + ")";
      });

  py::class_<ContactPlan>(m, "ContactPlan", "A sequence of limb moves with their postures.")
      .def_readonly("start", &ContactPlan::start)
      .def_readonly("start_q", &ContactPlan::start_q)
      .def_readonly("cycle", &ContactPlan::cycle)
      .def_readonly("steps", &ContactPlan::steps)
      .def_readonly("complete", &ContactPlan::complete, "all the steps asked for were planned")
      .def_readonly("reason", &ContactPlan::reason, "why the plan stopped early ('' when complete)")
      .def_readonly("plan_time", &ContactPlan::plan_time, "seconds")
      .def(
          "to_json",
          [](const ContactPlan& p, std::optional<std::string> path) -> std::optional<std::string> {
            if (!path) return p.toJson();
            p.toJson(*path);
            return std::nullopt;
          },
          py::arg("path") = py::none(), "Writes the plan as JSON to path, or returns it as a string.")
      .def("__len__", [](const ContactPlan& p) { return p.steps.size(); })
      .def("__repr__", [](const ContactPlan& p) {
        return "ContactPlan(" + std::to_string(p.steps.size()) + " steps, complete=" + (p.complete ? "True" : "False") +
               ")";
      });

  m.def(
      "plan_contacts",
      [](const dbm::Model& model, const World& world, const std::vector<ContactTarget>& start,
         const std::vector<std::string>& cycle, double stride, int steps, std::optional<PlannerOptions> options) {
        const PlannerOptions o = options ? *options : PlannerOptions{};
        py::gil_scoped_release release;
        return dbm::planning::planContacts(model, world, start, cycle, stride, steps, o);
      },
      py::arg("model"), py::arg("world"), py::arg("start"), py::arg("cycle"), py::arg("stride"), py::arg("steps"),
      py::arg("options") = py::none(),
      "The section 5.2 planner: limbs of `cycle` moved `stride` m at a time along options.direction; before\n"
      "each lift can_break at the current posture; when the others cannot hold the robot, the contact on\n"
      "low friction that blocks it moves first (reordered, with the reason).");

  py::class_<Phase>(m, "Phase", "One stance of a scripted plan.")
      .def(py::init([](const std::string& description, const std::vector<ContactTarget>& contacts) {
             return Phase{description, contacts};
           }),
           py::arg("description"), py::arg("contacts"))
      .def_readonly("description", &Phase::description)
      .def_readonly("contacts", &Phase::contacts);

  m.def(
      "plan_phases",
      [](const dbm::Model& model, const World& world, const std::vector<ContactTarget>& start,
         const std::vector<Phase>& phases, std::optional<PlannerOptions> options) {
        const PlannerOptions o = options ? *options : PlannerOptions{};
        py::gil_scoped_release release;
        return dbm::planning::planPhases(model, world, start, phases, o);
      },
      py::arg("model"), py::arg("world"), py::arg("start"), py::arg("phases"), py::arg("options") = py::none(),
      "A scripted plan: one posture per phase stance, each warm-started from the previous.");

  py::class_<Scene>(m, "Scene", "A scene of the paper's section 5: world, start stance and motion.")
      .def_readonly("name", &Scene::name)
      .def_readonly("description", &Scene::description)
      .def_readonly("world", &Scene::world)
      .def_readonly("start", &Scene::start)
      .def_readonly("cycle", &Scene::cycle)
      .def_readonly("stride", &Scene::stride)
      .def_readwrite("steps", &Scene::steps)
      .def_readonly("phases", &Scene::phases)
      .def_readwrite("options", &Scene::options)
      .def(
          "plan",
          [](const Scene& s, const dbm::Model& model) {
            py::gil_scoped_release release;
            return s.plan(model);
          },
          py::arg("model"), "The paper's motion as a ContactPlan.");
  m.def("slope_scene", &dbm::planning::slopeScene, py::arg("model"), py::arg("patch_mu") = 0.2,
        "Section 5.2's scene (see dynbal.scenes.slope).");
  m.def("ramp_scene", &dbm::planning::rampScene, py::arg("model"), "Section 5.1's scene (see dynbal.scenes.ramp).");
}

}  // namespace

void bindPlanning(py::module_& m) {
  py::class_<ContactTarget>(
      m, "ContactTarget",
      "A contact the posture generator must make: a contact site of the model (or any frame),\n"
      "the contact in that frame (e.g. Contact.from_site(site, cone), or a partial() of it), and\n"
      "where the frame goes (rotation: its axes in world coordinates; position: its origin).\n"
      "Surface and line contacts fix the whole placement; a point contact only where its point is.")
      .def(py::init([](const std::string& site, const dbm::Contact& contact, std::optional<Eigen::Matrix3d> rotation,
                       std::optional<Eigen::Vector3d> position) {
             return ContactTarget(site, contact, rotation ? *rotation : Eigen::Matrix3d::Identity(),
                                  position ? *position : Eigen::Vector3d::Zero());
           }),
           py::arg("site"), py::arg("contact"), py::arg("rotation") = py::none(), py::arg("position") = py::none())
      .def_readwrite("site", &ContactTarget::site)
      .def_readwrite("contact", &ContactTarget::contact)
      .def_readwrite("rotation", &ContactTarget::rotation)
      .def_readwrite("position", &ContactTarget::position)
      .def("reference_point", &ContactTarget::referencePoint,
           "World point the contact's wrench refers to (a point contact's location).")
      .def("__repr__", [](const ContactTarget& t) {
        return "ContactTarget('" + t.site + "', " + dbm::toString(t.contact.kind()) + ", position=[" +
               std::to_string(t.position.x()) + ", " + std::to_string(t.position.y()) + ", " +
               std::to_string(t.position.z()) + "])";
      });

  m.def(
      "make_stance",
      [](const std::vector<ContactTarget>& targets, const std::string& backend) {
        const dbm::HullBackend b = dbm::parseHullBackend(backend);
        return withoutGil([&] { return dbm::planning::makeStance(targets, b); });
      },
      py::arg("targets"), py::arg("backend") = "qhull",
      "The stance the targets make: one contact per target, named by its site, placed on its target.");

  py::class_<PostureOptions>(m, "PostureOptions", "Weights, tolerances and Ipopt settings of PostureGenerator.")
      .def(py::init([](py::kwargs kwargs) {
        PostureOptions o;
        py::object self = py::cast(o);
        for (auto item : kwargs) {
          const std::string key = py::str(item.first);
          if (!py::hasattr(self, key.c_str())) throw py::type_error("PostureOptions has no field '" + key + "'");
          self.attr(key.c_str()) = item.second;
        }
        return self.cast<PostureOptions>();
      }))
      .def_property(
          "hessian", [](const PostureOptions& o) { return std::string(hessianName(o.hessian)); },
          [](PostureOptions& o, const std::string& h) { o.hessian = hessianFrom(h); },
          "'finite-differences' (of the exact Lagrangian gradient) or 'limited-memory' (Ipopt's L-BFGS)")
      .def_readwrite("joint_weight", &PostureOptions::joint_weight)
      .def_readwrite("base_orientation_weight", &PostureOptions::base_orientation_weight)
      .def_readwrite("com_weight", &PostureOptions::com_weight)
      .def_readwrite("force_weight", &PostureOptions::force_weight)
      .def_readwrite("torque_weight", &PostureOptions::torque_weight,
                     "cost 1/2 w sum (tau_j / effort_j)^2: torque to spare (0: torques only bounded)")
      .def_readwrite("joint_limit_margin", &PostureOptions::joint_limit_margin,
                     "joints kept this far inside their position limits (rad or m; 0: on a limit allowed)")
      .def_readwrite("min_margin", &PostureOptions::min_margin, "Zbar F >= min_margin (N)")
      .def_readwrite("max_iterations", &PostureOptions::max_iterations)
      .def_readwrite("max_seconds", &PostureOptions::max_seconds)
      .def_readwrite("tolerance", &PostureOptions::tolerance)
      .def_readwrite("constraint_tolerance", &PostureOptions::constraint_tolerance)
      .def_readwrite("lbfgs_history", &PostureOptions::lbfgs_history)
      .def_readwrite("print_level", &PostureOptions::print_level)
      .def_readwrite("warm_mu", &PostureOptions::warm_mu);

  py::class_<PostureResult>(m, "PostureResult", "Outcome of PostureGenerator.solve.")
      .def_readonly("success", &PostureResult::success,
                    "every constraint verified after the solve (placements 1e-6 m / 1e-6 rad, balance 1e-6 W,\n"
                    "torques within (1 + 1e-6) x effort, joint limits)")
      .def_readonly("status", &PostureResult::status, "Ipopt's return status in words")
      .def_readonly("reason", &PostureResult::reason, "'' on success, else the first failed check")
      .def_readonly("q", &PostureResult::q, "the posture (the best point found, also on failure)")
      .def_readonly("wrenches", &PostureResult::wrenches, "balancing F_ext (world frame, make_stance(contacts) layout)")
      .def_readonly("margin", &PostureResult::margin, "check_motion's margin of the stance at this posture's CoM")
      .def_readonly("torques", &PostureResult::torques, "g(q) - Jbar' F (nv; the base's entries ~ 0)")
      .def_readonly("contact_errors", &PostureResult::contact_errors,
                    "(n, 2): per contact, position error (m) and angle error (rad; 0 for points)")
      .def_readonly("com", &PostureResult::com)
      .def_readonly("iterations", &PostureResult::iterations)
      .def_readonly("solve_time", &PostureResult::solve_time, "seconds, the whole call")
      .def("__repr__", [](const PostureResult& r) {
        return "PostureResult(success=" + std::string(r.success ? "True" : "False") + ", status='" + r.status +
               "', iterations=" + std::to_string(r.iterations) + ", margin=" + std::to_string(r.margin) + ")";
      });

  py::class_<PostureGenerator>(m, "PostureGenerator",
                               "Static postures for a stance, by Ipopt: contact frames on their targets, joint "
                               "limits,\n"
                               "Zbar F >= min_margin, Ebar F = 0, Newton-Euler balance and |g - Jbar'F| <= effort.")
      .def(py::init([](const dbm::Model& model, std::optional<PostureOptions> options) {
             return PostureGenerator(model, options ? *options : PostureOptions{});
           }),
           py::arg("model"), py::arg("options") = py::none())
      .def(
          "solve",
          [](PostureGenerator& g, const std::vector<ContactTarget>& contacts, std::optional<Eigen::VectorXd> reference,
             const std::optional<Eigen::MatrixXd>& com, std::optional<Eigen::VectorXd> q_init) {
            PostureRequest request;
            request.contacts = contacts;
            if (reference) request.reference = *reference;
            if (q_init) request.q_init = *q_init;
            setCom(request, com);
            return exclusively(&g, [&] { return g.solve(request); });
          },
          py::arg("contacts"), py::arg("reference") = py::none(), py::arg("com") = py::none(),
          py::arg("q_init") = py::none(),
          "contacts: ContactTargets; reference: posture to stay close to (default: neutral); com: None, a\n"
          "target (3,) or a box [lower, upper] (2, 3); q_init: starting posture (warm start from the\n"
          "previous one along a sequence). Raises ValueError for bad input; an unreachable or\n"
          "unbalanceable request returns success=False with the reason.")
      .def_property(
          "options", [](PostureGenerator& g) { return exclusively(&g, [&] { return g.options(); }); },
          [](PostureGenerator& g, const PostureOptions& o) { exclusively(&g, [&] { g.setOptions(o); }); })
      .def_property_readonly("model", &PostureGenerator::model, py::return_value_policy::reference_internal);

  bindContactPlanning(m);
}

}  // namespace dynbal_bindings
