// QPSolver: input checks, the copy into the workspace, and the least-violation fallback.
#include <dbm/qp/solver.hpp>

#include "workspace.hpp"

#include "../common/validate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace dbm {

namespace {
using detail::fail;
using detail::show;

void requireNoNaN(const Eigen::Ref<const Eigen::VectorXd>& v, const char* name) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isnan(v(i))) fail(std::string(name) + "[" + show(i) + "] is NaN");
}

// lower/upper (or lb/ub): no NaN, lower < +inf, upper > -inf, lower <= upper.
void requireInterval(const Eigen::Ref<const Eigen::VectorXd>& lo, const Eigen::Ref<const Eigen::VectorXd>& hi,
                     const char* loName, const char* hiName) {
  requireNoNaN(lo, loName);
  requireNoNaN(hi, hiName);
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    const double l = lo.size() ? lo(i) : -kInf;
    const double u = hi.size() ? hi(i) : kInf;
    if (l == kInf) fail(std::string(loName) + "[" + show(i) + "] must be below +inf");
    if (u == -kInf) fail(std::string(hiName) + "[" + show(i) + "] must be above -inf");
    if (l > u)
      fail(std::string(loName) + "[" + show(i) + "] = " + show(l) + " exceeds " + hiName + "[" + show(i) +
           "] = " + show(u));
  }
}

template <class Derived>
bool sumIsFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.size() == 0 || std::isfinite(m.sum());
}

// Bitwise equality of the first `rows` rows of stored and given (column by column; both are
// column-major with contiguous columns). Equal bits imply equal values.
bool sameBits(const Eigen::MatrixXd& stored, const Eigen::Ref<const Eigen::MatrixXd>& given, Eigen::Index rows) {
  if (rows == 0) return true;
  for (Eigen::Index j = 0; j < given.cols(); ++j)
    if (std::memcmp(stored.col(j).data(), given.col(j).data(), static_cast<std::size_t>(rows) * sizeof(double)) != 0)
      return false;
  return true;
}

void requireOptionalSize(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index size, const char* name) {
  if (v.size() != 0 && v.size() != size)
    fail(std::string(name) + " must have " + show(size) + " entries (or none), got " + show(v.size()));
}
// The shapes of the inequalities' data (C with at most nIneq rows of n columns, lower/upper
// empty or one entry per row of C, lb/ub empty or n entries), shared by solve and setInitialPoint.
void requireInequalityShapes(int n, int nIneq, const Eigen::Ref<const Eigen::MatrixXd>& C,
                             const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper,
                             const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub) {
  if (C.rows() > nIneq) fail("C has " + show(C.rows()) + " rows, more than n_ineq = " + show(nIneq));
  if (C.rows() > 0) detail::requireShape(C, -1, n, "C");
  requireOptionalSize(lower, C.rows(), "lower");
  requireOptionalSize(upper, C.rows(), "upper");
  requireOptionalSize(lb, n, "lb");
  requireOptionalSize(ub, n, "ub");
}
}  // namespace

QPSolver::QPSolver(int n, int n_eq, int n_ineq, const QPSettings& settings)
    : n_(n), nEq_(n_eq), nIneq_(n_ineq), settings_(settings) {
  if (n < 1) fail("n (number of variables) must be >= 1, got " + show(n));
  if (n_eq < 0) fail("n_eq must be >= 0, got " + show(n_eq));
  if (n_ineq < 0) fail("n_ineq must be >= 0, got " + show(n_ineq));
  setSettings(settings);
  work_ = std::make_unique<qp_detail::Workspace>(n, n_eq, n_ineq, settings.least_violation);
  result_.x.setZero(n);
  result_.active_set.setZero(n_ineq + n);
  result_.y.setZero(n_eq);
  result_.z.setZero(n_ineq);
  result_.z_box.setZero(n);
}

QPSolver::~QPSolver() = default;
QPSolver::QPSolver(QPSolver&&) noexcept = default;
QPSolver& QPSolver::operator=(QPSolver&&) noexcept = default;

