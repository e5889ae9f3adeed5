#include "core/sim/removal_oracle.h"

#include <cmath>
#include <numbers>

namespace pilesafe {

std::vector<Removal> RunRemovalOracle(const std::vector<SceneObject>& objects, const std::vector<int>& removals,
                                      const OracleOptions& options) {
  const double turn_threshold = options.turn_threshold_deg * std::numbers::pi / 180.0;
  std::vector<Removal> out;
  for (int removed : removals) {
    PhysicsWorld world(objects, options.physics);
    if (removed >= 0) world.Remove(removed);
    world.Step(options.seconds);
    Removal removal{removed, {}};
    for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
      if (i == removed || objects[i].is_static) continue;
      const Pose after = world.pose(i);
      const double moved = (after.p_WB - objects[i].pose.p_WB).norm();
      const double turned = objects[i].pose.q_WB.angularDistance(after.q_WB);
      if (moved > options.move_threshold || turned > turn_threshold) removal.moved.push_back(i);
    }
    out.push_back(std::move(removal));
  }
  return out;
}

}  // namespace pilesafe
