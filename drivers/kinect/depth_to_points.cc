#include "drivers/kinect/depth_to_points.h"

#include <limits>

namespace pilesafe::drivers {

std::vector<Eigen::Vector3f> DepthToPoints(std::span<const std::uint16_t> depth_mm, const PinholeIntrinsics& k) {
  std::vector<Eigen::Vector3f> points(depth_mm.size(),
                                      Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      if (depth_mm[i] == 0) continue;
      const double z = depth_mm[i] * 1e-3;  // optical frame: z forward, x right, y down
      const double x = (u - k.cx) * z / k.fx;
      const double y = (v - k.cy) * z / k.fy;
      points[i] = Eigen::Vector3f(static_cast<float>(z), static_cast<float>(-x), static_cast<float>(-y));
    }
  }
  return points;
}

Eigen::Vector3d ProjectToDepthPixel(const Eigen::Vector3d& p_S, const PinholeIntrinsics& k) {
  const double z = p_S.x(), x = -p_S.y(), y = -p_S.z();
  return {k.fx * x / z + k.cx, k.fy * y / z + k.cy, z * 1e3};
}

}  // namespace pilesafe::drivers