void QPSolver::setSettings(const QPSettings& s) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || std::isnan(v)) fail(std::string("QPSettings::") + name + " must be > 0, got " + show(v));
  };
  positive(s.feasibility_tolerance, "feasibility_tolerance");
  positive(s.dependency_tolerance, "dependency_tolerance");
  positive(s.definiteness_tolerance, "definiteness_tolerance");
  positive(s.proximal_weight, "proximal_weight");
  positive(s.proximal_tolerance, "proximal_tolerance");
  positive(s.symmetry_tolerance, "symmetry_tolerance");
  positive(s.time_limit, "time_limit");
  if (s.max_iterations < 1) fail("QPSettings::max_iterations must be >= 1, got " + show(s.max_iterations));
  if (s.max_proximal_iterations < 1)
    fail("QPSettings::max_proximal_iterations must be >= 1, got " + show(s.max_proximal_iterations));
  if (work_ && s.least_violation && !work_->hasElastic && nIneq_ > 0)
    fail("QPSettings::least_violation cannot be switched on after construction");
  settings_ = s;
  if (work_) work_->shortcut.invalidate();  // its cached verdicts used the old tolerances
}

void QPSolver::setActiveSet(const Eigen::Ref<const Eigen::VectorXi>& activeSet) {
  if (activeSet.size() != nIneq_ + n_)
    fail("active set must have n_ineq + n = " + show(nIneq_ + n_) + " entries, got " + show(activeSet.size()));
  for (Eigen::Index i = 0; i < activeSet.size(); ++i)
    if (activeSet(i) < -1 || activeSet(i) > 1)
      fail("active set entries must be -1, 0 or 1, got " + show(activeSet(i)) + " at " + show(i));
  work_->main.warm = activeSet;
  work_->haveWarm = true;
  work_->haveInitialPoint = false;
  work_->haveLastX = false;  // an explicit active set comes without a matching point
  work_->coreHoldsProblem = false;
}

void QPSolver::setInitialPoint(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::MatrixXd>& C,
                               const Eigen::Ref<const Eigen::VectorXd>& lower,
                               const Eigen::Ref<const Eigen::VectorXd>& upper,
                               const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub) {
  detail::requireShape(x, n_, 1, "x");
  detail::requireFinite(x, "x");
  requireInequalityShapes(n_, nIneq_, C, lower, upper, lb, ub);
  Eigen::VectorXi& w = work_->main.warm;
  w.setZero();
  const double tol = settings_.feasibility_tolerance;
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    const double v = C.row(i).dot(x), norm = std::max(C.row(i).norm(), 1e-300);
    if (lower.size() && std::isfinite(lower(i)) && std::abs(v - lower(i)) / norm <= tol * (1 + std::abs(lower(i))))
      w(i) = kAtLower;
    else if (upper.size() && std::isfinite(upper(i)) && std::abs(v - upper(i)) / norm <= tol * (1 + std::abs(upper(i))))
      w(i) = kAtUpper;
  }
  for (int j = 0; j < n_; ++j) {
    if (lb.size() && std::isfinite(lb(j)) && std::abs(x(j) - lb(j)) <= tol * (1 + std::abs(lb(j))))
      w(nIneq_ + j) = kAtLower;
    else if (ub.size() && std::isfinite(ub(j)) && std::abs(x(j) - ub(j)) <= tol * (1 + std::abs(ub(j))))
      w(nIneq_ + j) = kAtUpper;
  }
  work_->initialPoint = x;
  work_->haveInitialPoint = true;
  work_->coreHoldsProblem = false;
  work_->haveWarm = true;
}

