#include "workspace.hpp"

namespace dbm::qp_detail {

Workspace::Workspace(int n, int neCap, int mCap, bool leastViolation) {
  main.allocate(n, neCap, mCap);
  shortcut.allocate(n, mCap, main.cache);
  hasElastic = leastViolation && mCap > 0;
  if (hasElastic) {
    // Variables (x, s), one slack per row of C; rows [C  I] >= lower and [C -I] <= upper.
    elastic.allocate(n + mCap, neCap, 2 * mCap);
    elastic.problem.H.bottomRightCorner(mCap, mCap).setIdentity();
  }
  originalLower.setZero(mCap);
  originalUpper.setZero(mCap);
  Hx.setZero(n);
  cx.setZero(mCap);
  initialPoint.setZero(n);
  lastX.setZero(n);
}

}  // namespace dbm::qp_detail
