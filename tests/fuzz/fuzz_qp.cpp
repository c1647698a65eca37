// libFuzzer harness: dbm::QPSolver on random and adversarial problems (NaN, infinities, huge
// and tiny entries, rank-deficient H and A, conflicting bounds), solved cold, then again warm
// after a change of some parts. Bad problems must throw std::invalid_argument; a solve that
// returns must report a status, and an Optimal one a finite x that meets the constraints.
#include <dbm/qp.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_common.hpp"

namespace {

using dbm::fuzz::adversarialDouble;
using dbm::fuzz::mostlyInRange;

void fillMatrix(FuzzedDataProvider& in, Eigen::MatrixXd& m, int rarity) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = mostlyInRange(in, -2.0, 2.0, rarity);
}

// H: 0 (an LP), L L' of a random rank (semi-definite), diagonal, or a raw symmetric matrix.
void fillHessian(FuzzedDataProvider& in, Eigen::MatrixXd& H, int rarity) {
  const int n = static_cast<int>(H.rows());
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: H.setZero(); break;
    case 1: {
      Eigen::MatrixXd L(n, in.ConsumeIntegralInRange<int>(1, n));
      fillMatrix(in, L, rarity);
      H = L * L.transpose();
      break;
    }
    case 2:
      H.setZero();
      for (int i = 0; i < n; ++i) H(i, i) = std::abs(mostlyInRange(in, 0.0, 10.0, rarity));
      break;
    default:
      fillMatrix(in, H, rarity);
      if (in.ConsumeBool()) H = (0.5 * (H + H.transpose())).eval();
  }
}

void fillBounds(FuzzedDataProvider& in, Eigen::VectorXd& lower, Eigen::VectorXd& upper, int rarity) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double a = in.ConsumeBool() ? -dbm::kInf : mostlyInRange(in, -3.0, 1.0, rarity);
    const double b = in.ConsumeBool() ? dbm::kInf : mostlyInRange(in, -1.0, 3.0, rarity);
    lower[i] = a;
    upper[i] = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? a : b;  // sometimes an equality
  }
}

void fillProblem(FuzzedDataProvider& in, dbm::QPProblem& p, int rarity) {
  fillHessian(in, p.H, rarity);
  for (Eigen::Index i = 0; i < p.g.size(); ++i) p.g[i] = mostlyInRange(in, -5.0, 5.0, rarity);
  fillMatrix(in, p.A, rarity);
  if (p.A.rows() >= 2 && in.ConsumeBool()) p.A.row(p.A.rows() - 1) = p.A.row(0);  // dependent rows
  for (Eigen::Index i = 0; i < p.b.size(); ++i) p.b[i] = mostlyInRange(in, -2.0, 2.0, rarity);
  fillMatrix(in, p.C, rarity);
  fillBounds(in, p.lower, p.upper, rarity);
  fillBounds(in, p.lb, p.ub, rarity);
}

// Largest violation of any constraint at x, per unit row norm (as QPResult::violation).
double violation(const dbm::QPProblem& p, const Eigen::VectorXd& x) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < p.A.rows(); ++i) {
    const double norm = p.A.row(i).norm();
    if (norm > 0.0) worst = std::max(worst, std::abs(p.A.row(i).dot(x) - p.b[i]) / norm);
  }
  for (Eigen::Index i = 0; i < p.C.rows(); ++i) {
    const double norm = p.C.row(i).norm(), cx = p.C.row(i).dot(x);
    if (norm > 0.0) worst = std::max({worst, (p.lower[i] - cx) / norm, (cx - p.upper[i]) / norm});
  }
  for (Eigen::Index j = 0; j < x.size(); ++j) worst = std::max({worst, p.lb[j] - x[j], x[j] - p.ub[j]});
  return worst;
}

double scaleOf(const dbm::QPProblem& p, const Eigen::VectorXd& x) {
  double s = 1.0 + x.cwiseAbs().maxCoeff();
  for (const Eigen::VectorXd* v : {&p.b, &p.g}) {
    if (v->size() > 0) s = std::max(s, v->cwiseAbs().maxCoeff());
  }
  for (const Eigen::VectorXd* v : {&p.lower, &p.upper, &p.lb, &p.ub})
    for (Eigen::Index i = 0; i < v->size(); ++i)
      if (std::isfinite((*v)[i])) s = std::max(s, std::abs((*v)[i]));
  return s;
}

void dump(const char* name, const Eigen::MatrixXd& m) {
  std::fprintf(stderr, "%s (%d x %d):", name, static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::fprintf(stderr, "\n ");
    for (Eigen::Index j = 0; j < m.cols(); ++j) std::fprintf(stderr, " %.17g", m(i, j));
  }
  std::fprintf(stderr, "\n");
}

