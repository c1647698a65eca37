#pragma once
// Counts malloc/calloc/realloc calls (which Eigen uses instead of operator new) while armed.
// Defined in test_qp_allocation.cpp by interposing glibc's allocator; counts nothing (and
// mallocCounted() is false) under AddressSanitizer or without glibc.
#include <cstddef>

namespace dbm::test {

bool mallocCounted();
std::size_t mallocCount();
void armMallocCounter(bool armed);

class HeapScope {
 public:
  HeapScope() : start_(mallocCount()) { armMallocCounter(true); }
  ~HeapScope() { stop(); }
  void stop() { armMallocCounter(false); }
  std::size_t mallocs() const { return mallocCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace dbm::test
