#include "core/sim/removal_oracle.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>

#include "core/common/parallel_for.h"

namespace pilesafe {

PhysicsOptions OraclePhysics() {
  PhysicsOptions physics;
  physics.time_step = 1e-3;
  physics.solver_iterations = 50;
  return physics;
}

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
  std::vector<Removal> out(removals.size());
  // Each removal has its own world: split them over every core.
  ParallelFor(
      static_cast<int>(removals.size()),
      [&](unsigned, int k) {
        PhysicsWorld world(objects, options.physics);
        if (removals[k] >= 0) world.Remove(removals[k]);
        world.Step(options.seconds);
        out[k] = {removals[k], MovedObjects(objects, world, removals[k], options)};
      },
      std::thread::hardware_concurrency());
  return out;
}

}  // namespace pilesafe
