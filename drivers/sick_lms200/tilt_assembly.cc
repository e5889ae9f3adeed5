#include "drivers/sick_lms200/tilt_assembly.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "drivers/common/mixed_measurements.h"

namespace pilesafe::drivers {

int RemoveMixedMeasurements(std::vector<float>* ranges_m, double jump) {
  std::vector<float>& r = *ranges_m;
  std::vector<bool> mixed(r.size(), false);
  for (size_t i = 1; i + 1 < r.size(); ++i) mixed[i] = IsMixedMeasurement(r[i - 1], r[i], r[i + 1], jump);
  int removed = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    if (mixed[i]) {
      r[i] = std::numeric_limits<float>::quiet_NaN();
      ++removed;
    }
  }
  return removed;
}

std::vector<Eigen::Vector3f> AssembleSweep(const std::vector<ScanLine>& lines, const TiltGeometry& geometry) {
  std::vector<Eigen::Vector3f> points;
  if (lines.empty()) return points;
  const size_t n = lines.front().ranges_m.size();
  const Eigen::Vector3f no_return = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (const auto& line : lines) {
    if (line.ranges_m.size() != n) {  // not a line of this sweep's variant: a row of no returns
      points.insert(points.end(), n, no_return);
      continue;
    }
    const Eigen::Matrix3d R = Eigen::AngleAxisd(line.tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (size_t i = 0; i < n; ++i) {
      const float r = line.ranges_m[i];
      if (!std::isfinite(r)) {
        points.push_back(no_return);
        continue;
      }
      // Beam i of n spans the field from the right (−range/2) to the left (+range/2).
      const double azimuth = n == 1 ? 0.0 : -geometry.angle_range / 2 + geometry.angle_range * i / (n - 1);
      const Eigen::Vector3d in_plane(r * std::cos(azimuth), r * std::sin(azimuth), 0.0);
      points.push_back((R * (geometry.offset_S + in_plane)).cast<float>());
    }
  }
  return points;
}

}  // namespace pilesafe::drivers