const QPResult& QPSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                                const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                                const Eigen::Ref<const Eigen::MatrixXd>& C,
                                const Eigen::Ref<const Eigen::VectorXd>& lower,
                                const Eigen::Ref<const Eigen::VectorXd>& upper,
                                const Eigen::Ref<const Eigen::VectorXd>& lb, const Eigen::Ref<const Eigen::VectorXd>& ub,
                                QPStart start) {
  const auto t0 = std::chrono::steady_clock::now();
  // ---- checks (sizes first, then values) ----
  detail::requireShape(H, n_, n_, "H");
  detail::requireShape(g, n_, 1, "g");
  if (A.rows() > nEq_) fail("A has " + show(A.rows()) + " rows, more than n_eq = " + show(nEq_));
  if (A.rows() > 0) detail::requireShape(A, -1, n_, "A");
  if (b.size() != A.rows()) fail("b must have as many entries as A has rows (" + show(A.rows()) + "), got " + show(b.size()));
  requireInequalityShapes(n_, nIneq_, C, lower, upper, lb, ub);
  qp_detail::Workspace& w = *work_;
  qp_detail::DenseProblem& p = w.main.problem;
  const int ne = static_cast<int>(A.rows()), m = static_cast<int>(C.rows());
  // Matrices bit-for-bit equal to the previous solve's checked copies were checked then: skip
  // their checks and their copies, and keep what the solver derived from them.
  const bool sameH = p.hValid && sameBits(p.H, H, n_);
  const bool sameA = p.aValid && p.ne == ne && (ne == 0 || sameBits(p.A, A, ne));
  const bool sameC = p.cValid && p.m == m && (m == 0 || sameBits(p.C, C, m));
  // The vectors first, so that a bad one leaves the stored problem untouched. A NaN or
  // infinite entry makes the (vectorised) sum non-finite; the element-wise check then names it.
  if (!sumIsFinite(g)) detail::requireFinite(g, "g");
  if (!sumIsFinite(b)) detail::requireFinite(b, "b");
  if (lower.size() || upper.size()) {
    // Compare side by side with missing sides as infinities.
    requireNoNaN(lower, "lower");
    requireNoNaN(upper, "upper");
    for (Eigen::Index i = 0; i < C.rows(); ++i) {
      const double l = lower.size() ? lower(i) : -kInf, u = upper.size() ? upper(i) : kInf;
      if (l == kInf) fail("lower[" + show(i) + "] must be below +inf");
      if (u == -kInf) fail("upper[" + show(i) + "] must be above -inf");
      if (l > u) fail("lower[" + show(i) + "] = " + show(l) + " exceeds upper[" + show(i) + "] = " + show(u));
    }
  }
  if (lb.size() && ub.size()) {
    requireInterval(lb, ub, "lb", "ub");
  } else {
    requireNoNaN(lb, "lb");
    requireNoNaN(ub, "ub");
    for (Eigen::Index j = 0; j < lb.size(); ++j)
      if (lb(j) == kInf) fail("lb[" + show(j) + "] must be below +inf");
    for (Eigen::Index j = 0; j < ub.size(); ++j)
      if (ub(j) == -kInf) fail("ub[" + show(j) + "] must be above -inf");
  }

  // ---- copy into the workspace ----
  // A warm start on the same H, A and C as the previous solve is hot: the core keeps the
  // factorisation of the previous active set instead of rebuilding it.
  const bool warm = start == QPStart::Warm && w.haveWarm;
  const bool sameMatrices = sameH && sameA && sameC;
  const bool hot = warm && w.coreHoldsProblem && sameMatrices;
  if (!sameMatrices) {
    // The copies below are checked as they are made (one pass each); from here on nothing the
    // core derived from the previous matrices may be reused, even if a check throws.
    w.coreHoldsProblem = false;
    ++p.version;
    if (!sameH) {
      if (!p.copyH(H)) detail::requireFinite(H, "H");  // throws, naming the entry
      if (p.hAsymmetry > settings_.symmetry_tolerance * p.hScale) {
        p.hValid = false;
        for (int j = 0; j < n_; ++j)
          for (int i = j + 1; i < n_; ++i)
            if (std::abs(H(i, j) - H(j, i)) > settings_.symmetry_tolerance * p.hScale)
              fail("H must be symmetric: H(" + show(i) + ", " + show(j) + ") = " + show(H(i, j)) + " but H(" +
                   show(j) + ", " + show(i) + ") = " + show(H(j, i)));
      }
      p.hValid = true;  // symmetric to symmetry_tolerance; the Cholesky factorisation reads one triangle
    }
    if (!sameA) {
      p.ne = ne;
      if (!p.copyA(A)) detail::requireFinite(A, "A");
      p.aValid = true;
    }
    if (!sameC) {
      p.m = m;
      if (!p.copyC(C)) detail::requireFinite(C, "C");
      p.cValid = true;
    }
  }
  p.g = g;
  if (ne > 0) p.b.head(ne) = b;
  if (m > 0) {
    if (lower.size()) p.lower.head(m) = lower; else p.lower.head(m).setConstant(-kInf);
    if (upper.size()) p.upper.head(m) = upper; else p.upper.head(m).setConstant(kInf);
  }
  if (lb.size()) p.lb = lb; else p.lb.setConstant(-kInf);
  if (ub.size()) p.ub = ub; else p.ub.setConstant(kInf);
  p.prepare(settings_.feasibility_tolerance, false);  // the copies computed the row norms

  qp_detail::CoreLimits limits;
  limits.feasibilityTolerance = settings_.feasibility_tolerance;
  limits.dependencyTolerance = settings_.dependency_tolerance;
  limits.maxIterations = settings_.max_iterations;
  limits.hasDeadline = std::isfinite(settings_.time_limit);
  if (limits.hasDeadline)
    limits.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(settings_.time_limit));

  // A warm start that cannot keep the factorisation first tries to reach the optimum from its
  // active set on one factorisation of it (see warm_set_shortcut.hpp): bounded work. It is tried
  // when the last warm solve changed at most kMaxChanges entries of the set. After failed tries
  // it waits 1, 3, 7, ... warm solves before the next, so that problems on which it keeps failing
  // (degenerate ones) rarely pay for it.
  constexpr int kAllowedChanges = qp_detail::WarmSetShortcut::kMaxChanges;
  if (warm && !hot) {
    if (w.shortcutWait > 0) {
      --w.shortcutWait;
    } else if (w.lastSetChanges <= kAllowedChanges) {
      if (w.shortcut.tryWarmSet(p, w.main.warm, settings_.dependency_tolerance, settings_.definiteness_tolerance,
                                settings_.max_iterations)) {
        w.shortcutFailures = 0;
        w.coreHoldsProblem = false;  // the core's factorisation is of an earlier problem, if any
        QPResult& r = result_;
        r.status = QPStatus::Optimal;
        r.x = w.shortcut.x();
        r.iterations = w.shortcut.steps();
        r.active_set = w.shortcut.activeSet();
        w.lastSetChanges = static_cast<int>((r.active_set.array() != w.main.warm.array()).count());
        w.shortcut.multipliers(r.y, r.z, r.z_box);
        finishResult(H, g, b, &w.shortcut.rowValues(), &w.shortcut.hx(), t0);
        return r;
      }
      w.shortcutFailures = std::min(w.shortcutFailures + 1, qp_detail::Workspace::kMaxShortcutBackoff);
      w.shortcutWait = (1 << w.shortcutFailures) - 1;
    }
  }

  const Eigen::VectorXd* centre0 = nullptr;
  if (warm) centre0 = w.haveInitialPoint ? &w.initialPoint : (w.haveLastX ? &w.lastX : nullptr);
  int iterations = 0;
  w.coreHoldsProblem = false;  // until main.run returns
  QPStatus status = w.main.run(settings_, limits, warm, centre0, iterations, hot);
  w.coreHoldsProblem = true;
  const qp_detail::GoldfarbIdnani* answer = &w.main.core;

  if (status == QPStatus::Infeasible && w.hasElastic && m > 0) {
    // Phase A: the smallest squared violation of the rows of C (equalities and bounds hard).
    qp_detail::DenseProblem& e = w.elastic.problem;
    e.ne = ne;
    e.m = 2 * m;
    e.g.setZero();
    if (ne > 0) {
      e.At.topLeftCorner(n_, ne) = p.At.leftCols(ne);
      e.At.bottomLeftCorner(nIneq_, ne).setZero();
      e.b.head(ne) = p.b.head(ne);
    }
    ++e.version;
    e.C.setZero();
    e.C.topLeftCorner(m, n_) = p.C.topRows(m);
    e.C.block(m, 0, m, n_) = p.C.topRows(m);
    for (int i = 0; i < m; ++i) {
      e.C(i, n_ + i) = 1.0;
      e.lower(i) = p.lower(i);
      e.upper(i) = kInf;
      e.C(m + i, n_ + i) = -1.0;
      e.lower(m + i) = -kInf;
      e.upper(m + i) = p.upper(i);
    }
    e.lb.head(n_) = p.lb;
    e.ub.head(n_) = p.ub;
    e.lb.tail(nIneq_).setZero();
    e.ub.tail(nIneq_).setConstant(kInf);
    e.prepare(settings_.feasibility_tolerance);
    const QPStatus a = w.elastic.run(settings_, limits, false, nullptr, iterations);
    if (a == QPStatus::Optimal) {
      // Phase B: the best objective among the least-violation points, by widening each row of C
      // by its minimal violation (plus the feasibility tolerance, so rounding cannot make the
      // widened problem infeasible).
      const auto& s = w.elastic.core.x();
      w.originalLower.head(m) = p.lower.head(m);
      w.originalUpper.head(m) = p.upper.head(m);
      for (int i = 0; i < m; ++i) {
        const double norm = p.rowNorm(i);
        if (s(n_ + i) <= settings_.feasibility_tolerance * norm) continue;
        const double slack = s(n_ + i) + 2 * settings_.feasibility_tolerance * norm;
        if (p.lower(i) > -kInf) p.lower(i) -= slack + settings_.feasibility_tolerance * std::abs(p.lower(i));
        if (p.upper(i) < kInf) p.upper(i) += slack + settings_.feasibility_tolerance * std::abs(p.upper(i));
      }
      p.prepare(settings_.feasibility_tolerance, false);
      const QPStatus bStatus = w.main.run(settings_, limits, false, nullptr, iterations);
      p.lower.head(m) = w.originalLower.head(m);
      p.upper.head(m) = w.originalUpper.head(m);
      p.prepare(settings_.feasibility_tolerance, false);
      if (bStatus == QPStatus::Optimal) {
        status = QPStatus::Infeasible;
      } else if (bStatus == QPStatus::MaxIterations || bStatus == QPStatus::TimeLimit) {
        status = bStatus;
      }
    } else if (a == QPStatus::MaxIterations || a == QPStatus::TimeLimit) {
      status = a;
    }
  }

  // ---- result ----
  QPResult& r = result_;
  r.status = status;
  r.x = answer->x();
  r.iterations = iterations;
  r.active_set = answer->activeStatus();
  // How far the set moved from the warm one: the shortcut's next chance (a cold solve gives no
  // evidence either way).
  w.lastSetChanges = warm ? static_cast<int>((r.active_set.array() != w.main.warm.array()).count()) : 0;
  answer->multipliers(r.y, r.z, r.z_box);
  // An optimal solve's last scan already evaluated C x at the answer.
  finishResult(H, g, b, status == QPStatus::Optimal ? answer->rowValuesAtX() : nullptr, nullptr, t0);
  return r;
}

