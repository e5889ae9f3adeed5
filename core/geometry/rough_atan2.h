#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pilesafe {

/// atan2(y, x) to within 0.004 rad (a first-order correction of z·π/4), several times
/// cheaper than std::atan2; 0 for (0, 0). Callers must tolerate that error: enough to find
/// the nearest vertex of a regular polygon of up to 256 sides to within one index.
inline double RoughAtan2(double y, double x) {
  constexpr double kPi = std::numbers::pi;
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const double z = std::min(ax, ay) / std::max(ax, ay);
  double angle = z * (kPi / 4 + 0.273 * (1.0 - z));
  if (ay > ax) angle = kPi / 2 - angle;
  if (x < 0.0) angle = kPi - angle;
  return y < 0.0 ? -angle : angle;
}

}  // namespace pilesafe
