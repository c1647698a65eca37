#include <dbm/planning/posture_generator.hpp>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "../common/validate.hpp"
#include "ipopt_posture_nlp.hpp"
#include "posture_check.hpp"
#include "posture_problem.hpp"

namespace dbm::planning {

namespace {

const char* statusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> makeApplication(const PostureOptions& o) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(o.print_level > 0);
  Ipopt::OptionsList& opt = *app->Options();
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetIntegerValue("print_level", o.print_level);
  opt.SetStringValue("hessian_approximation",
                     o.hessian == HessianApproximation::LimitedMemory ? "limited-memory" : "exact");
  opt.SetIntegerValue("limited_memory_max_history", o.lbfgs_history);
  opt.SetNumericValue("tol", o.tolerance);
  opt.SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  opt.SetNumericValue("acceptable_tol", 1e2 * o.tolerance);
  opt.SetNumericValue("acceptable_constr_viol_tol", o.constraint_tolerance);
  opt.SetIntegerValue("acceptable_iter", 5);
  opt.SetIntegerValue("max_iter", o.max_iterations);
  opt.SetNumericValue("max_cpu_time", o.max_seconds);
  opt.SetStringValue("mu_strategy", "adaptive");
  // Measured on the section 5 stances (bench_planning under callgrind, instructions per solve):
  // the adaptive barrier's monotone fallback is never needed here and costs iterations; every
  // MUMPS call (~1e6 instructions even on these ~400-row systems) is worth saving, so no
  // iterative refinement step unless the residual asks for one, and no MUMPS scaling (the
  // rows are already scaled: m, rad, x W, x effort). Together about 15 % fewer instructions.
  opt.SetStringValue("adaptive_mu_globalization", "never-monotone-mode");
  opt.SetIntegerValue("min_refinement_steps", 0);
  opt.SetIntegerValue("mumps_permuting_scaling", 0);
  opt.SetIntegerValue("mumps_scaling", 0);
  opt.SetNumericValue("warm_start_bound_push", 1e-6);
  opt.SetNumericValue("warm_start_mult_bound_push", 1e-6);
  opt.SetNumericValue("warm_start_slack_bound_push", 1e-6);
  // The KKT systems are small (~400 rows): MUMPS's AMD ordering and a tighter workspace estimate
  // cost less than its defaults (about 15 % of a solve, bench_planning).
  opt.SetIntegerValue("mumps_pivot_order", 0);
  opt.SetIntegerValue("mumps_mem_percent", 10);
  // An empty stream: never read an ipopt.opt lying in the working directory.
  std::istringstream none;
  if (app->Initialize(none) != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt failed to initialise");
  return app;
}

}  // namespace

void PostureOptions::validate() const {
  using dbm::detail::fail;
  using dbm::detail::show;
  auto nonNegative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) fail(std::string(name) + " must be finite and >= 0, got " + show(v));
  };
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(std::string(name) + " must be finite and > 0, got " + show(v));
  };
  nonNegative(joint_weight, "joint_weight");
  nonNegative(base_orientation_weight, "base_orientation_weight");
  nonNegative(com_weight, "com_weight");
  nonNegative(force_weight, "force_weight");
  nonNegative(torque_weight, "torque_weight");
  nonNegative(joint_limit_margin, "joint_limit_margin");
  nonNegative(min_margin, "min_margin");
  positive(max_seconds, "max_seconds");
  positive(tolerance, "tolerance");
  positive(warm_mu, "warm_mu");
  positive(constraint_tolerance, "constraint_tolerance");
  if (max_iterations < 0) fail("max_iterations must be >= 0, got " + show(max_iterations));
  if (lbfgs_history < 1) fail("lbfgs_history must be >= 1, got " + show(lbfgs_history));
  if (print_level < 0 || print_level > 12) fail("print_level must be in [0, 12], got " + show(print_level));
}

struct PostureGenerator::Impl {
  Model model;
  PostureOptions options;
  Data data;
  detail::PostureProblem problem;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  // The last successful solve's layout and multipliers, to warm-start a solve on the same layout.
  std::vector<std::pair<int, int>> warm_structure;
  Eigen::VectorXd warm_z_lower, warm_z_upper, warm_lambda;

  Impl(const Model& m, const PostureOptions& o)
      : model(m), options(o), data(model), problem(model, options), app(makeApplication(options)) {}
};

PostureGenerator::PostureGenerator(const Model& model, const PostureOptions& options) {
  options.validate();
  impl_ = std::make_unique<Impl>(model, options);
}

PostureGenerator::~PostureGenerator() = default;
PostureGenerator::PostureGenerator(PostureGenerator&&) noexcept = default;
PostureGenerator& PostureGenerator::operator=(PostureGenerator&&) noexcept = default;

const Model& PostureGenerator::model() const { return impl_->model; }
const PostureOptions& PostureGenerator::options() const { return impl_->options; }

void PostureGenerator::setOptions(const PostureOptions& options) {
  options.validate();
  impl_->options = options;  // the problem reads them through a reference
  impl_->app = makeApplication(impl_->options);
}

PostureResult PostureGenerator::solve(const PostureRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  s.problem.setup(request);  // throws std::invalid_argument on bad input
  auto* adapter = new detail::IpoptPostureNlp(s.problem, s.options.hessian == HessianApproximation::FiniteDifferences);
  const Ipopt::SmartPtr<Ipopt::TNLP> nlp = adapter;  // owns the adapter
  // A solve from a given posture on the layout of the last successful one also starts from its
  // multipliers (the constraints are the same but for the targets' values).
  const bool warm = request.q_init.size() != 0 && s.problem.jacobianStructure() == s.warm_structure;
  Ipopt::OptionsList& opt = *s.app->Options();
  opt.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  opt.SetNumericValue("mu_init", warm ? s.options.warm_mu : 0.1);
  if (warm) adapter->setStartingMultipliers(s.warm_z_lower, s.warm_z_upper, s.warm_lambda);
  const Ipopt::ApplicationReturnStatus status = s.app->OptimizeTNLP(nlp);
  PostureResult result;
  result.status = statusName(status);
  if (Ipopt::IsValid(s.app->Statistics())) result.iterations = s.app->Statistics()->IterationCount();
  const Eigen::VectorXd& x = adapter->solution();
  detail::checkPosture(s.model, s.data, s.problem.request(), s.problem.stance(), s.problem.configuration(x),
                       s.problem.wrenches(x), result);
  if (result.success && adapter->constraintMultipliers().size() == s.problem.constraintCount()) {
    s.warm_structure = s.problem.jacobianStructure();
    s.warm_z_lower = adapter->lowerBoundMultipliers();
    s.warm_z_upper = adapter->upperBoundMultipliers();
    s.warm_lambda = adapter->constraintMultipliers();
  } else {
    s.warm_structure.clear();
  }
  result.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace dbm::planning
