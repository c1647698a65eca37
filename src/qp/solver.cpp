// QPSolver: input checks, the copy into the workspace, and the least-violation fallback.
#include <dbm/qp/solver.hpp>

#include "dimensions.hpp"
#include "workspace.hpp"

#include "../common/validate.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>

namespace dbm {

namespace {
using detail::fail;
using detail::show;

template <class Derived>
bool sumIsFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.size() == 0 || std::isfinite(m.sum());
}

void requireSize(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index size, const char* name, const char* what) {
  if (v.size() != size)
    fail(std::string(name) + " must have " + show(size) + " entries (" + what + "), got " + show(v.size()));
}

// A problem for n variables with at most nEq equalities and nIneq inequalities.
void requireProblemShape(int n, int nEq, int nIneq, const QPProblemView& q) {
  detail::requireShape(q.H, n, n, "H");
  detail::requireShape(q.g, n, 1, "g");
  if (q.A.rows() > nEq) fail("A has " + show(q.A.rows()) + " rows, more than n_eq = " + show(nEq));
  if (q.A.rows() > 0) detail::requireShape(q.A, -1, n, "A");
  if (q.b.size() != q.A.rows())
    fail("b must have as many entries as A has rows (" + show(q.A.rows()) + "), got " + show(q.b.size()));
  if (q.C.rows() > nIneq) fail("C has " + show(q.C.rows()) + " rows, more than n_ineq = " + show(nIneq));
  if (q.C.rows() > 0) detail::requireShape(q.C, -1, n, "C");
  requireSize(q.lower, q.C.rows(), "lower", "one per row of C");
  requireSize(q.upper, q.C.rows(), "upper", "one per row of C");
  requireSize(q.lb, n, "lb", "one per variable");
  requireSize(q.ub, n, "ub", "one per variable");
}

// Finite entries of H, g, A, b, C and the bounds beyond this magnitude are refused: x and the objective
// (squares and products of them) would overflow, and an "optimal" answer came back as NaN
// (found by libFuzzer). Infinite bounds mean "no bound" and stay allowed.
constexpr double kHugeEntry = 1e150;

void requireModerate(const Eigen::Ref<const Eigen::VectorXd>& v, const char* name) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::abs(v[i]) > kHugeEntry && std::isfinite(v[i]))
      fail(std::string(name) + "[" + show(i) + "] = " + show(v[i]) + " exceeds " + show(kHugeEntry) +
           " in magnitude: scale the problem (an infinite bound means none)");
}

// The same for a matrix (called only once its scale or a row norm is beyond kHugeEntry).
void requireModerateMatrix(const Eigen::Ref<const Eigen::MatrixXd>& M, const char* name) {
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      if (std::abs(M(i, j)) > kHugeEntry)
        fail(std::string(name) + "(" + show(i) + ", " + show(j) + ") = " + show(M(i, j)) + " exceeds " +
             show(kHugeEntry) + " in magnitude: scale the problem");
}

// Entries in which two active sets (of one size) differ, by a loop the compiler vectorises.
int countDifferent(const Eigen::VectorXi& a, const Eigen::VectorXi& b) {
  int count = 0;
  const int* x = a.data();
  const int* y = b.data();
  for (Eigen::Index i = 0; i < a.size(); ++i) count += x[i] != y[i];
  return count;
}

// Debug builds: the parts the caller said are unchanged are the workspace's copies.
[[noreturn]] void failTinyRow(const char* name, int row, const Eigen::Ref<const Eigen::MatrixXd>& M) {
  fail(std::string(name) + "'s row " + show(row) + " is not zero but its largest entry, " +
       show(M.row(row).cwiseAbs().maxCoeff()) + ", is below " + show(detail::DenseProblem::kTinyNorm) +
       ": its squared norm underflows, so no tolerance can be relative to it. Scale the row (or set it to zero)");
}

void assertUnchanged(const detail::DenseProblem& p, const QPProblemView& q, QPChange kept) {
#ifdef NDEBUG
  (void)p, (void)q, (void)kept;
#else
  const int ne = p.ne, m = p.m;
  assert((!hasAny(kept, QPChange::H) || p.H == q.H) && "QPChange says H is unchanged, but it changed");
  assert((!hasAny(kept, QPChange::G) || p.g == q.g) && "QPChange says g is unchanged, but it changed");
  assert((!hasAny(kept, QPChange::A) || p.At.leftCols(ne) == q.A.transpose()) &&
         "QPChange says A is unchanged, but it changed");
  assert((!hasAny(kept, QPChange::B) || p.b.head(ne) == q.b) && "QPChange says b is unchanged, but it changed");
  assert((!hasAny(kept, QPChange::C) || p.C.topRows(m) == q.C) && "QPChange says C is unchanged, but it changed");
  assert((!hasAny(kept, QPChange::Bounds) ||
          (p.lower.head(m) == q.lower && p.upper.head(m) == q.upper && p.lb == q.lb && p.ub == q.ub)) &&
         "QPChange says the bounds are unchanged, but they changed");
#endif
}
}  // namespace

