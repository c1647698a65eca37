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
// Longest extrapolation of the proximal centre, in steps (along a line without curvature or
// constraint in the way; isUnboundedRay has then found no ray only through rounding).
constexpr double kExtrapolationCap = 1e6;
// A row whose change along the step is below this (per unit row norm and step) is parallel to it.
constexpr double kParallel = 1e-9;
// Stalled proximal iterations (see Phase::run) before the first explicit residual test of a
// stalled run; the next tests come at twice as many.
constexpr int kFirstStallTest = 8;
// The residual (relative to its largest term) accepted from a run whose progress has stalled
// (see QPSettings::max_proximal_iterations for how it was chosen).
constexpr double kStallTolerance = 1e-8;

// Whether x is within the bounds, to `tolerance` relative to each bound's magnitude (at least 1)
// and a margin of 10 for the solver's own rounding.
bool boundsWithin(const DenseProblem& p, const Eigen::VectorXd& x, double tolerance) {
  for (int j = 0; j < p.n; ++j) {
    if (p.lb(j) > -kInf && x(j) < p.lb(j) - 10.0 * tolerance * std::max(1.0, std::abs(p.lb(j)))) return false;
    if (p.ub(j) < kInf && x(j) > p.ub(j) + 10.0 * tolerance * std::max(1.0, std::abs(p.ub(j)))) return false;
  }
  return true;
}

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
  y.setZero(neCap);
  z.setZero(mCap);
  z_box.setZero(n);
  residual.setZero(n);
  term.setZero(n);
  row_step.setZero(mCap);
  row_x.setZero(mCap);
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
    const QPStatus status =
        fromCore(hot && cached ? core.resolveLinearTerm(problem, problem.g, limits, iterations)
                               : core.solve(problem, problem.g, useWarm ? &warm : nullptr, limits, iterations));
    // An H definite by its pivots but ill-conditioned (a pivot ratio of 3.7e-11 against the
    // 1e-12 threshold, found by the qp fuzz harness) can give the dual method an answer that
    // misses a bound it holds active (x_1 = 2 with ub = 0). The bounds cost O(n) to check; an
    // answer that misses one is solved again as semi-definite, by the proximal iterations below.
    if (status != QPStatus::Optimal || boundsWithin(problem, core.x(), settings.feasibility_tolerance)) return status;
    useWarm = false;
  }

  const double hMax = problem.H.cwiseAbs().maxCoeff();
  const double hScale = std::max(1.0, hMax);
  // The proximal weight follows the data's scale (largest |H_ij| or |g_i|), so that the first
  // proximal step |g| / rho is about 1 / proximal_weight whatever the units.
  double dataScale = std::max(hMax, problem.g.lpNorm<Eigen::Infinity>());
  if (!(dataScale > 0)) dataScale = 1.0;
  double rho = settings.proximal_weight * dataScale;
  // The floor of the adaptive weight (see the loop), where H + rho I is refactorised.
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
  // Stopping rule (see QPSettings::proximal_tolerance). The answer x_{k+1} of proximal
  // subproblem k satisfies, with its multipliers, (H + rho I) x_{k+1} + g - rho x_k + A'y + C'z +
  // z_box = 0, primal feasibility, the multipliers' signs and complementarity (the dual method
  // ends only there). For the ORIGINAL problem these multipliers therefore satisfy every KKT
  // condition but stationarity, whose residual is r = H x + g + A'y + C'z + z_box =
  // -rho (x_{k+1} - x_k): x is optimal when r is small against the terms it is the sum of. So
  // the loop stops when |r|_inf <= proximal_tolerance * max(data scale, |Hx|, |g|, |A'y|, |C'z|,
  // |z_box|)_inf, the scaled dual residual of OSQP and proxsuite with the relative part at the
  // largest term. r is evaluated explicitly (O(n^2 + active rows * n)) only when the cheap
  // estimate rho |x_{k+1} - x_k|_inf passes the test with the last evaluated scale, so rounding
  // in the subproblem cannot fake convergence and the loop pays for the explicit test about
  // once. The test is on the gradient, not on |x_{k+1} - x_k|: the earlier rule,
  // |x_{k+1} - x_k| <= tol (1 + |x|), asked for steps that rounding (amplified by 1 / rho)
  // cannot deliver once rho is small, and never fired on LP-like problems whose x was already
  // optimal.
  double kktScale = dataScale;
  double previousStep = std::numeric_limits<double>::infinity();
  bool refactorised = false;
  // Proximal iterations in a row that did not lower the best residual estimate by a tenth: the
  // cap counts those, so a converging run (one whose residual keeps falling) never hits it.
  int stalled = 0;
  // Stalled iterations at which the iterate's residual is evaluated (doubling).
  int nextStallTest = kFirstStallTest;
  double bestResidual = std::numeric_limits<double>::infinity();
  for (int k = 0;; ++k) {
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
    const double estimate = rho * stepNorm;
    if (estimate <= settings.proximal_tolerance * kktScale) {
      const double residual = stationarityResidual(kktScale);
      if (residual <= settings.proximal_tolerance * kktScale) return QPStatus::Optimal;
    }
    if (k > 0 && isUnboundedRay(step, hScale)) return QPStatus::Unbounded;
    if (estimate < 0.9 * bestResidual) {
      bestResidual = estimate;
      stalled = 0;
      nextStallTest = kFirstStallTest;
    } else if (++stalled >= nextStallTest || stalled >= settings.max_proximal_iterations) {
      // Progress stalls: the residual has reached the floor that rounding in the subproblems
      // leaves. The iterate is accepted when its explicit residual is within the stall
      // tolerance of its terms (see kStallTolerance); only an iterate that is not optimal
      // to that accuracy after max_proximal_iterations stalled iterations is MaxIterations.
      const double residual = stationarityResidual(kktScale);
      if (residual <= std::max(settings.proximal_tolerance, kStallTolerance) * kktScale) return QPStatus::Optimal;
      if (stalled >= settings.max_proximal_iterations) return QPStatus::MaxIterations;
      nextStallTest *= 2;
    }
    centre = core.x();
    // When steps stall (more than half the previous one: a direction of curvature mu below rho,
    // along which they shrink by only rho / (rho + mu) per iteration; on LP-like problems, an
    // edge walked at |g| / rho per iteration), first an exact line search along the step from
    // x moves the centre to the best feasible point on that line (the proximal method converges
    // from any centre; the stopping test is always at a subproblem's answer), and only when that
    // moves less than one more step is the weight cut tenfold, down to rhoFloor (adaptive
    // weight); the residual estimate rho |step| falls with it. The line search is tried only
    // after an iterate that lowered the best residual estimate (or once the weight is at its
    // floor): on a stance of the slope scenario, line searches that gained nothing alternated
    // with single steps in a two-cycle at 2-3e-7 relative residual, and since each succeeded
    // the weight was never cut (tests/python/test_feasibility.py, the slope stance).
    const bool stalls = k > 0 && stepNorm > 0.5 * previousStep;
    if (stalls && (stalled == 0 || !(rho > rhoFloor)) && extrapolateCentre()) {
      previousStep = std::numeric_limits<double>::infinity();
    } else if (stalls && rho > rhoFloor) {
      rho = std::max(rho * 0.1, rhoFloor);
      if (!core.factorize(problem, rho, limits.dependency_tolerance, pivotRatio))
        detail::fail("H must be positive semi-definite: H + " + detail::show(rho) + " I has no Cholesky factor");
      refactorised = true;
      previousStep = std::numeric_limits<double>::infinity();
    } else {
      previousStep = stepNorm;
    }
  }
}

