// Per-tick calls must not touch the heap once Data exists. Eigen allocates with malloc, not
// operator new, so besides dbm::test::AllocationScope this file counts malloc/calloc/realloc
// by interposing them (forwarding to glibc) while a counter is armed. Sanitizer builds keep
// their own malloc, so there only operator new is counted.
#include <catch2/catch.hpp>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>

#include <atomic>
#include <cstddef>

#include "alloc_counter.hpp"
#include "dynamics_test_helpers.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define DBM_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DBM_COUNT_MALLOC 0
#endif
#endif
#if !defined(DBM_COUNT_MALLOC) && defined(__GLIBC__)
#define DBM_COUNT_MALLOC 1
#endif
#if !defined(DBM_COUNT_MALLOC)
#define DBM_COUNT_MALLOC 0
#endif

namespace {
std::atomic<std::size_t> g_malloc_calls{0};
std::atomic<bool> g_malloc_armed{false};

// Counts malloc-family calls during its lifetime (0 when they cannot be counted).
class MallocScope {
 public:
  MallocScope() : start_(g_malloc_calls.load()) { g_malloc_armed.store(true); }
  ~MallocScope() { g_malloc_armed.store(false); }
  std::size_t count() const { return g_malloc_calls.load() - start_; }

 private:
  std::size_t start_;
};
}  // namespace

#if DBM_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
  if (g_malloc_armed.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_malloc_armed.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_malloc_armed.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}
#endif

using namespace dbm;

TEST_CASE("the malloc counter sees Eigen's allocations, also inside libdbm", "[dynamics][allocation]") {
  if (!DBM_COUNT_MALLOC) return;
  const Model& model = dbm::test::humanoidModel();
  const Eigen::VectorXd q = neutralConfiguration(model);
  MallocScope scope;
  Eigen::VectorXd grown(1000);
  grown.setZero();
  CHECK(scope.count() == 1);
  const Eigen::VectorXd returned = integrate(model, q, Eigen::VectorXd::Zero(model.nv));  // allocates in the library
  CHECK(scope.count() >= 3);
}

TEST_CASE("per-tick dynamics calls do not allocate", "[dynamics][allocation]") {
  const Model& model = dbm::test::humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = randomConfiguration(model, 1);
  const Eigen::VectorXd v = dbm::test::randomVelocity(model, 1);
  const Eigen::VectorXd a = dbm::test::randomVelocity(model, 2);
  Eigen::VectorXd q_next(model.nq), v_diff(model.nv);
  Eigen::MatrixXd J(6, model.nv);
  int frames[4];
  const char* names[4] = {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"};
  for (int k = 0; k < 4; ++k) frames[k] = model.frameId(names[k]);
  Vector6d sink = Vector6d::Zero();
  double scalar_sink = 0.0;

  auto tick = [&] {
    computeAllTerms(model, data, q, v);
    for (int frame : frames) {
      frameJacobian(model, data, frame, Reference::WorldAligned, J);
      frameJacobian(model, data, frame, Reference::Local, J);
      sink += frameAccelerationBias(model, data, frame, Reference::WorldAligned);
      sink += frameVelocity(model, data, frame, Reference::Local);
      scalar_sink += framePlacement(model, data, frame).translation.x();
    }
    forwardKinematics(model, data, q);
    forwardKinematics(model, data, q, v);
    scalar_sink += crba(model, data, q)(0, 0);
    scalar_sink += computeInertiaMatrix(model, data)(0, 0);
    scalar_sink += rnea(model, data, q, v, a)[0];
    scalar_sink += nonlinearEffects(model, data, q, v)[0];
    scalar_sink += gravityTorques(model, data, q)[0];
    scalar_sink += centerOfMass(model, data, q).x();
    scalar_sink += centerOfMassVelocity(model, data, q, v).x();
    scalar_sink += centerOfMassJacobian(model, data, q)(0, 0);
    scalar_sink += centerOfMassAccelerationBias(model, data, q, v).x();
    scalar_sink += centroidalMomentum(model, data, q, v)[0];
    scalar_sink += centroidalMomentumMatrix(model, data, q)(0, 0);
    integrate(model, q, v, q_next);
    difference(model, q, q_next, v_diff);
    scalar_sink += totalMass(model);
  };
  tick();  // warm-up: anything lazily initialised happens here, outside the counted scope
  dbm::test::AllocationScope new_scope;
  MallocScope malloc_scope;
  for (int i = 0; i < 3; ++i) tick();
  const std::size_t news = new_scope.count(), mallocs = malloc_scope.count();
  CHECK(news == 0);
  CHECK(mallocs == 0);
  CHECK(std::isfinite(sink.sum() + scalar_sink));
}
