#pragma once

#include <stdexcept>
#include <string>

namespace pilesafe {

/// The caller's mistake: a bad value, a malformed file, an unknown field.
///
/// The message names the offending value and where it came from, e.g.
/// `scene.json: object "B3": box size [0.6, 0, 0.3] has a non-positive edge`.
/// Programs map it to exit code 2; every other exception is an internal failure.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace pilesafe
