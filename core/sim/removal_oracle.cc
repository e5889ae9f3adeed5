#include "core/sim/removal_oracle.h"

#include <cmath>
#include <numbers>

namespace pilesafe {

std::vector<int> MovedObjects(const std::vector<SceneObject>& before, const PhysicsWorld& world, int skip,
                              const OracleOptions& options) {
  const double turn_threshold = options.turn_threshold_deg * std::numbers::pi / 180.0;
  std::vector<int> moved;
  for (int i = 0; i < static_cast<int>(before.size()); ++i) {
    if (i == skip || before[i].is_static) continue;
    const Pose after = world.pose(i);
    if ((after.p_WB - before[i].pose.p_WB).norm() > options.move_threshold ||
        before[i].pose.q_WB.angularDistance(after.q_WB) > turn_threshold) {
      moved.push_back(i);
    }
  }
  return moved;
}

std::vector<Removal> RunRemovalOracle(const std::vector<SceneObject>& objects, const std::vector<int>& removals,
                                      const OracleOptions& options) {
  std::vector<Removal> out;
  for (int removed : removals) {
    PhysicsWorld world(objects, options.physics);
    if (removed >= 0) world.Remove(removed);
    world.Step(options.seconds);
    out.push_back({removed, MovedObjects(objects, world, removed, options)});
  }
  return out;
}

}  // namespace pilesafe
