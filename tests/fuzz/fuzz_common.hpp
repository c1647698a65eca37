#pragma once
// Shared by the libFuzzer harnesses of tests/fuzz: decoding adversarial doubles from the fuzzer's
// bytes, and the check that turns a wrong answer into a finding.
#include <fuzzer/FuzzedDataProvider.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace dbm::fuzz {

/// A failed invariant on a call that returned normally: print it and abort, so that libFuzzer
/// records the input as a crash.
[[noreturn]] inline void fail(const char* what, const char* file, int line) {
  std::fprintf(stderr, "fuzz invariant violated: %s (%s:%d)\n", what, file, line);
  std::abort();
}

#define DBM_FUZZ_CHECK(condition)                                        \
  do {                                                                   \
    if (!(condition)) ::dbm::fuzz::fail(#condition, __FILE__, __LINE__); \
  } while (false)

/// A double that is usually in [-scale, scale] and sometimes one of the values that break code:
/// 0, -0, +-inf, NaN, huge, tiny, denormal, the largest double.
inline double adversarialDouble(FuzzedDataProvider& in, double scale = 1.0) {
  const auto kind = in.ConsumeIntegralInRange<int>(0, 15);
  const double inf = std::numeric_limits<double>::infinity();
  switch (kind) {
    case 0: return 0.0;
    case 1: return -0.0;
    case 2: return inf;
    case 3: return -inf;
    case 4: return std::numeric_limits<double>::quiet_NaN();
    case 5: return in.ConsumeBool() ? 1e300 : -1e300;
    case 6: return in.ConsumeBool() ? 1e-300 : -1e-300;
    case 7: return std::numeric_limits<double>::denorm_min();
    case 8: return std::numeric_limits<double>::max();
    case 9: return in.ConsumeFloatingPoint<double>();  // anything, as bits
    default: return in.ConsumeFloatingPointInRange<double>(-scale, scale);
  }
}

/// Mostly a plain value in [lo, hi]; adversarial one time in `rarity`.
inline double mostlyInRange(FuzzedDataProvider& in, double lo, double hi, int rarity = 16) {
  if (in.ConsumeIntegralInRange<int>(0, rarity - 1) == 0) return adversarialDouble(in, hi - lo);
  return in.ConsumeFloatingPointInRange<double>(lo, hi);
}

template <class Derived>
bool allFinite(const Eigen::DenseBase<Derived>& m) {
  return m.derived().array().isFinite().all();
}

}  // namespace dbm::fuzz
