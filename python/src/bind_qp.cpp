// dynbal.QPSolver, QPProblem, QPSettings and QPResult: the dense active-set solver of dbm/qp.
#include "bindings.hpp"
#include "gil.hpp"

#include <dbm/qp/problem.hpp>
#include <dbm/qp/solver.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>

namespace py = pybind11;

namespace dynbal_bindings {

namespace {
using OptMatrix = std::optional<Eigen::MatrixXd>;
using OptVector = std::optional<Eigen::VectorXd>;

// A Python-side copy of the result (the solver's own one is overwritten by the next solve).
struct PyQPResult {
  std::string status;
  Eigen::VectorXd x, y, z, z_box;
  Eigen::VectorXi active_set;
  double objective = 0, violation = 0, solve_time = 0;
  int iterations = 0;
};

PyQPResult copyResult(const dbm::QPResult& r) {
  PyQPResult out;
  out.status = dbm::toString(r.status);
  out.x = r.x;
  out.y = r.y;
  out.z = r.z;
  out.z_box = r.z_box;
  out.active_set = r.active_set;
  out.objective = r.objective;
  out.violation = r.violation;
  out.solve_time = r.solve_time;
  out.iterations = r.iterations;
  return out;
}

// The keyword form's arguments as a QPProblem (None: H = 0, g = 0, no rows, no bounds).
dbm::QPProblem problemFrom(int n, const OptMatrix& H, const OptVector& g, const OptMatrix& A, const OptVector& b,
                           const OptMatrix& C, const OptVector& lower, const OptVector& upper, const OptVector& lb,
                           const OptVector& ub) {
  if (A && !b) throw std::invalid_argument("A given without b");
  if (b && !A && b->size() > 0) throw std::invalid_argument("b given without A");
  if (!C && (lower || upper)) throw std::invalid_argument("lower/upper given without C");
  dbm::QPProblem p(n, A ? static_cast<int>(A->rows()) : 0, C ? static_cast<int>(C->rows()) : 0);
  // Wrong shapes are kept as given, for QPSolver::solve to name.
  if (H) p.H = *H;
  if (g) p.g = *g;
  if (A) p.A = *A;
  if (b) p.b = *b;
  if (C) p.C = *C;
  if (lower) p.lower = *lower;
  if (upper) p.upper = *upper;
  if (lb) p.lb = *lb;
  if (ub) p.ub = *ub;
  return p;
}

// changed=: "all", "none", or an iterable of part names ("H", "g", "A", "b", "C", "bounds").
dbm::QPChange changeFrom(const py::object& changed) {
  auto part = [](const std::string& name) {
    if (name == "all") return dbm::QPChange::All;
    if (name == "none") return dbm::QPChange::None;
    if (name == "H") return dbm::QPChange::H;
    if (name == "g") return dbm::QPChange::G;
    if (name == "A") return dbm::QPChange::A;
    if (name == "b") return dbm::QPChange::B;
    if (name == "C") return dbm::QPChange::C;
    if (name == "bounds") return dbm::QPChange::Bounds;
    throw std::invalid_argument("changed: unknown part '" + name +
                                "' (expected 'all', 'none', 'H', 'g', 'A', 'b', 'C' or 'bounds')");
  };
  if (py::isinstance<py::str>(changed)) return part(changed.cast<std::string>());
  dbm::QPChange mask = dbm::QPChange::None;
  for (const py::handle item : changed) {
    if (!py::isinstance<py::str>(item)) throw py::type_error("changed: part names must be strings");
    mask |= part(item.cast<std::string>());
  }
  return mask;
}

// A writable numpy view of a QPProblem member, and a setter that keeps its shape (sized once).
template <class Matrix>
void bindPart(py::class_<dbm::QPProblem>& cls, const char* name, Matrix dbm::QPProblem::*member, const char* doc) {
  cls.def_property(
      name,
      py::cpp_function([member](dbm::QPProblem& p) -> Matrix& { return p.*member; },
                       py::return_value_policy::reference_internal),
      [member, name](dbm::QPProblem& p, const Matrix& value) {
        Matrix& target = p.*member;
        if (value.rows() != target.rows() || value.cols() != target.cols())
          throw std::invalid_argument(std::string(name) + " must be " + std::to_string(target.rows()) +
                                      (Matrix::ColsAtCompileTime == 1 ? "" : " x " + std::to_string(target.cols())) +
                                      ", got " + std::to_string(value.rows()) +
                                      (Matrix::ColsAtCompileTime == 1 ? "" : " x " + std::to_string(value.cols())));
        target = value;
      },
      doc);
}
}  // namespace

void bindQp(py::module_& m) {
  py::class_<dbm::QPSettings>(m, "QPSettings", "Tolerances and limits of QPSolver (see dbm/qp/settings.hpp).")
      .def(py::init<>())
      .def_readwrite("feasibility_tolerance", &dbm::QPSettings::feasibility_tolerance)
      .def_readwrite("dependency_tolerance", &dbm::QPSettings::dependency_tolerance)
      .def_readwrite("definiteness_tolerance", &dbm::QPSettings::definiteness_tolerance)
      .def_readwrite("proximal_weight", &dbm::QPSettings::proximal_weight)
      .def_readwrite("proximal_tolerance", &dbm::QPSettings::proximal_tolerance)
      .def_readwrite("max_proximal_iterations", &dbm::QPSettings::max_proximal_iterations)
      .def_readwrite("max_iterations", &dbm::QPSettings::max_iterations)
      .def_readwrite("time_limit", &dbm::QPSettings::time_limit)
      .def_readwrite("symmetry_tolerance", &dbm::QPSettings::symmetry_tolerance)
      .def_readwrite("least_violation", &dbm::QPSettings::least_violation);

  py::class_<PyQPResult>(m, "QPResult", "Outcome of QPSolver.solve (a copy, safe to keep).")
      .def_readonly("status", &PyQPResult::status,
                    "'optimal', 'infeasible' (no point), 'least_violation' (infeasible; x is the least-violation\n"
                    "point), 'unbounded', 'max_iterations', 'time_limit', or 'not_run' before any solve")
      .def_readonly("x", &PyQPResult::x, "the solution, least-violation point or last iterate")
      .def_readonly("objective", &PyQPResult::objective)
      .def_readonly("iterations", &PyQPResult::iterations)
      .def_readonly("active_set", &PyQPResult::active_set,
                    "n_ineq + n entries: rows of C, then bounds of x; -1 at lower, +1 at upper, 0 inactive")
      .def_readonly("y", &PyQPResult::y, "equality multipliers (H x + g + A'y + C'z + z_box = 0)")
      .def_readonly("z", &PyQPResult::z, "inequality multipliers (<= 0 at lower, >= 0 at upper)")
      .def_readonly("z_box", &PyQPResult::z_box, "bound multipliers")
      .def_readonly("violation", &PyQPResult::violation, "largest constraint violation at x per unit row norm")
      .def_readonly("solve_time", &PyQPResult::solve_time, "seconds spent in the C++ solve")
      .def("__repr__", [](const PyQPResult& r) {
        return "QPResult(status='" + r.status + "', objective=" + std::to_string(r.objective) +
               ", iterations=" + std::to_string(r.iterations) + ")";
      });

  py::class_<dbm::QPProblem> problem(
      m, "QPProblem",
      "minimise 1/2 x'Hx + g'x s.t. A x = b, lower <= C x <= upper, lb <= x <= ub, sized once: H, g, A, b, C\n"
      "zero and every bound infinite (no bound). Its parts are writable numpy views (problem.g[:] = ...);\n"
      "assigning a part needs its shape. Solve with QPSolver.solve(problem, changed=...).");
  problem.def(py::init<int, int, int>(), py::arg("n"), py::arg("n_eq") = 0, py::arg("n_ineq") = 0)
      .def_property_readonly("n", &dbm::QPProblem::variables)
      .def_property_readonly("n_eq", &dbm::QPProblem::equalities)
      .def_property_readonly("n_ineq", &dbm::QPProblem::inequalities);
  bindPart(problem, "H", &dbm::QPProblem::H, "n x n, symmetric positive semi-definite");
  bindPart(problem, "g", &dbm::QPProblem::g, "n");
  bindPart(problem, "A", &dbm::QPProblem::A, "n_eq x n");
  bindPart(problem, "b", &dbm::QPProblem::b, "n_eq");
  bindPart(problem, "C", &dbm::QPProblem::C, "n_ineq x n");
  bindPart(problem, "lower", &dbm::QPProblem::lower, "n_ineq; -inf: no lower side");
  bindPart(problem, "upper", &dbm::QPProblem::upper, "n_ineq; +inf: no upper side");
  bindPart(problem, "lb", &dbm::QPProblem::lb, "n; -inf: no lower bound");
  bindPart(problem, "ub", &dbm::QPProblem::ub, "n; +inf: no upper bound");

  py::class_<dbm::QPSolver>(m, "QPSolver",
                            "Dense active-set QP/LP solver (Goldfarb-Idnani, proximal iterations for PSD H).\n"
                            "minimise 1/2 x'Hx + g'x s.t. A x = b, lower <= C x <= upper, lb <= x <= ub.\n"
                            "The workspace is sized for n variables and at most n_eq equalities and n_ineq\n"
                            "inequality rows.")
      .def(py::init([](int n, int n_eq, int n_ineq, std::optional<dbm::QPSettings> settings) {
             return dbm::QPSolver(n, n_eq, n_ineq, settings ? *settings : dbm::QPSettings());
           }),
           py::arg("n"), py::arg("n_eq") = 0, py::arg("n_ineq") = 0, py::arg("settings") = py::none())
      .def(
          "reserve_least_violation", [](dbm::QPSolver& s) { exclusively(&s, [&] { s.reserveLeastViolation(); }); },
          "Builds the least-violation workspace now (else the first infeasible solve builds it).")
      .def_property_readonly("n", &dbm::QPSolver::variables)
      .def_property_readonly("n_eq", &dbm::QPSolver::maxEqualities)
      .def_property_readonly("n_ineq", &dbm::QPSolver::maxInequalities)
      .def_property(
          "settings", [](dbm::QPSolver& s) { return exclusively(&s, [&] { return s.settings(); }); },
          [](dbm::QPSolver& s, const dbm::QPSettings& settings) { exclusively(&s, [&] { s.setSettings(settings); }); })
      .def_property_readonly(
          "result", [](dbm::QPSolver& s) { return exclusively(&s, [&] { return copyResult(s.result()); }); },
          "a copy of the last solve's result (status 'not_run' before the first)")
      // Both forms solve without the GIL; exclusively() keeps a second Python thread out of the
      // solver's workspace until the first is done (gil.hpp).
      .def(
          "solve",
          [](dbm::QPSolver& s, const dbm::QPProblem& problem, const py::object& changed, bool warm_start) {
            const dbm::QPChange change = changeFrom(changed);
            const dbm::QPStart start = warm_start ? dbm::QPStart::Warm : dbm::QPStart::Cold;
            return exclusively(&s, [&] { return copyResult(s.solve(problem, change, start)); });
          },
          py::arg("problem"), py::arg("changed") = "all", py::kw_only(), py::arg("warm_start") = false,
          "Solves a QPProblem; changed names the parts that differ from the previous solve's ('all', 'none'\n"
          "or a list of 'H', 'g', 'A', 'b', 'C', 'bounds'). Only those are read: the solver keeps its copies\n"
          "of the others and what it derived from them (factorisations; with a warm start on unchanged H,\n"
          "A and C, the previous active set's). Naming a changed part unchanged solves with the old one.")
      .def(
          "solve",
          [](dbm::QPSolver& s, const OptMatrix& H, const OptVector& g, const OptMatrix& A, const OptVector& b,
             const OptMatrix& C, const OptVector& lower, const OptVector& upper, const OptVector& lb,
             const OptVector& ub, bool warm_start, const std::optional<Eigen::VectorXi>& active_set,
             const OptVector& x0) {
            const dbm::QPProblem problem = problemFrom(s.variables(), H, g, A, b, C, lower, upper, lb, ub);
            return exclusively(&s, [&] {
              bool warm = warm_start;
              if (active_set) {
                s.setActiveSet(*active_set);
                warm = true;
              }
              if (x0) {
                s.setInitialPoint(*x0, problem);
                warm = true;
              }
              return copyResult(s.solve(problem, dbm::QPChange::All, warm ? dbm::QPStart::Warm : dbm::QPStart::Cold));
            });
          },
          py::arg("H") = py::none(), py::arg("g") = py::none(), py::kw_only(), py::arg("A") = py::none(),
          py::arg("b") = py::none(), py::arg("C") = py::none(), py::arg("lower") = py::none(),
          py::arg("upper") = py::none(), py::arg("lb") = py::none(), py::arg("ub") = py::none(),
          py::arg("warm_start") = false, py::arg("active_set") = py::none(), py::arg("x0") = py::none(),
          "Solves the QP (None = absent; H=None is an LP), every part new (see the QPProblem form to keep\n"
          "unchanged ones). warm_start=True starts from the previous solve's active set; active_set= or\n"
          "x0= (constraints active at that point) seed it explicitly. A warm start first holds that active\n"
          "set as equalities and repairs it by dual steps on that one factorisation; a certified optimum\n"
          "(positive definite H, a feasible point, multipliers of the right signs) is returned\n"
          "(iterations == 0 when the set held), else the dual active-set method runs from the set.");
}

}  // namespace dynbal_bindings
