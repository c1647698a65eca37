// One QP to a final status: Goldfarb-Idnani directly for definite H, or proximal-point
// iterations (each a strictly convex QP) for semi-definite H and linear programs.
#include "workspace.hpp"

#include "../common/validate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dbm::detail {

namespace {
// Tolerance of the unboundedness certificate, relative to the scale of the data.
constexpr double kRayTolerance = 1e-9;

QPStatus fromCore(CoreStatus s) {
  switch (s) {
    case CoreStatus::Optimal: return QPStatus::Optimal;
    case CoreStatus::Infeasible: return QPStatus::Infeasible;
    case CoreStatus::MaxIterations: return QPStatus::MaxIterations;
    case CoreStatus::TimeLimit: return QPStatus::TimeLimit;
  }
  return QPStatus::MaxIterations;
}
}  // namespace

void Phase::allocate(int n, int neCap, int mCap) {
  problem.allocate(n, neCap, mCap);
  core.allocate(n, neCap, mCap, cache);
  g_prox.setZero(n);
  centre.setZero(n);
  step.setZero(n);
  scratch.setZero(n);
  warm.setZero(mCap + n);
}

bool Phase::isUnboundedRay(const Eigen::VectorXd& d, double hScale) const {
  // d is a certificate when the objective falls linearly along it (H d = 0, g'd < 0) and every
  // constraint stays satisfied along it from any feasible point.
  const double dn = d.lpNorm<Eigen::Infinity>();
  if (!(dn > 0)) return false;
  const DenseProblem& p = problem;
  const double slope = p.g.dot(d) / dn;
  if (!(slope < -kRayTolerance * std::max(1.0, p.g.lpNorm<Eigen::Infinity>()))) return false;
  for (int i = 0; i < p.n; ++i)
    if (std::abs(p.H.col(i).dot(d)) / dn > kRayTolerance * hScale) return false;
  for (int k = 0; k < p.ne; ++k)
    if (std::abs(p.At.col(k).dot(d)) / dn > kRayTolerance * p.eq_norm(k)) return false;
  for (int i = 0; i < p.m; ++i) {
    const double v = p.C.row(i).dot(d) / dn;
    if (p.lower(i) > -kInf && v < -kRayTolerance * p.row_norm(i)) return false;
    if (p.upper(i) < kInf && v > kRayTolerance * p.row_norm(i)) return false;
  }
  for (int j = 0; j < p.n; ++j) {
    const double v = d(j) / dn;
    if (p.lb(j) > -kInf && v < -kRayTolerance) return false;
    if (p.ub(j) < kInf && v > kRayTolerance) return false;
  }
  return true;
}

QPStatus Phase::run(const QPSettings& settings, const CoreLimits& limits, bool useWarm, const Eigen::VectorXd* centre0,
                    int& iterations, bool hot) {
  double pivotRatio = 0;
  // The same H as last time keeps its factor, and the verdict definite / semi-definite with it.
  double cachedReg = 0;
  const bool cached = core.holdsFactorOf(problem, cachedReg);
  const bool definite = cached ? cachedReg == 0.0
                               : (core.factorize(problem, 0.0, limits.dependency_tolerance, pivotRatio) &&
                                  pivotRatio >= settings.definiteness_tolerance);
  if (definite) {
    if (hot && cached) return fromCore(core.resolveLinearTerm(problem, problem.g, limits, iterations));
    return fromCore(core.solve(problem, problem.g, useWarm ? &warm : nullptr, limits, iterations));
  }

  const double hMax = problem.H.cwiseAbs().maxCoeff();
  const double hScale = std::max(1.0, hMax);
  // The proximal weight follows the data's scale (largest |H_ij| or |g_i|), so that the first
  // proximal step |g| / rho is about 1 / proximal_weight whatever the units.
  double dataScale = std::max(hMax, problem.g.lpNorm<Eigen::Infinity>());
  if (!(dataScale > 0)) dataScale = 1.0;
  double rho = settings.proximal_weight * dataScale;
  // Proximal steps shrink by rho / (rho + mu) per iteration along a direction of curvature mu;
  // when they stall (mu << rho), rho is cut tenfold, down to this floor, and H + rho I refactorised.
  const double rhoFloor = rho * 1e-4;
  const bool keepsFactor = hot && cached && cachedReg == rho;
  if (!core.factorize(problem, rho, limits.dependency_tolerance, pivotRatio))
    detail::fail("H must be positive semi-definite: H + " + detail::show(rho) +
                 " I (the proximal weight) has no Cholesky factor, so H has an eigenvalue below -" + detail::show(rho));
  if (centre0 != nullptr) {
    centre = *centre0;
  } else {
    centre.setZero();
  }
  double previousStep = std::numeric_limits<double>::infinity();
  bool refactorised = false;
  for (int k = 0; k < settings.max_proximal_iterations; ++k) {
    g_prox = problem.g - rho * centre;
    CoreStatus s;
    if (k == 0 && keepsFactor) {
      s = core.resolveLinearTerm(problem, g_prox, limits, iterations);
    } else if (k == 0) {
      s = core.solve(problem, g_prox, useWarm ? &warm : nullptr, limits, iterations);
    } else if (refactorised) {
      warm = core.activeStatus();
      s = core.solve(problem, g_prox, &warm, limits, iterations);
    } else {
      s = core.resolveLinearTerm(problem, g_prox, limits, iterations);
    }
    refactorised = false;
    if (s != CoreStatus::Optimal) return fromCore(s);
    step = core.x() - centre;
    const double stepNorm = step.lpNorm<Eigen::Infinity>();
    if (stepNorm <= settings.proximal_tolerance * (1.0 + core.x().lpNorm<Eigen::Infinity>())) return QPStatus::Optimal;
    if (k > 0 && isUnboundedRay(step, hScale)) return QPStatus::Unbounded;
    centre = core.x();
    if (k > 0 && stepNorm > 0.5 * previousStep && rho > rhoFloor) {
      rho = std::max(rho * 0.1, rhoFloor);
      if (!core.factorize(problem, rho, limits.dependency_tolerance, pivotRatio))
        detail::fail("H must be positive semi-definite: H + " + detail::show(rho) + " I has no Cholesky factor");
      refactorised = true;
      previousStep = std::numeric_limits<double>::infinity();
    } else {
      previousStep = stepNorm;
    }
  }
  return QPStatus::MaxIterations;
}

}  // namespace dbm::detail
