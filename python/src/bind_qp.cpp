// dynbal.QPSolver, QPSettings and QPResult: the dense active-set solver of dbm/qp.
#include "bindings.hpp"

#include <dbm/qp/solver.hpp>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>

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

// A 1-D numpy vector given as an (n, 1) or (1, n) matrix is accepted as a vector.
Eigen::MatrixXd asRows(const OptMatrix& m, int n) {
  if (!m) return Eigen::MatrixXd(0, n);
  return *m;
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
                    "'optimal', 'infeasible', 'unbounded', 'max_iterations' or 'time_limit'")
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

  py::class_<dbm::QPSolver>(m, "QPSolver",
                            "Dense active-set QP/LP solver (Goldfarb-Idnani, proximal iterations for PSD H).\n"
                            "minimise 1/2 x'Hx + g'x s.t. A x = b, lower <= C x <= upper, lb <= x <= ub.\n"
                            "The workspace is sized for n variables and at most n_eq equalities and n_ineq\n"
                            "inequality rows.")
      .def(py::init([](int n, int n_eq, int n_ineq, std::optional<dbm::QPSettings> settings) {
             return dbm::QPSolver(n, n_eq, n_ineq, settings ? *settings : dbm::QPSettings());
           }),
           py::arg("n"), py::arg("n_eq") = 0, py::arg("n_ineq") = 0, py::arg("settings") = py::none())
      .def_property_readonly("n", &dbm::QPSolver::variables)
      .def_property_readonly("n_eq", &dbm::QPSolver::maxEqualities)
      .def_property_readonly("n_ineq", &dbm::QPSolver::maxInequalities)
      .def_property("settings", &dbm::QPSolver::settings, &dbm::QPSolver::setSettings)
      .def(
          "solve",
          [](dbm::QPSolver& s, const OptMatrix& H, const OptVector& g, const OptMatrix& A, const OptVector& b,
             const OptMatrix& C, const OptVector& lower, const OptVector& upper, const OptVector& lb,
             const OptVector& ub, bool warm_start, const std::optional<Eigen::VectorXi>& active_set,
             const OptVector& x0) {
            const int n = s.variables();
            const Eigen::MatrixXd Hm = H ? *H : Eigen::MatrixXd::Zero(n, n);
            const Eigen::VectorXd gv = g ? *g : Eigen::VectorXd::Zero(n);
            const Eigen::MatrixXd Am = asRows(A, n), Cm = asRows(C, n);
            const Eigen::VectorXd bv = b ? *b : Eigen::VectorXd(0);
            if (A && !b) throw std::invalid_argument("A given without b");
            if (b && !A && b->size() > 0) throw std::invalid_argument("b given without A");
            const Eigen::VectorXd lo = lower ? *lower : Eigen::VectorXd(0);
            const Eigen::VectorXd up = upper ? *upper : Eigen::VectorXd(0);
            if (!C && (lower || upper)) throw std::invalid_argument("lower/upper given without C");
            const Eigen::VectorXd lbv = lb ? *lb : Eigen::VectorXd(0);
            const Eigen::VectorXd ubv = ub ? *ub : Eigen::VectorXd(0);
            bool warm = warm_start;
            if (active_set) {
              s.setActiveSet(*active_set);
              warm = true;
            }
            if (x0) {
              s.setInitialPoint(*x0, Cm, lo, up, lbv, ubv);
              warm = true;
            }
            // The GIL stays held: a solve takes microseconds, and the solver's workspace must not
            // be entered by two Python threads at once.
            return copyResult(
                s.solve(Hm, gv, Am, bv, Cm, lo, up, lbv, ubv, warm ? dbm::QPStart::Warm : dbm::QPStart::Cold));
          },
          py::arg("H") = py::none(), py::arg("g") = py::none(), py::kw_only(), py::arg("A") = py::none(),
          py::arg("b") = py::none(), py::arg("C") = py::none(), py::arg("lower") = py::none(),
          py::arg("upper") = py::none(), py::arg("lb") = py::none(), py::arg("ub") = py::none(),
          py::arg("warm_start") = false, py::arg("active_set") = py::none(), py::arg("x0") = py::none(),
          "Solves the QP (None = absent; H=None is an LP). warm_start=True starts from the previous\n"
          "solve's active set; active_set= or x0= (constraints active at that point) seed it explicitly.\n"
          "On changed matrices a warm start first holds that active set as equalities and repairs it\n"
          "by dual steps on that one factorisation; a certified optimum (positive definite H, a\n"
          "feasible point, multipliers of the right signs) is returned (iterations == 0 when the set\n"
          "held), else the dual active-set method runs from the set.");
}

}  // namespace dynbal_bindings
