#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// Sanitizers bring their own malloc; interposing it there would bypass their checks.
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
std::atomic<std::size_t> g_count{0};
std::atomic<bool> g_armed{false};

inline void countOne() {
  if (g_armed.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if DBM_COUNT_MALLOC
// The C allocator, interposed: count, then forward to glibc's implementation.
extern "C" {
// NOLINTBEGIN(readability-identifier-naming): glibc's names
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
// NOLINTEND(readability-identifier-naming)
void* malloc(std::size_t size) {
  countOne();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  countOne();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  countOne();
  return __libc_realloc(p, size);
}
}
#endif

// Every form of the global operator new and delete is replaced, so allocation and release
// always pair malloc with free (AddressSanitizer checks that pairing) and each allocation made
// through new counts once.
namespace {
void* countedAlloc(std::size_t size, std::size_t alignment = 0) noexcept {
  if (size == 0) size = 1;
#if DBM_COUNT_MALLOC
  countOne();
  if (alignment <= alignof(std::max_align_t)) return __libc_malloc(size);
  return __libc_memalign(alignment, size);
#else
  countOne();
  if (alignment <= alignof(std::max_align_t)) return std::malloc(size);
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
#endif
}

void* countedAllocOrThrow(std::size_t size, std::size_t alignment = 0) {
  if (void* p = countedAlloc(size, alignment)) return p;
  throw std::bad_alloc();
}
}  // namespace

namespace dbm::test {
std::size_t allocationCount() { return g_count.load(); }
void armAllocationCounter(bool armed) { g_armed.store(armed); }
bool mallocCounted() { return DBM_COUNT_MALLOC != 0; }
}  // namespace dbm::test

void* operator new(std::size_t size) { return countedAllocOrThrow(size); }
void* operator new[](std::size_t size) { return countedAllocOrThrow(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return countedAlloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return countedAlloc(size); }
void* operator new(std::size_t size, std::align_val_t a) {
  return countedAllocOrThrow(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return countedAllocOrThrow(size, static_cast<std::size_t>(a));
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAlloc(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAlloc(size, static_cast<std::size_t>(a));
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
