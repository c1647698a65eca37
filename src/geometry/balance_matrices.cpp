// balanceMatrices: balanceMatrix over a list of contacts, on worker threads (each hull is
// independent; libqhull_r and CGAL keep no global state between calls).
#include <dbm/geometry/balance_matrix.hpp>

#include "../common/parallel.hpp"

namespace dbm {

std::vector<BalanceMatrix> balanceMatrices(const std::vector<Contact>& contacts, HullBackend backend, int threads) {
  const int workers = detail::workerCount(threads, contacts.size());
  std::vector<BalanceMatrix> out(contacts.size());
  detail::parallelChunks(contacts.size(), workers, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) out[i] = balanceMatrix(contacts[i], backend);
  });
  return out;
}

}  // namespace dbm
