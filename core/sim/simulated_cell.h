#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_file.h"
#include "core/sim/range_sensor.h"
#include "core/sim/removal_oracle.h"

namespace pilesafe {

/// One object a detector found in a scan, and the rays of the scan it explains.
struct CloudDetection {
  SceneObject object;
  std::vector<int> rays;  ///< indices into the scan's points
};

/// How the simulated cell sees and handles its pile.
struct CellOptions {
  double noise_t = 0.0;      ///< σ of the detector's position error, metres (thesis: 0.05)
  double noise_r_deg = 0.0;  ///< σ of its roll-pitch-yaw error, degrees (thesis: 5)
  double miss_rate = 0.0;    ///< probability that a movable object is missed by a detection
  /// > 0: each detection is what the thesis simulated (§5.5): a Kinect scan from the default
  /// mounting, and this many objects drawn from its visible layer (all of them when fewer are
  /// visible; the whole pile when none is).
  int detect_visible = 0;
  /// When set, detections come from clouds: a Kinect scan of the pile from the default
  /// mounting is handed to this detector (scan, sensor pose X_WS), whose movable objects make
  /// the detection (complete false). The arm takes the object whose surface it reaches at a
  /// detection: each detected object is named after the true object that at least half of
  /// its points lie on (one each, most points first). A second detection of an object keeps
  /// its id, and taking it takes that object (Has() and Remove() resolve it). One whose points
  /// lie on no object by half keeps its id and is a miss (Has() is false).
  std::function<std::vector<CloudDetection>(const RangeScan& scan, const Pose& X_WS)> detector;
  /// Clouds from a sensor that advances with the unloading (a robot that drives into the
  /// container): FollowingSensorPose. False: the default mounting always.
  bool sensor_follows_pile = true;
  /// Physics after each removal: how long, and what counts as moving (as the oracle).
  OracleOptions physics;
  /// Also judge each removal in MuJoCo, from the same state (CellRemoval::mujoco_moved). The
  /// pile goes on as Bullet leaves it.
  bool second_judge = false;
  double max_settle_seconds = 20.0;  ///< after the removal's `physics.seconds`; damped after half
  std::uint64_t seed = 1;            ///< detections' noise and misses
};

/// What one removal did.
struct CellRemoval {
  std::string removed;
  std::vector<std::string> moved;  ///< objects that moved or turned past the thresholds
  bool settled = true;             ///< the pile came to rest again within the bound
  /// Moved objects that left the pile: fell off the ground, out of the cell, or left the
  /// container (centre no longer above the scene's "floor"; an object rolling out of its open
  /// end). They are no longer in the pile.
  std::vector<std::string> fell_out;
  /// With CellOptions::second_judge: what MuJoCo moves on the same removal, less what it
  /// moves with nothing removed.
  std::optional<std::vector<std::string>> mujoco_moved;
};

/// A pile in the container that an arm unloads one object at a time: detections of the
/// pile as it stands, and physics (Bullet) for what each removal disturbs. The stand-in for
/// the cell's sensors and arm, offline (`pilesafe unload`) and over DDS (`pilesafe cell`).
class SimulatedCell {
 public:
  /// @pre `pile` rests (a generated pile).
  SimulatedCell(Scene pile, CellOptions options);

  /// The pile as it stands, true poses, complete.
  const Scene& scene() const { return scene_; }
  /// Movable objects left.
  int remaining() const;
  /// Whether `id` is a movable object of the pile, or a second detection of one in the last
  /// detection from clouds (CellOptions::detector).
  bool Has(const std::string& id) const;

  /// A detection of the pile: true poses with the configured noise, each movable object
  /// missed with the miss rate or drawn from the visible layer (`complete` false when any is
  /// left out), the true pile in `truth`.
  SceneFile Detect();
  /// The Kinect scan (default mounting) of the last detection when detections can be
  /// incomplete (detect_visible > 0, miss_rate > 0 or a detector), or nullptr.
  const RangeScan* last_scan() const { return last_scan_ ? &*last_scan_ : nullptr; }
  /// The sensor pose X_WS of last_scan().
  const Pose& last_sensor_pose() const { return last_sensor_pose_; }

  /// Lifts object `id` out (the object a second detection lies on, as Has()), simulates,
  /// lists what moved, lets the pile settle. CellRemoval::removed is the object's id.
  /// @throws InputError when `id` is not a movable object of the pile.
  CellRemoval Remove(const std::string& id);

 private:
  /// The id of the object that taking `detected_id` takes (also_on_ resolved).
  const std::string& ObjectTaken(const std::string& detected_id) const;
  Scene scene_;
  CellOptions options_;
  std::mt19937_64 rng_;
  std::optional<RangeScan> last_scan_;
  /// The last detection's second detections of an object: their id → the object's.
  std::map<std::string, std::string> also_on_;
  Pose last_sensor_pose_ = DefaultSensorPose();
};

/// Where a sensor that advances with the unloading (a robot that drives into the container)
/// scans `pile` from: the default mounting moved in along x to 1.5 m in front of the nearest
/// movable object's centre, then back until that centre lies well inside the sensor's field of
/// view (within 80 % of its half-angles' tangents), never further back than the default
/// mounting. Without the step back, an object on the floor 1.5 m ahead lies below a Kinect's
/// view from 1.6 m, and one beside a side wall outside it. The default mounting when the pile
/// has no movable object. `passed` > 0: the sensor has advanced past that many of the nearest
/// objects (a scan in front of them found nothing to take) and follows the next one.
Pose FollowingSensorPose(const Scene& pile, const RangeSensor& sensor, int passed = 0);

/// The movable object with the highest centroid (the "topmost" baseline policy), or
/// std::nullopt when none is left.
std::optional<std::string> TopmostObject(const Scene& scene);

}  // namespace pilesafe
