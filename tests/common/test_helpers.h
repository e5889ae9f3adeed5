#pragma once

#include <string>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "core/common/format.h"
#include "core/common/input_error.h"

namespace pilesafe::test {

/// Passes when every component of `actual` is within `tolerance` of `expected`; prints both.
template <typename A, typename B>
::testing::AssertionResult VectorsNear(const Eigen::MatrixBase<A>& actual, const Eigen::MatrixBase<B>& expected,
                                       double tolerance) {
  if (actual.size() == expected.size() && ((actual - expected).cwiseAbs().array() <= tolerance).all()) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "actual " << FormatVector(actual) << " vs expected " << FormatVector(expected)
                                       << " (tolerance " << tolerance << ")";
}

/// Runs `f`, expecting an InputError whose message contains every one of `parts`.
template <typename F>
::testing::AssertionResult ThrowsInputError(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const auto& part : parts) {
      if (what.find(part) == std::string::npos) {
        return ::testing::AssertionFailure() << "message \"" << what << "\" lacks \"" << part << "\"";
      }
    }
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-InputError: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace pilesafe::test
