#include "core/scene/container.h"

#include <cmath>

namespace pilesafe {

std::vector<SceneObject> Container::Walls() {
  const double L = kLength, W = kWidth, H = kHeight, t = kWall;
  const auto wall = [](const char* id, const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
    SceneObject o;
    o.id = id;
    o.is_static = true;
    o.shape = Box{size};
    o.pose.p_WB = centre;
    o.surface = "metal";
    return o;
  };
  SceneObject floor = wall("floor", {L + t, W + 2 * t, t}, {-(L + t) / 2, 0, -t / 2});
  floor.object_class = "floor";
  return {
      floor,
      wall("ceiling", {L + t, W + 2 * t, t}, {-(L + t) / 2, 0, H + t / 2}),
      wall("left", {L + t, t, H}, {-(L + t) / 2, W / 2 + t / 2, H / 2}),
      wall("right", {L + t, t, H}, {-(L + t) / 2, -W / 2 - t / 2, H / 2}),
      wall("back", {t, W, H}, {-L - t / 2, 0, H / 2}),
      wall("ground", {4.0, 6.0, t}, {2.0, 0, -t / 2}),
  };
}

bool Container::Contains(const Eigen::Vector3d& p, double slack) {
  return p.x() >= -kLength - slack && p.x() <= slack && std::abs(p.y()) <= kWidth / 2 + slack && p.z() >= -slack &&
         p.z() <= kHeight + slack;
}

double FloorHeight(const Scene& scene) {
  for (const auto& o : scene.objects) {
    if (o.is_static && ObjectClass(o) == "floor") return BuildPolyhedra({o}, "floor").front().bounding_box().max().z();
  }
  return 0.0;
}

}  // namespace pilesafe