QPSolver::QPSolver(int n, int n_eq, int n_ineq, const QPSettings& settings)
    : n_(n), nEq_(n_eq), nIneq_(n_ineq), settings_(settings) {
  detail::requireDimensions(n, n_eq, n_ineq);
  setSettings(settings);
  work_ = std::make_unique<detail::Workspace>(n, n_eq, n_ineq);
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
  settings_ = s;
  if (work_) {  // the copies' checks and the factorisations' verdicts used the old tolerances
    work_->main.cache.invalidateTolerances();
    work_->elastic.cache.invalidateTolerances();
  }
}

void QPSolver::reserveLeastViolation() { work_->ensureElastic(); }

void QPSolver::setActiveSet(const Eigen::Ref<const Eigen::VectorXi>& activeSet) {
  if (activeSet.size() != nIneq_ + n_)
    fail("active set must have n_ineq + n = " + show(nIneq_ + n_) + " entries, got " + show(activeSet.size()));
  unsigned outside = 0;  // one vectorised test first: -1, 0 and 1 are the unsigned 0, 1, 2 after + 1
  for (Eigen::Index i = 0; i < activeSet.size(); ++i) outside |= static_cast<unsigned>(activeSet(i)) + 1u > 2u;
  if (outside != 0)
    for (Eigen::Index i = 0; i < activeSet.size(); ++i)
      if (activeSet(i) < -1 || activeSet(i) > 1)
        fail("active set entries must be -1, 0 or 1, got " + show(activeSet(i)) + " at " + show(i));
  work_->main.warm = activeSet;
  detail::CacheState& cache = work_->main.cache;
  cache.warm_set = true;
  cache.initial_point = false;
  cache.last_x = false;      // an explicit active set comes without a matching point
  cache.active_set = false;  // and replaces the core's own
  cache.shortcut_answer = false;
}

void QPSolver::setInitialPoint(const Eigen::Ref<const Eigen::VectorXd>& x, const QPProblem& problem) {
  detail::requireShape(x, n_, 1, "x");
  detail::requireFinite(x, "x");
  requireProblemShape(n_, nEq_, nIneq_, problem);
  const Eigen::MatrixXd& C = problem.C;
  const Eigen::VectorXd &lower = problem.lower, &upper = problem.upper, &lb = problem.lb, &ub = problem.ub;
  Eigen::VectorXi& w = work_->main.warm;
  w.setZero();
  const double tol = settings_.feasibility_tolerance;
  const int atLower = toInt(ActiveBound::AtLower), atUpper = toInt(ActiveBound::AtUpper);
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    const double v = C.row(i).dot(x), norm = std::max(C.row(i).norm(), 1e-300);
    if (std::isfinite(lower(i)) && std::abs(v - lower(i)) / norm <= tol * (1 + std::abs(lower(i))))
      w(i) = atLower;
    else if (std::isfinite(upper(i)) && std::abs(v - upper(i)) / norm <= tol * (1 + std::abs(upper(i))))
      w(i) = atUpper;
  }
  for (int j = 0; j < n_; ++j) {
    if (std::isfinite(lb(j)) && std::abs(x(j) - lb(j)) <= tol * (1 + std::abs(lb(j))))
      w(nIneq_ + j) = atLower;
    else if (std::isfinite(ub(j)) && std::abs(x(j) - ub(j)) <= tol * (1 + std::abs(ub(j))))
      w(nIneq_ + j) = atUpper;
  }
  work_->initial_point = x;
  detail::CacheState& cache = work_->main.cache;
  cache.warm_set = true;
  cache.initial_point = true;
  cache.active_set = false;
  cache.shortcut_answer = false;
}

const QPResult& QPSolver::solve(const QPProblem& problem, QPChange changed, QPStart start) {
  return solve(QPProblemView(problem), changed, start);
}

