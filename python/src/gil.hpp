#pragma once
// The threading model of the bindings (README, "Threads"): every call that does real work runs
// without the GIL once its arguments are C++ values, so Python threads run such calls in
// parallel. A stateful object (Data, MotionChecker, QPSolver, PostureGenerator) is still entered
// by one thread at a time: exclusively() waits, without the GIL, until no other thread is in a
// call on the same object (two threads sharing one object are serialised, never racing).
// WholeBodyController has its own mutex (bind_control.cpp). Deadlock rule: nobody waits for an
// object while holding the GIL, and a call claims at most one object.
#include <pybind11/pybind11.h>

namespace dynbal_bindings {

/// While alive, no other ObjectClaim on the same object exists: the constructor waits for it.
class ObjectClaim {
 public:
  explicit ObjectClaim(const void* object);
  ~ObjectClaim();
  ObjectClaim(const ObjectClaim&) = delete;
  ObjectClaim& operator=(const ObjectClaim&) = delete;

 private:
  const void* object_;
};

/// f() without the GIL; its result (a value, copied before the object is let go) is returned.
template <class F>
auto withoutGil(F&& f) {
  pybind11::gil_scoped_release release;
  return f();
}

/// f() without the GIL and with `object` claimed (see ObjectClaim).
template <class F>
auto exclusively(const void* object, F&& f) {
  pybind11::gil_scoped_release release;
  const ObjectClaim claim(object);
  return f();
}

}  // namespace dynbal_bindings
