#pragma once
// Input checks shared by every public entry point: they throw std::invalid_argument with a
// message that names the offending argument and value, so bad input never turns into a crash
// or a silently wrong matrix.
#include <Eigen/Core>
#include <cmath>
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

}  // namespace dbm::detail
