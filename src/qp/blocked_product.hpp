#pragma once
// Dense products that never touch the heap.
#include <Eigen/Core>
#include <algorithm>

namespace dbm::detail {

// out = lhs * rhs (out -= lhs * rhs when Subtract) in blocks of at most 64 in every dimension, so that the product's
// packing buffers stay within Eigen's stack allocation limit (no heap).
template <bool Subtract = false, typename Lhs, typename Rhs, typename Out>
void productInBlocks(const Lhs& lhs, const Rhs& rhs, Out&& out) {
  constexpr int kBlock = 64;
  const int rowsAll = static_cast<int>(lhs.rows()), colsAll = static_cast<int>(rhs.cols()),
            depthAll = static_cast<int>(lhs.cols());
  if (depthAll == 0) {
    if (!Subtract) out.setZero();
    return;
  }
  for (int r0 = 0; r0 < rowsAll; r0 += kBlock) {
    const int rows = std::min(kBlock, rowsAll - r0);
    for (int c0 = 0; c0 < colsAll; c0 += kBlock) {
      const int cols = std::min(kBlock, colsAll - c0);
      auto o = out.block(r0, c0, rows, cols);
      for (int k0 = 0; k0 < depthAll; k0 += kBlock) {
        const int depth = std::min(kBlock, depthAll - k0);
        if (Subtract) {
          o.noalias() -= lhs.block(r0, k0, rows, depth) * rhs.block(k0, c0, depth, cols);
        } else if (k0 == 0) {
          o.noalias() = lhs.block(r0, k0, rows, depth) * rhs.block(k0, c0, depth, cols);
        } else {
          o.noalias() += lhs.block(r0, k0, rows, depth) * rhs.block(k0, c0, depth, cols);
        }
      }
    }
  }
}

/// out -= lhs * rhs, in blocks as productInBlocks.
template <typename Lhs, typename Rhs, typename Out>
void subtractProductInBlocks(const Lhs& lhs, const Rhs& rhs, Out&& out) {
  productInBlocks<true>(lhs, rhs, out);
}

}  // namespace dbm::detail
