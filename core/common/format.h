#pragma once

#include <string>

#include <fmt/format.h>
#include <Eigen/Core>

namespace pilesafe {

/// "[x, y, z]" with the shortest decimal form that reads back to the same doubles.
template <typename Derived>
std::string FormatVector(const Eigen::MatrixBase<Derived>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += fmt::format("{}", v(i) + 0.0);  // + 0.0 prints −0 as 0
  }
  return out + "]";
}

}  // namespace pilesafe
