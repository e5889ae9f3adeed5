#pragma once

#include <stdexcept>
#include <string>

/// Preconditions of public functions, checked in every build (unlike assert, which the release
/// build removes). A broken precondition is a fault of the caller inside pilesafe, never of
/// the input: the services answer it INTERNAL_ERROR (docs/design.md, "Statuses").
namespace pilesafe {

/// Thrown by PILESAFE_DEMAND: which condition failed, where, and why it must hold.
class ContractViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace pilesafe

/// Throws ContractViolation("file:line: condition: why") unless `condition` holds.
#define PILESAFE_DEMAND(condition, why)                                                                                \
  do {                                                                                                                 \
    if (!(condition)) {                                                                                                \
      throw ::pilesafe::ContractViolation(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": " + #condition + \
                                          ": " + (why));                                                               \
    }                                                                                                                  \
  } while (false)
