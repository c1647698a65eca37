#pragma once
// Input checks shared by every public entry point: they throw std::invalid_argument with a
// message that names the offending argument and value, so bad input never turns into a crash
// or a silently wrong matrix.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dbm::detail {

[[noreturn]] inline void fail(const std::string& message) { throw std::invalid_argument(message); }

template <class T>
std::string show(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

inline void requireFinite(double value, const char* name) {
  if (!std::isfinite(value)) fail(std::string(name) + " must be finite, got " + show(value));
}

template <class Derived>
void requireFinite(const Eigen::DenseBase<Derived>& m, const char* name) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        fail(std::string(name) + " must be finite, got " + show(m(i, j)) + " at (" + show(i) + ", " + show(j) + ")");
}

template <class Derived>
void requireShape(const Eigen::DenseBase<Derived>& m, Eigen::Index rows, Eigen::Index cols, const char* name) {
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols))
    fail(std::string(name) + " must be " + (rows >= 0 ? show(rows) : std::string("any")) + " x " +
         (cols >= 0 ? show(cols) : std::string("any")) + ", got " + show(m.rows()) + " x " + show(m.cols()));
}

/// An interval per entry, lower(i) <= upper(i), with infinities for "no bound": no NaN, lower
/// below +inf, upper above -inf. The first bad entry is named (e.g. "lower[2] = 1 exceeds
/// upper[2] = 0"); the check itself is one vectorised pass and allocates nothing.
template <class DerivedLower, class DerivedUpper>
void requireInterval(const Eigen::DenseBase<DerivedLower>& lower, const Eigen::DenseBase<DerivedUpper>& upper,
                     const char* lowerName, const char* upperName) {
  const auto lo = lower.derived().array();
  const auto hi = upper.derived().array();
  const double inf = std::numeric_limits<double>::infinity();
  if ((lo <= hi && lo < inf && hi > -inf).all()) return;  // false for NaN too
  const auto entry = [](const char* name, Eigen::Index i) { return std::string(name) + "[" + show(i) + "]"; };
  for (Eigen::Index i = 0; i < lo.size(); ++i)
    if (std::isnan(lo(i))) fail(entry(lowerName, i) + " is NaN");
  for (Eigen::Index i = 0; i < hi.size(); ++i)
    if (std::isnan(hi(i))) fail(entry(upperName, i) + " is NaN");
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (lo(i) == inf) fail(entry(lowerName, i) + " must be below +inf");
    if (hi(i) == -inf) fail(entry(upperName, i) + " must be above -inf");
    if (lo(i) > hi(i))
      fail(entry(lowerName, i) + " = " + show(lo(i)) + " exceeds " + entry(upperName, i) + " = " + show(hi(i)));
  }
}

/// R must be a rotation: finite, max |R'R - I| <= 1e-9 and det R > 0. `what` names it in the
/// message; it is only turned into a string when the check fails (no allocation otherwise).
template <class What>
void requireRotation(const Eigen::Matrix3d& R, const What& what) {
  bool finite = R.allFinite();
  const double orthogonality = finite ? (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() : 0.0;
  if (finite && orthogonality <= 1e-9 && R.determinant() > 0.0) return;
  const std::string name(what);
  if (!finite) requireFinite(R, name.c_str());
  fail(name + " is not a rotation matrix (max |R^T R - I| = " + show(orthogonality) +
       ", det = " + show(R.determinant()) + ")");
}

}  // namespace dbm::detail
