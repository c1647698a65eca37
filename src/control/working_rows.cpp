#include "working_rows.hpp"

#include <dbm/spatial/types.hpp>

#include <algorithm>
#include <cmath>

namespace dbm::control::detail {

void WorkingRows::allocate(int rows, int d) {
  rows_ = rows;
  d_ = d;
  index_.assign(static_cast<std::size_t>(rows), 0);
  member_.assign(static_cast<std::size_t>(rows), 0);
  C_.setZero(rows, d);
  lower_.setZero(rows);
  upper_.setZero(rows);
  warm_.setZero(rows + d);
  values_.setZero(rows);
  norms_.setZero(rows);
  gap_.setZero(rows);
  reference_.setZero(d);
  step_.setZero(d);
  haveValues_ = false;
  count_ = 0;
}

namespace {
// Values are refreshed once u has moved so far that rows may have moved by this much (N or Nm).
constexpr double kRefreshDistance = 0.02;
}  // namespace

void WorkingRows::newMatrix(const ReducedProblem& p) {
  norms_ = p.rowNorms();
  maxNorm_ = rows_ > 0 ? norms_.maxCoeff() : 0.0;
  haveValues_ = false;
}

double WorkingRows::distance(const ReducedProblem& p, const Eigen::VectorXd& u) {
  double moved = kInf;
  if (haveValues_) {
    step_ = u - reference_;
    moved = step_.norm();
  }
  if (!(moved * maxNorm_ <= kRefreshDistance)) {
    p.multiplyC(u, values_);
    reference_ = u;
    haveValues_ = true;
    moved = 0.0;
  }
  return moved;
}

void WorkingRows::append(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int row,
                         int side) {
  const std::size_t r = static_cast<std::size_t>(row);
  member_[r] = 1;
  index_[static_cast<std::size_t>(count_)] = row;
  C_.row(count_) = p.row(row);
  lower_[count_] = lower[row];
  upper_[count_] = upper[row];
  warm_[count_] = side;
  ++count_;
}

void WorkingRows::select(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         const Eigen::VectorXd& u, const Eigen::VectorXi* active, double margin,
                         const std::vector<int>* activeRows, int activeCount) {
  const double moved = distance(p, u);
  // Only the selected rows' entries are set (warm() past count_ is zero: the solver's active set
  // over the selected rows has none beyond them), so only those are cleared.
  for (int k = 0; k < count_; ++k) member_[static_cast<std::size_t>(index_[static_cast<std::size_t>(k)])] = 0;
  warm_.head(count_).setZero();
  warm_.tail(d_).setZero();
  count_ = 0;
  // Distance of each row from its nearer bound at u, at least: the reference values' distance
  // less how far u may have moved them (infinite for a row without bounds).
  gap_ = (values_ - lower).cwiseMin(upper - values_) - moved * norms_;
  if (active != nullptr && activeRows != nullptr) {
    // The listed rows are all of active's nonzero ones: those with a bound join whatever their
    // gap, so that one comparison per row decides.
    for (int k = 0; k < activeCount; ++k) {
      const int i = (*activeRows)[static_cast<std::size_t>(k)];
      if (lower[i] > -kInf || upper[i] < kInf) gap_[i] = -kInf;
    }
    for (int i = 0; i < rows_; ++i)
      if (gap_[i] <= margin) append(p, lower, upper, i, (*active)[i]);
    return;
  }
  for (int i = 0; i < rows_; ++i) {
    const int side = active != nullptr ? (*active)[i] : 0;
    if (gap_[i] <= margin || (side != 0 && (lower[i] > -kInf || upper[i] < kInf))) append(p, lower, upper, i, side);
  }
}

int WorkingRows::selectAll(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  int added = 0;
  for (int i = 0; i < rows_; ++i)
    if (!member_[static_cast<std::size_t>(i)] && (lower[i] > -kInf || upper[i] < kInf)) {
      append(p, lower, upper, i, 0);
      ++added;
    }
  return added;
}

int WorkingRows::addViolated(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                             const Eigen::VectorXd& u, double tolerance) {
  const double moved = distance(p, u);
  // A row may be violated beyond tolerance only where its reference value's violation exceeds
  // tolerance less how far u may have moved it; only those rows are evaluated at u.
  gap_ = (lower - values_).cwiseMax(values_ - upper) - (tolerance + moved) * norms_;
  int added = 0;
  if (rows_ == 0 || !(gap_.maxCoeff() > 0.0)) return 0;  // the usual case, settled in one vectorised pass
  for (int i = 0; i < rows_; ++i) {
    if (!(gap_[i] > 0.0) || member_[static_cast<std::size_t>(i)]) continue;
    const double value = moved > 0.0 ? p.row(i).dot(u) : values_[i], allowed = tolerance * norms_[i];
    if (lower[i] - value > allowed || value - upper[i] > allowed) {
      append(p, lower, upper, i, 0);
      ++added;
    }
  }
  return added;
}

void WorkingRows::toAll(const Eigen::VectorXi& selected, Eigen::VectorXi& all, std::vector<int>& rows,
                        int& count) const {
  for (int k = 0; k < count; ++k) all[rows[static_cast<std::size_t>(k)]] = 0;  // the last set's rows only
  count = 0;
  for (int k = 0; k < count_; ++k) {
    const int row = index_[static_cast<std::size_t>(k)];
    all[row] = selected[k];
    if (selected[k] != 0) rows[static_cast<std::size_t>(count++)] = row;
  }
  all.tail(d_) = selected.tail(d_);
}

}  // namespace dbm::control::detail