void checkResult(const dbm::QPProblem& p, const dbm::QPResult& r, bool tame) {
  if (std::getenv("DBM_FUZZ_VERBOSE") != nullptr) {  // triage: the problem and the answer
    dump("H", p.H), dump("g", p.g), dump("A", p.A), dump("b", p.b), dump("C", p.C), dump("lower", p.lower);
    dump("upper", p.upper), dump("lb", p.lb), dump("ub", p.ub), dump("x", r.x);
    std::fprintf(stderr, "status %s objective %g violation %g\n", dbm::toString(r.status), r.objective, r.violation);
  }
  DBM_FUZZ_CHECK(r.status != dbm::QPStatus::NotRun);
  DBM_FUZZ_CHECK(r.x.size() == p.variables());
  DBM_FUZZ_CHECK(r.active_set.size() >= p.inequalities() + p.variables());
  if (r.status != dbm::QPStatus::Optimal) return;
  DBM_FUZZ_CHECK(dbm::fuzz::allFinite(r.x));
  DBM_FUZZ_CHECK(std::isfinite(r.objective));
  DBM_FUZZ_CHECK(dbm::fuzz::allFinite(r.y) && dbm::fuzz::allFinite(r.z) && dbm::fuzz::allFinite(r.z_box));
  // Problems whose entries are all moderate must be solved to (a loose multiple of) the tolerance.
  if (tame) DBM_FUZZ_CHECK(violation(p, r.x) <= 1e-6 * scaleOf(p, r.x));
}

bool tameProblem(const dbm::QPProblem& p) {
  const auto moderate = [](const Eigen::MatrixXd& m) {
    return m.size() == 0 || (m.array().isFinite().all() && m.cwiseAbs().maxCoeff() <= 1e3 &&
                             (m.array() == 0.0 || m.array().abs() >= 1e-6).all());
  };
  const auto moderateBound = [](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v[i]) ? std::abs(v[i]) > 1e3 : std::isnan(v[i])) return false;
    return true;
  };
  return moderate(p.H) && moderate(p.g) && moderate(p.A) && moderate(p.b) && moderate(p.C) && moderateBound(p.lower) &&
         moderateBound(p.upper) && moderateBound(p.lb) && moderateBound(p.ub);
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider in(bytes, size);
  const int n = in.ConsumeIntegralInRange<int>(1, 8);
  const int nEq = in.ConsumeIntegralInRange<int>(0, n + 1);
  const int nIneq = in.ConsumeIntegralInRange<int>(0, 10);
  const int rarity = in.ConsumeIntegralInRange<int>(2, 64);  // how often an entry is adversarial
  dbm::QPSettings settings;
  settings.least_violation = in.ConsumeBool();
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0) settings.max_iterations = in.ConsumeIntegralInRange<int>(0, 20);
  try {
    dbm::QPSolver solver(n, nEq, nIneq, settings);
    dbm::QPProblem problem(n, in.ConsumeIntegralInRange<int>(0, nEq), in.ConsumeIntegralInRange<int>(0, nIneq));
    fillProblem(in, problem, rarity);
    bool solved = false;
    try {
      checkResult(problem, solver.solve(problem, dbm::QPChange::All), tameProblem(problem));
      solved = true;
    } catch (const std::invalid_argument&) {
      // documented: non-finite data, NaN or crossed bounds, H not symmetric PSD
    }
    // Change some parts and solve again, warm or cold, flagging what changed.
    for (int round = 0; round < 2 && in.remaining_bytes() > 0; ++round) {
      dbm::QPChange changed = dbm::QPChange::None;
      if (in.ConsumeBool()) {
        for (Eigen::Index i = 0; i < problem.g.size(); ++i) problem.g[i] = mostlyInRange(in, -5.0, 5.0, rarity);
        changed |= dbm::QPChange::G;
      }
      if (in.ConsumeBool()) {
        fillBounds(in, problem.lower, problem.upper, rarity);
        fillBounds(in, problem.lb, problem.ub, rarity);
        changed |= dbm::QPChange::Bounds;
      }
      if (in.ConsumeBool()) {
        for (Eigen::Index i = 0; i < problem.b.size(); ++i) problem.b[i] = mostlyInRange(in, -2.0, 2.0, rarity);
        changed |= dbm::QPChange::B;
      }
      if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
        fillHessian(in, problem.H, rarity);
        changed |= dbm::QPChange::H;
      }
      if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
        fillMatrix(in, problem.C, rarity);
        changed |= dbm::QPChange::C;
      }
      if (!solved) changed = dbm::QPChange::All;
      const dbm::QPStart start = in.ConsumeBool() ? dbm::QPStart::Warm : dbm::QPStart::Cold;
      try {
        checkResult(problem, solver.solve(problem, changed, start), tameProblem(problem));
        solved = true;
      } catch (const std::invalid_argument&) {
        solved = false;
      }
    }
  } catch (const std::invalid_argument&) {
    // documented: sizes out of range
  }
  return 0;
}
