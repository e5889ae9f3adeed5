#include "core/sim/simulated_cell.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/physics/physics_world.h"
#include "core/sim/detection.h"
#include "core/sim/pose_noise.h"

namespace pilesafe {

SimulatedCell::SimulatedCell(Scene pile, CellOptions options)
    : scene_(std::move(pile)), options_(options), rng_(options_.seed) {
  scene_.truth.clear();
  scene_.complete = true;
  if (!(options_.miss_rate >= 0.0 && options_.miss_rate < 1.0)) {
    throw InputError(fmt::format("miss rate {} is not in [0, 1)", options_.miss_rate));
  }
}

int SimulatedCell::remaining() const {
  int n = 0;
  for (const auto& o : scene_.objects) n += o.is_static ? 0 : 1;
  return n;
}

Scene SimulatedCell::Detect() {
  Scene detection = scene_;
  if (options_.detect_visible > 0 || options_.miss_rate > 0.0) {
    last_scan_ = SimulateScan(scene_, SensorByName("kinect"), DefaultSensorPose(), rng_());
  }
  if (options_.detect_visible > 0) {
    const int visible = static_cast<int>(VisibleObjects(scene_, *last_scan_).size());
    if (visible > 0) {
      detection = SelectDetection(scene_, *last_scan_, std::min(options_.detect_visible, visible), rng_());
      detection.complete = static_cast<int>(detection.objects.size()) == static_cast<int>(scene_.objects.size());
    }
  }
  ApplyPoseNoise(&detection, options_.noise_t, options_.noise_r_deg, rng_());
  if (options_.miss_rate > 0.0) {
    std::bernoulli_distribution missed(options_.miss_rate);
    std::vector<SceneObject> kept;
    for (auto& o : detection.objects) {
      if (!o.is_static && missed(rng_)) {
        detection.complete = false;
      } else {
        kept.push_back(std::move(o));
      }
    }
    detection.objects = std::move(kept);
  }
  detection.truth = scene_.objects;
  return detection;
}

CellRemoval SimulatedCell::Remove(const std::string& id) {
  const auto index = scene_.FindObject(id);
  if (!index || scene_.objects[*index].is_static) {
    throw InputError(fmt::format("cannot remove \"{}\": not a movable object of the pile", id));
  }
  PhysicsWorld world(scene_.objects, options_.physics.physics);
  world.Remove(*index);
  world.Step(options_.physics.seconds);
  CellRemoval removal;
  removal.removed = id;
  for (int i : MovedObjects(scene_.objects, world, *index, options_.physics))
    removal.moved.push_back(scene_.objects[i].id);
  removal.settled = SettleDamped(world, options_.max_settle_seconds, options_.physics.physics);
  std::vector<SceneObject> left;
  for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
    if (i == *index) continue;
    SceneObject object = scene_.objects[i];
    if (!object.is_static) object.pose = world.pose(i);
    left.push_back(std::move(object));
  }
  scene_.objects = std::move(left);
  return removal;
}

std::optional<std::string> TopmostObject(const Scene& scene) {
  std::optional<std::string> best;
  double best_z = -std::numeric_limits<double>::infinity();
  for (const auto& o : scene.objects) {
    if (!o.is_static && o.pose.p_WB.z() > best_z) {
      best_z = o.pose.p_WB.z();
      best = o.id;
    }
  }
  return best;
}

}  // namespace pilesafe
