#pragma once
// Counts heap allocations while a scope is armed, so tests can prove that per-tick code paths
// allocate nothing once their workspace exists. Both operator new and the C allocator are
// counted (Eigen allocates with malloc); under AddressSanitizer, which owns malloc, only
// operator new is (mallocCounted() tells which).
#include <cstddef>

namespace dbm::test {

std::size_t allocationCount();
void armAllocationCounter(bool armed);
/// True when malloc/calloc/realloc are counted too.
bool mallocCounted();

// Counts the allocations made during its lifetime.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) { armAllocationCounter(true); }
  ~AllocationScope() { armAllocationCounter(false); }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace dbm::test
