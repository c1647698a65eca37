#include "workspace.hpp"

namespace dbm::detail {

Workspace::Workspace(int n, int neCap, int mCap) : n_(n), neCap_(neCap), mCap_(mCap) {
  main.allocate(n, neCap, mCap);
  shortcut.allocate(n, mCap, main.cache);
  original_lower.setZero(mCap);
  original_upper.setZero(mCap);
  Hx.setZero(n);
  cx.setZero(mCap);
  initial_point.setZero(n);
  last_x.setZero(n);
}

void Workspace::ensureElastic() {
  if (has_elastic || mCap_ == 0) return;
  // Variables (x, s), one slack per row of C; rows [C  I] >= lower and [C -I] <= upper: about
  // ten (n + mCap)^2 matrices, which is why it is built only when first needed.
  elastic.allocate(n_ + mCap_, neCap_, 2 * mCap_);
  elastic.problem.H.setZero();  // allocate() leaves it unwritten; it never changes after this
  elastic.problem.H.bottomRightCorner(mCap_, mCap_).setIdentity();
  has_elastic = true;
}

}  // namespace dbm::detail
