#pragma once

#include <vector>

#include "core/scene/scene.h"

namespace pilesafe {

/// The 20-foot ISO container of the thesis' simulations, in the world frame: the floor's
/// top at z = 0, inner x from −kLength (back wall) to 0 (the open front, facing +x), inner
/// y from −kWidth/2 to kWidth/2. Metres.
struct Container {
  static constexpr double kLength = 5.898;
  static constexpr double kWidth = 2.352;
  static constexpr double kHeight = 2.393;
  static constexpr double kWall = 0.1;

  /// Static objects "floor" (of class "floor"), "ceiling", "left", "right", "back", and
  /// "ground" (in front of the opening, level with the floor).
  static std::vector<SceneObject> Walls();

  /// Whether a point lies inside the container, with `slack` metres to spare.
  static bool Contains(const Eigen::Vector3d& p_W, double slack = 0.0);
};

/// The top of the static object whose class is "floor" (ObjectClass; Container::Walls() gives
/// its floor that class), or 0 when the scene has none (metres, world z).
double FloorHeight(const Scene& scene);

}  // namespace pilesafe
