#include "workspace.hpp"

namespace dbm::detail {

Workspace::Workspace(int n, int neCap, int mCap, bool leastViolation) {
  main.allocate(n, neCap, mCap);
  shortcut.allocate(n, mCap, main.cache);
  has_elastic = leastViolation && mCap > 0;
  if (has_elastic) {
    // Variables (x, s), one slack per row of C; rows [C  I] >= lower and [C -I] <= upper.
    elastic.allocate(n + mCap, neCap, 2 * mCap);
    elastic.problem.H.bottomRightCorner(mCap, mCap).setIdentity();
  }
  original_lower.setZero(mCap);
  original_upper.setZero(mCap);
  Hx.setZero(n);
  cx.setZero(mCap);
  initial_point.setZero(n);
  last_x.setZero(n);
}

}  // namespace dbm::detail