const QPResult& QPSolver::solve(const QPProblemView& problem, QPChange changed, QPStart start) {
  const auto t0 = std::chrono::steady_clock::now();
  requireProblemShape(n_, nEq_, nIneq_, problem);
  detail::CacheState& cache = work_->main.cache;
  // Parts no earlier call holds checked copies of are read whatever the caller says.
  const QPChange read = changed | ~cache.stored;
  try {
    readProblem(problem, read);
    solveStored(start, t0);
  } catch (...) {
    cache.stored &= ~read;  // nothing a call that threw has read counts as checked
    throw;
  }
  return result_;
}

void QPSolver::readProblem(const QPProblemView& problem, QPChange read) {
  detail::Workspace& w = *work_;
  detail::DenseProblem& p = w.main.problem;
  detail::CacheState& cache = w.main.cache;
  const int ne = problem.equalities(), m = problem.inequalities();
  // A part with another number of rows has changed, whatever the mask says.
  if (ne != p.ne && !(hasAny(read, QPChange::A) && hasAny(read, QPChange::B)))
    fail("A has " + show(ne) + " rows, the last solve's had " + show(p.ne) + ": QPChange must include A and B");
  if (m != p.m && !(hasAny(read, QPChange::C) && hasAny(read, QPChange::Bounds)))
    fail("C has " + show(m) + " rows, the last solve's had " + show(p.m) + ": QPChange must include C and Bounds");
  assertUnchanged(p, problem, ~read);
  // The vectors first, so that a bad one leaves the stored problem untouched. A NaN or
  // infinite entry makes the (vectorised) sum non-finite; the element-wise check then names it.
  if (hasAny(read, QPChange::G) && !sumIsFinite(problem.g)) detail::requireFinite(problem.g, "g");
  if (hasAny(read, QPChange::B) && !sumIsFinite(problem.b)) detail::requireFinite(problem.b, "b");
  if (hasAny(read, QPChange::Bounds)) {
    detail::requireInterval(problem.lower, problem.upper, "lower", "upper");
    detail::requireInterval(problem.lb, problem.ub, "lb", "ub");
  }
  if (hasAny(read, QPChange::G)) requireModerate(problem.g, "g");
  if (hasAny(read, QPChange::B)) requireModerate(problem.b, "b");
  if (hasAny(read, QPChange::Bounds)) {
    requireModerate(problem.lower, "lower");
    requireModerate(problem.upper, "upper");
    requireModerate(problem.lb, "lb");
    requireModerate(problem.ub, "ub");
  }

  // ---- copy into the workspace ----
  // The matrices are checked as they are copied (one pass each); from here on nothing derived
  // from the parts being read may be reused, even if a check throws.
  cache.invalidate(read);
  const QPProblemView& q = problem;
  if (hasAny(read, QPChange::H)) {
    if (!p.copyH(q.H)) detail::requireFinite(q.H, "H");  // throws, naming the entry
    if (p.h_scale > kHugeEntry) requireModerateMatrix(q.H, "H");
    // H = 5e-324 passed as definite (a 1 x 1 H's one pivot is its largest entry) and gave x = inf
    // (found by tests/fuzz): a nonzero H below kTinyNorm is refused, as tiny rows are.
    if (p.h_max > 0.0 && p.h_max < detail::DenseProblem::kTinyNorm)
      fail("H is not zero but its largest entry, " + show(p.h_max) + ", is below " +
           show(detail::DenseProblem::kTinyNorm) + ": scale the problem (or set H to zero)");
    if (p.h_asymmetry > settings_.symmetry_tolerance * p.h_scale) {
      for (int j = 0; j < n_; ++j)
        for (int i = j + 1; i < n_; ++i)
          if (std::abs(q.H(i, j) - q.H(j, i)) > settings_.symmetry_tolerance * p.h_scale)
            fail("H must be symmetric: H(" + show(i) + ", " + show(j) + ") = " + show(q.H(i, j)) + " but H(" + show(j) +
                 ", " + show(i) + ") = " + show(q.H(j, i)));
    }
    // Symmetric to symmetry_tolerance; the Cholesky factorisation reads one triangle.
    p.h_min_eigenvalue = q.h_min_eigenvalue > 0.0 ? q.h_min_eigenvalue : 0.0;  // NaN: none
  }
  if (hasAny(read, QPChange::A)) {
    p.ne = ne;
    // A row norm that is not finite: a non-finite entry, or entries whose squares overflow.
    if (!p.copyA(q.A)) detail::requireFinite(q.A, "A");
    if (ne > 0 && !(p.eq_norm.head(ne).maxCoeff() <= kHugeEntry)) requireModerateMatrix(q.A, "A");
    if (p.tiny_equality >= 0) failTinyRow("A", p.tiny_equality, q.A);
  }
  if (hasAny(read, QPChange::C)) {
    p.m = m;
    if (!p.copyC(q.C)) detail::requireFinite(q.C, "C");
    if (m > 0 && !(p.row_norm.head(m).maxCoeff() <= kHugeEntry)) requireModerateMatrix(q.C, "C");
    if (p.tiny_inequality >= 0) failTinyRow("C", p.tiny_inequality, q.C);
  }
  if (hasAny(read, QPChange::G)) p.g = q.g;
  if (hasAny(read, QPChange::B) && ne > 0) p.b.head(ne) = q.b;
  if (hasAny(read, QPChange::Bounds)) {
    if (m > 0) {
      p.lower.head(m) = q.lower;
      p.upper.head(m) = q.upper;
    }
    p.lb = q.lb;
    p.ub = q.ub;
  }
  // The scan thresholds follow the bounds and the row norms (which the copies computed).
  if (hasAny(read, QPChange::C | QPChange::Bounds)) p.prepare(settings_.feasibility_tolerance, false);
  cache.stored |= read;
}

