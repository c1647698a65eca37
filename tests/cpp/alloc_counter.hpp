#pragma once
// Counts heap allocations made through operator new while a scope is armed, so tests can prove
// that per-tick code paths allocate nothing once their workspace exists.
#include <cstddef>

namespace dbm::test {

std::size_t allocationCount();
void armAllocationCounter(bool armed);

// Counts the allocations made during its lifetime.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) { armAllocationCounter(true); }
  ~AllocationScope() { armAllocationCounter(false); }
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace dbm::test
