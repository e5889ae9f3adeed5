#pragma once

#include <cmath>

namespace pilesafe::drivers {

/// Whether a range lies between its two neighbours on a line of beams or pixels — farther
/// than one and nearer than the other, by more than `jump` metres each way — as a return
/// that fell on a depth edge and mixed the near and the far surface does. Non-finite ranges
/// are never mixed and never make a neighbour mixed.
inline bool IsMixedMeasurement(float previous, float here, float next, double jump) {
  if (!std::isfinite(previous) || !std::isfinite(here) || !std::isfinite(next)) return false;
  const double before = here - previous, after = next - here;
  return std::abs(before) > jump && std::abs(after) > jump && (before > 0) == (after > 0);
}

}  // namespace pilesafe::drivers