bool Phase::extrapolateCentre() {
  // x = centre (the feasible answer just found) and d = step: minimise f(x + t d) over t >= 0
  // with every row and bound kept; accept t >= 1 (at least one more step's worth).
  const DenseProblem& p = problem;
  const Eigen::VectorXd& x = centre;
  const Eigen::VectorXd& d = step;
  const double dn = d.lpNorm<Eigen::Infinity>();
  scratch.noalias() = p.H * d;
  const double curvature = d.dot(scratch);
  residual.noalias() = p.H * x;
  const double slope = d.dot(residual) + d.dot(p.g);
  if (!(slope < 0)) return false;
  double t = curvature > 0 ? -slope / curvature : kExtrapolationCap;
  t = std::min(t, kExtrapolationCap);
  if (p.m > 0) {
    row_step.head(p.m).noalias() = p.C.topRows(p.m) * d;
    row_x.head(p.m).noalias() = p.C.topRows(p.m) * x;
    for (int i = 0; i < p.m; ++i) {
      // Rows parallel to d to rounding (the active ones the step stayed on) do not stop it.
      const double v = row_step(i);
      if (std::abs(v) <= kParallel * p.row_norm(i) * dn) continue;
      if (v > 0 && p.upper(i) < kInf) t = std::min(t, std::max(p.upper(i) - row_x(i), 0.0) / v);
      if (v < 0 && p.lower(i) > -kInf) t = std::min(t, std::min(p.lower(i) - row_x(i), 0.0) / v);
    }
  }
  for (int j = 0; j < p.n; ++j) {
    const double v = d(j);
    if (std::abs(v) <= kParallel * dn) continue;
    if (v > 0 && p.ub(j) < kInf) t = std::min(t, std::max(p.ub(j) - x(j), 0.0) / v);
    if (v < 0 && p.lb(j) > -kInf) t = std::min(t, std::min(p.lb(j) - x(j), 0.0) / v);
  }
  if (!(t >= 1.0)) return false;
  centre += t * d;
  return true;
}

double Phase::stationarityResidual(double& scale) {
  // r = H x + g + A'y + C'z + z_box at the core's answer and multipliers; scale becomes the
  // largest of its terms (and the data scale it held).
  const DenseProblem& p = problem;
  const Eigen::VectorXd& x = core.x();
  core.multipliers(y, z, z_box);
  residual.noalias() = p.H * x;
  double s = std::max(
      {scale, residual.lpNorm<Eigen::Infinity>(), p.g.lpNorm<Eigen::Infinity>(), z_box.lpNorm<Eigen::Infinity>()});
  residual += p.g;
  residual += z_box;
  if (p.ne > 0) {
    term.noalias() = p.At.leftCols(p.ne) * y.head(p.ne);
    s = std::max(s, term.lpNorm<Eigen::Infinity>());
    residual += term;
  }
  if (p.m > 0) {
    term.setZero();
    for (int i = 0; i < p.m; ++i)
      if (z(i) != 0.0) term += z(i) * p.C.row(i).transpose();
    s = std::max(s, term.lpNorm<Eigen::Infinity>());
    residual += term;
  }
  scale = s;
  return residual.lpNorm<Eigen::Infinity>();
}

}  // namespace dbm::detail