void QPSolver::solveStored(QPStart start, std::chrono::steady_clock::time_point t0) {
  detail::Workspace& w = *work_;
  detail::DenseProblem& p = w.main.problem;
  detail::CacheState& cache = w.main.cache;
  const int ne = p.ne, m = p.m;
  // A warm start on the same H, A and C as the previous solve is hot: the core keeps the
  // factorisation of the previous active set instead of rebuilding it.
  const bool warm = start == QPStart::Warm && cache.warm_set;
  const bool hot = warm && cache.active_set;
  detail::CoreLimits limits;
  limits.feasibility_tolerance = settings_.feasibility_tolerance;
  limits.dependency_tolerance = settings_.dependency_tolerance;
  limits.max_iterations = settings_.max_iterations;
  limits.has_deadline = std::isfinite(settings_.time_limit);
  if (limits.has_deadline)
    limits.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(settings_.time_limit));

  // A warm start that cannot keep the factorisation first tries to reach the optimum from its
  // active set on one factorisation of it (see warm_set_shortcut.hpp): bounded work. It is tried
  // when the last warm solve changed at most kMaxChanges entries of the set. After failed tries
  // it waits 1, 3, 7, ... warm solves before the next, so that problems on which it keeps failing
  // (degenerate ones) rarely pay for it.
  constexpr int kAllowedChanges = detail::WarmSetShortcut::kMaxChanges;
  // The shortcut's answer, its final set's state, is the last solve's and only g has changed
  // since: the new KKT point of that set from the kept factorisations, and dual steps from there.
  const bool shortcutHot = warm && cache.shortcut_answer && !cache.initial_point;
  cache.shortcut_answer = false;  // until a shortcut certifies this solve
  const auto acceptShortcut = [&]() {
    cache.active_set = false;  // the core's factorisation is of an earlier problem, if any
    cache.shortcut_answer = true;
    QPResult& r = result_;
    r.status = QPStatus::Optimal;
    r.x = w.shortcut.x();
    r.iterations = w.shortcut.steps();
    r.active_set = w.shortcut.activeSet();
    w.last_set_changes = countDifferent(r.active_set, w.main.warm);
    w.shortcut.multipliers(r.y, r.z, r.z_box);
    if (w.z_extent > m) r.z.segment(m, w.z_extent - m).setZero();  // left by a solve with more rows
    w.z_extent = m;
    finishResult(&w.shortcut.rowValues(), &w.shortcut.hx(), t0);
  };
  if (shortcutHot && w.shortcut.resolveLinearTerm(p, settings_.max_iterations)) {
    acceptShortcut();
    return;
  }
  if (warm && !hot) {
    if (w.shortcut_wait > 0) {
      --w.shortcut_wait;
    } else if (w.last_set_changes <= kAllowedChanges) {
      if (w.shortcut.tryWarmSet(p, w.main.warm, settings_.dependency_tolerance, settings_.definiteness_tolerance,
                                settings_.max_iterations)) {
        w.shortcut_failures = 0;
        acceptShortcut();
        return;
      }
      w.shortcut_failures = std::min(w.shortcut_failures + 1, detail::Workspace::kMaxShortcutBackoff);
      w.shortcut_wait = (1 << w.shortcut_failures) - 1;
    }
  }

  const Eigen::VectorXd* centre0 = nullptr;
  if (warm) centre0 = cache.initial_point ? &w.initial_point : (cache.last_x ? &w.last_x : nullptr);
  int iterations = 0;
  cache.active_set = false;  // until main.run returns
  QPStatus status = w.main.run(settings_, limits, warm, centre0, iterations, hot);
  cache.active_set = true;
  const detail::GoldfarbIdnani* answer = &w.main.core;

  if (status == QPStatus::Infeasible && settings_.least_violation && m > 0) {
    w.ensureElastic();  // allocates at the first need (see reserveLeastViolation)
    // Phase A: the smallest squared violation of the rows of C (equalities and bounds hard).
    detail::DenseProblem& e = w.elastic.problem;
    e.ne = ne;
    e.m = 2 * m;
    e.g.setZero();
    if (ne > 0) {
      e.At.topLeftCorner(n_, ne) = p.At.leftCols(ne);
      e.At.bottomLeftCorner(nIneq_, ne).setZero();
      e.b.head(ne) = p.b.head(ne);
    }
    w.elastic.cache.invalidate(~QPChange::H);  // its H, [0 0; 0 I], never changes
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
      w.original_lower.head(m) = p.lower.head(m);
      w.original_upper.head(m) = p.upper.head(m);
      for (int i = 0; i < m; ++i) {
        const double norm = p.row_norm(i);
        if (s(n_ + i) <= settings_.feasibility_tolerance * norm) continue;
        const double slack = s(n_ + i) + 2 * settings_.feasibility_tolerance * norm;
        if (p.lower(i) > -kInf) p.lower(i) -= slack + settings_.feasibility_tolerance * std::abs(p.lower(i));
        if (p.upper(i) < kInf) p.upper(i) += slack + settings_.feasibility_tolerance * std::abs(p.upper(i));
      }
      p.prepare(settings_.feasibility_tolerance, false);
      const QPStatus bStatus = w.main.run(settings_, limits, false, nullptr, iterations);
      p.lower.head(m) = w.original_lower.head(m);
      p.upper.head(m) = w.original_upper.head(m);
      p.prepare(settings_.feasibility_tolerance, false);
      if (bStatus == QPStatus::Optimal) {
        status = QPStatus::LeastViolation;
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
  w.last_set_changes = warm ? countDifferent(r.active_set, w.main.warm) : 0;
  answer->multipliers(r.y, r.z, r.z_box);
  w.z_extent = nIneq_;  // (it zeroes all of z first: conservative)
  // An optimal solve's last scan already evaluated C x at the answer.
  finishResult(status == QPStatus::Optimal ? answer->rowValuesAtX() : nullptr, nullptr, t0);
}

void QPSolver::finishResult(const Eigen::VectorXd* rowValuesAtX, const Eigen::VectorXd* hxAtX,
                            std::chrono::steady_clock::time_point start) {
  detail::Workspace& w = *work_;
  const detail::DenseProblem& p = w.main.problem;
  detail::CacheState& cache = w.main.cache;
  QPResult& r = result_;
  const int ne = p.ne, m = p.m;
  const Eigen::VectorXd* hx = hxAtX;
  if (hx == nullptr) {
    w.Hx.noalias() = p.H * r.x;
    hx = &w.Hx;
  }
  r.objective = 0.5 * r.x.dot(*hx) + p.g.dot(r.x);
  if (r.status == QPStatus::Optimal || r.status == QPStatus::LeastViolation || r.status == QPStatus::Infeasible) {
    w.main.warm = r.active_set;
    cache.warm_set = true;
    cache.initial_point = false;
  }
  if (r.status == QPStatus::Optimal) {
    w.last_x = r.x;
    cache.last_x = true;
  }
  double violation = 0;
  for (int k = 0; k < ne; ++k) violation = std::max(violation, std::abs(p.At.col(k).dot(r.x) - p.b(k)) / p.eq_norm(k));
  if (m > 0) {
    if (rowValuesAtX == nullptr) {
      w.cx.head(m).noalias() = p.C.topRows(m) * r.x;
      rowValuesAtX = &w.cx;
    }
    // Per unit row norm (by the stored inverses: a division per row costs more than the rest).
    const auto cx = rowValuesAtX->head(m).array();
    const auto inv = p.inverse_row_norm.head(m).array();
    const double worst = ((p.lower.head(m).array() - cx) * inv).max((cx - p.upper.head(m).array()) * inv).maxCoeff();
    violation = std::max(violation, worst);
  }
  for (int j = 0; j < n_; ++j) violation = std::max({violation, p.lb(j) - r.x(j), r.x(j) - p.ub(j)});
  r.violation = violation;
  r.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace dbm
