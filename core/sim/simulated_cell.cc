#include "core/sim/simulated_cell.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/physics/physics_world.h"
#include "core/sim/detection.h"
#include "core/sim/pose_noise.h"

namespace pilesafe {

Pose FollowingSensorPose(const Scene& pile, const RangeSensor& sensor, int passed) {
  Pose X_WS = DefaultSensorPose();
  std::vector<const SceneObject*> movable;
  for (const auto& o : pile.objects) {
    if (!o.is_static) movable.push_back(&o);
  }
  if (movable.empty()) return X_WS;
  // Nearest the open end (largest x) first; `passed` of them are behind the sensor's target.
  std::stable_sort(movable.begin(), movable.end(),
                   [](const SceneObject* a, const SceneObject* b) { return a->pose.p_WB.x() > b->pose.p_WB.x(); });
  const SceneObject* front = movable[static_cast<size_t>(std::clamp<int>(passed, 0, movable.size() - 1))];
  // In view: the centre within 80 % of the half field of view's tangent, both ways.
  constexpr double kMargin = 0.8;
  const Eigen::Matrix3d R_SW = X_WS.q_WB.toRotationMatrix().transpose();
  const auto in_view = [&](double x) {
    const Eigen::Vector3d p_S = R_SW * (front->pose.p_WB - Eigen::Vector3d(x, X_WS.p_WB.y(), X_WS.p_WB.z()));
    return p_S.x() > 0.0 && std::abs(p_S.y()) <= kMargin * std::tan(sensor.h_fov / 2.0) * p_S.x() &&
           std::abs(p_S.z()) <= kMargin * std::tan(sensor.v_fov / 2.0) * p_S.x();
  };
  constexpr double kStandoff = 1.5, kStep = 0.05;
  double x = std::min(X_WS.p_WB.x(), front->pose.p_WB.x() + kStandoff);
  while (x < X_WS.p_WB.x() && !in_view(x)) x = std::min(X_WS.p_WB.x(), x + kStep);
  X_WS.p_WB.x() = x;
  return X_WS;
}

SimulatedCell::SimulatedCell(Scene pile, CellOptions options)
    : scene_(std::move(pile)), options_(options), rng_(options_.seed) {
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

const std::string& SimulatedCell::ObjectTaken(const std::string& detected_id) const {
  const auto alias = also_on_.find(detected_id);
  return alias == also_on_.end() ? detected_id : alias->second;
}

bool SimulatedCell::Has(const std::string& detected_id) const {
  const auto index = scene_.FindObject(ObjectTaken(detected_id));
  return index && !scene_.objects[*index].is_static;
}

SceneFile SimulatedCell::Detect() {
  if (options_.detector) {
    const RangeSensor kinect = SensorByName("kinect");
    // A following sensor that finds nothing in front of the nearest object (one the detector
    // cannot make out, or one out of reach on the ground) advances past it to the next.
    std::vector<CloudDetection> detected;
    const int targets = options_.sensor_follows_pile ? std::max(remaining(), 1) : 1;
    for (int passed = 0; passed < targets && detected.empty(); ++passed) {
      last_sensor_pose_ =
          options_.sensor_follows_pile ? FollowingSensorPose(scene_, kinect, passed) : DefaultSensorPose();
      last_scan_ = SimulateScan(scene_, kinect, last_sensor_pose_, rng_());
      detected = options_.detector(*last_scan_, last_sensor_pose_);
    }
    // Name each detection after the true object most of its points lie on, most points first.
    std::vector<std::tuple<int, size_t, size_t>> pairs;  // (−points, detection, object)
    for (size_t d = 0; d < detected.size(); ++d) {
      std::vector<int> on(scene_.objects.size(), 0);
      for (const int ray : detected[d].rays) {
        const int o = ray >= 0 && ray < static_cast<int>(last_scan_->object.size())
                          ? last_scan_->object[static_cast<size_t>(ray)]
                          : -1;
        if (o >= 0 && !scene_.objects[static_cast<size_t>(o)].is_static) ++on[static_cast<size_t>(o)];
      }
      for (size_t t = 0; t < on.size(); ++t) {
        if (2 * on[t] >= static_cast<int>(detected[d].rays.size()) && on[t] > 0) pairs.emplace_back(-on[t], d, t);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> named(detected.size(), 0), taken(scene_.objects.size(), 0);
    for (const auto& [points, d, t] : pairs) {
      if (named[d] || taken[t]) continue;
      named[d] = taken[t] = 1;
      detected[d].object.id = scene_.objects[t].id;
    }
    also_on_.clear();
    for (const auto& [points, d, t] : pairs) {
      if (!named[d]) also_on_.emplace(detected[d].object.id, scene_.objects[t].id);
    }
    SceneFile detection{.scene = scene_, .truth = scene_.objects};
    detection.scene.objects.clear();
    for (const auto& o : scene_.objects) {
      if (o.is_static) detection.scene.objects.push_back(o);
    }
    for (auto& d : detected) {
      d.object.is_static = false;
      detection.scene.objects.push_back(std::move(d.object));
    }
    detection.scene.complete = false;
    return detection;
  }
  SceneFile detection{.scene = scene_};
  if (options_.detect_visible > 0 || options_.miss_rate > 0.0) {
    last_scan_ = SimulateScan(scene_, SensorByName("kinect"), DefaultSensorPose(), rng_());
    last_sensor_pose_ = DefaultSensorPose();
  }
  if (options_.detect_visible > 0) {
    const int visible = static_cast<int>(VisibleObjects(scene_, *last_scan_).size());
    if (visible > 0) {
      detection = SelectDetection(detection, *last_scan_, std::min(options_.detect_visible, visible), rng_());
      detection.scene.complete = detection.scene.objects.size() == scene_.objects.size();
    }
  }
  ApplyPoseNoise(&detection, options_.noise_t, options_.noise_r_deg, rng_());
  if (options_.miss_rate > 0.0) {
    std::bernoulli_distribution missed(options_.miss_rate);
    std::vector<SceneObject> kept;
    for (auto& o : detection.scene.objects) {
      if (!o.is_static && missed(rng_)) {
        detection.scene.complete = false;
      } else {
        kept.push_back(std::move(o));
      }
    }
    detection.scene.objects = std::move(kept);
  }
  detection.truth = scene_.objects;
  return detection;
}

CellRemoval SimulatedCell::Remove(const std::string& detected_id) {
  const std::string id = ObjectTaken(detected_id);
  const auto index = scene_.FindObject(id);
  if (!index || scene_.objects[*index].is_static) {
    throw InputError(fmt::format("cannot remove \"{}\": not a movable object of the pile", id));
  }
  CellRemoval removal;
  removal.removed = id;
  if (options_.second_judge) {
    OracleOptions mujoco = options_.physics;
    mujoco.engine = PhysicsEngine::kMujoco;
    const auto runs = RunRemovalOracle(scene_.objects, {-1, *index}, mujoco);
    const std::vector<int>& unstable = runs[0].moved;
    removal.mujoco_moved.emplace();
    for (int i : runs[1].moved) {
      if (std::find(unstable.begin(), unstable.end(), i) == unstable.end()) {
        removal.mujoco_moved->push_back(scene_.objects[i].id);
      }
    }
  }
  PhysicsWorld world(scene_.objects, options_.physics.physics);
  world.Remove(*index);
  world.Step(options_.physics.seconds);
  const std::vector<int> moved = MovedObjects(scene_.objects, world, *index, options_.physics);
  for (int i : moved) removal.moved.push_back(scene_.objects[i].id);
  removal.settled = SettleDamped(world, options_.max_settle_seconds, options_.physics.physics);
  // Below everything static (the ground's underside) is out of the cell. An object this
  // removal moved whose centre no longer lies above the container's floor (class "floor") has
  // left the container: rolled out of its open end, it is no longer in the pile either.
  double lowest = std::numeric_limits<double>::infinity();
  std::optional<Eigen::AlignedBox2d> floor_xy;
  for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
    if (!scene_.objects[i].is_static) continue;
    const Eigen::AlignedBox3d box = world.bounding_box(i);
    lowest = std::min(lowest, box.min().z());
    if (ObjectClass(scene_.objects[i]) == "floor") floor_xy.emplace(box.min().head<2>(), box.max().head<2>());
  }
  const auto above_floor = [&](const Eigen::Vector3d& p_W) { return floor_xy->contains(p_W.head<2>()); };
  std::vector<SceneObject> left;
  for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
    if (i == *index) continue;
    SceneObject object = scene_.objects[i];
    if (!object.is_static) {
      object.pose = world.pose(i);
      const bool left_container = floor_xy && std::find(moved.begin(), moved.end(), i) != moved.end() &&
                                  above_floor(scene_.objects[i].pose.p_WB) && !above_floor(object.pose.p_WB);
      if (world.bounding_box(i).max().z() < lowest || left_container) {
        removal.fell_out.push_back(object.id);
        continue;
      }
    }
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