void QPSolver::finishResult(const Eigen::Ref<const Eigen::MatrixXd>& H, const Eigen::Ref<const Eigen::VectorXd>& g,
                            const Eigen::Ref<const Eigen::VectorXd>& b, const Eigen::VectorXd* rowValuesAtX,
                            const Eigen::VectorXd* hxAtX, std::chrono::steady_clock::time_point start) {
  qp_detail::Workspace& w = *work_;
  const qp_detail::DenseProblem& p = w.main.problem;
  QPResult& r = result_;
  const int ne = p.ne, m = p.m;
  const Eigen::VectorXd* hx = hxAtX;
  if (hx == nullptr) {
    w.Hx.noalias() = H * r.x;
    hx = &w.Hx;
  }
  r.objective = 0.5 * r.x.dot(*hx) + g.dot(r.x);
  if (r.status == QPStatus::Optimal || r.status == QPStatus::Infeasible) {
    w.main.warm = r.active_set;
    w.haveWarm = true;
    w.haveInitialPoint = false;
  }
  if (r.status == QPStatus::Optimal) {
    w.lastX = r.x;
    w.haveLastX = true;
  }
  double violation = 0;
  for (int k = 0; k < ne; ++k) violation = std::max(violation, std::abs(p.At.col(k).dot(r.x) - b(k)) / p.eqNorm(k));
  if (m > 0) {
    if (rowValuesAtX == nullptr) {
      w.cx.head(m).noalias() = p.C.topRows(m) * r.x;
      rowValuesAtX = &w.cx;
    }
    // Per unit row norm (by the stored inverses: a division per row costs more than the rest).
    const auto cx = rowValuesAtX->head(m).array();
    const auto inv = p.inverseRowNorm.head(m).array();
    const double worst = ((p.lower.head(m).array() - cx) * inv).max((cx - p.upper.head(m).array()) * inv).maxCoeff();
    violation = std::max(violation, worst);
  }
  for (int j = 0; j < n_; ++j) violation = std::max({violation, p.lb(j) - r.x(j), r.x(j) - p.ub(j)});
  r.violation = violation;
  r.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace dbm
