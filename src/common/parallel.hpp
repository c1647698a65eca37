#pragma once
// The worker threads of the batch calls (checkMotionBatch, balanceMatrices): a batch is cut into
// one contiguous chunk per worker, so each worker builds its workspace once and no two workers
// write the same output entry.
#include <algorithm>
#include <exception>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "validate.hpp"

namespace dbm::detail {

/// The worker count for `threads` (0: every core std::thread reports, at least 1), never more
/// than `items` (and 1 for an empty batch). Throws for threads < 0.
inline int workerCount(int threads, std::size_t items) {
  if (threads < 0) fail("threads must be >= 0 (0: all cores), got " + show(threads));
  std::size_t n = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : static_cast<std::size_t>(threads);
  n = std::min(n, std::max<std::size_t>(items, 1));
  return static_cast<int>(n);
}

/// Runs chunk(begin, end) over [0, items) on `workers` threads (the calling thread takes the
/// first chunk). The first exception a chunk throws is rethrown here once every worker is done.
template <class Chunk>
void parallelChunks(std::size_t items, int workers, const Chunk& chunk) {
  if (workers <= 1) {
    chunk(std::size_t{0}, items);
    return;
  }
  const auto bounds = [&](int w) { return items * static_cast<std::size_t>(w) / static_cast<std::size_t>(workers); };
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  const auto run = [&](int w) {
    try {
      chunk(bounds(w), bounds(w + 1));
    } catch (...) {
      errors[static_cast<std::size_t>(w)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers) - 1);
  int started = 1;
  try {
    for (; started < workers; ++started) pool.emplace_back(run, started);
  } catch (const std::system_error&) {  // no more threads to be had: the caller runs the rest
  }
  run(0);
  for (int w = started; w < workers; ++w) run(w);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace dbm::detail
