// QPSolver::solve allocates no heap memory once the solver exists, on every path: cold and warm,
// definite and semi-definite (proximal iterations), and infeasible (least-violation phases).
//
// Eigen allocates with malloc rather than operator new, which dbm::test::AllocationScope counts,
// so this file also interposes malloc/calloc/realloc (forwarding to glibc) to count those calls.
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "alloc_counter.hpp"
#include "test_qp_heap_counter.hpp"
#include "test_qp_problem.hpp"

#include <atomic>
#include <cstddef>
#include <random>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
namespace {
std::atomic<bool> g_mallocArmed{false};
std::atomic<std::size_t> g_mallocCount{0};
void noteMalloc() {
  if (g_mallocArmed.load(std::memory_order_relaxed)) g_mallocCount.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
extern "C" void* malloc(std::size_t size) {
  noteMalloc();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  noteMalloc();
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  noteMalloc();
  return __libc_realloc(p, size);
}
namespace dbm::test {
bool mallocCounted() { return true; }
std::size_t mallocCount() { return g_mallocCount.load(); }
void armMallocCounter(bool armed) { g_mallocArmed.store(armed); }
}  // namespace dbm::test
#else
namespace dbm::test {
bool mallocCounted() { return false; }
std::size_t mallocCount() { return 0; }
void armMallocCounter(bool) {}
}  // namespace dbm::test
#endif

using dbm::test::kInf;
using dbm::test::QPData;

namespace {

QPData controllerSizedProblem(std::mt19937& rng, int n, int ne, int m, int rankH, bool infeasible) {
  std::normal_distribution<double> normal;
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = normal(rng);
    return M;
  };
  QPData p(n);
  const Eigen::MatrixXd F = randn(n, rankH);
  p.H = F * F.transpose();
  p.g = randn(n, 1);
  const Eigen::VectorXd x0 = randn(n, 1);
  p.A = randn(ne, n);
  p.b = p.A * x0;
  p.C = randn(m, n);
  p.lower = p.C * x0 - Eigen::VectorXd::Constant(m, 0.5);
  p.upper = p.C * x0 + Eigen::VectorXd::Constant(m, 0.5);
  p.lb = x0.array() - 2.0;
  p.ub = x0.array() + 2.0;
  if (infeasible) {
    p.C.row(1) = p.C.row(0);
    p.lower(1) = p.upper(0) + 1.0;
    p.upper(1) = kInf;
  }
  return p;
}

}  // namespace

TEST_CASE("QPSolver::solve allocates no heap memory", "[qp][alloc]") {
  std::mt19937 rng(21);
  struct Case {
    const char* name;
    int rank;
    bool infeasible;
    dbm::QPStatus expected;
  };
  const Case cases[] = {{"definite", 40, false, dbm::QPStatus::Optimal},
                        {"semi-definite", 20, false, dbm::QPStatus::Optimal},
                        {"linear program", 0, false, dbm::QPStatus::Optimal},
                        {"infeasible (least violation)", 40, true, dbm::QPStatus::Infeasible}};
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const QPData p = controllerSizedProblem(rng, 40, 10, 120, c.rank, c.infeasible);
      QPData q = p;
      q.g.array() += 1e-3;
      dbm::QPSolver solver(40, 10, 120);
      std::size_t news = 0, mallocs = 0;
      dbm::QPStatus cold, warm;
      {
        dbm::test::AllocationScope scope;
        dbm::test::HeapScope heap;
        cold = solver.solve(p.H, p.g, p.A, p.b, p.C, p.lower, p.upper, p.lb, p.ub).status;
        warm = solver.solve(q.H, q.g, q.A, q.b, q.C, q.lower, q.upper, q.lb, q.ub, dbm::QPStart::Warm).status;
        heap.stop();
        news = scope.count();
        mallocs = heap.mallocs();
      }
      REQUIRE(cold == c.expected);
      REQUIRE(warm == c.expected);
      CHECK(news == 0);
      CHECK(mallocs == 0);
    }
  }
}

TEST_CASE("the allocation counters see Eigen's and the solver's allocations", "[qp][alloc]") {
  // Guards the test above against counting nothing: building a solver must register.
  std::size_t news = 0, mallocs = 0;
  {
    dbm::test::AllocationScope scope;
    dbm::test::HeapScope heap;
    dbm::QPSolver solver(10, 2, 20);
    Eigen::MatrixXd m(50, 50);
    m.setZero();
    heap.stop();
    news = scope.count();
    mallocs = heap.mallocs();
  }
  CHECK(news > 0);
  if (dbm::test::mallocCounted()) CHECK(mallocs > 0);
}
