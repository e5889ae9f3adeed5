#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/scene/scene.h"

/// Physically consistent refinement (docs/design.md, "Refinement"): a detection's poses are
/// off by its errors, which open gaps under resting objects and tilt them off their supports.
/// A short damped settle of the detected objects under gravity closes those gaps, each object
/// held within a few standard deviations of its detected pose.
namespace pilesafe {

/// How far an object may move from its detected pose: bound_sigma standard deviations of its
/// covariance on each world axis, in translation (metres) and rotation (radians, about the
/// world axes through the object's origin). All zeros: the pose is exact.
struct PoseBound {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
  bool exact() const { return translation.isZero(0.0) && rotation.isZero(0.0); }
};

/// The bound of a covariance: bound_sigma·√Σᵢᵢ per axis.
PoseBound BoundOf(const PoseCovariance& covariance, double bound_sigma);

/// How `pose` departs from `anchor`: the translation (metres, world frame) and the rotation
/// vector of q·q_anchor⁻¹ (radians, world frame).
struct PoseOffset {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
};
PoseOffset OffsetOf(const Pose& pose, const Pose& anchor);

/// Whether `offset` lies within `bound` (each axis), to `slack` metres and radians.
bool WithinBound(const PoseOffset& offset, const PoseBound& bound, double slack = 1e-9);

/// `pose` moved back onto `bound` around `anchor`, axis by axis, where it lies outside.
Pose ClampToBound(const Pose& pose, const Pose& anchor, const PoseBound& bound);

/// A pose drawn from N(pose, covariance) (rotations about the world axes), clamped to `bound`.
Pose SamplePose(const Pose& pose, const PoseCovariance& covariance, const PoseBound& bound, std::mt19937_64& rng);

struct SettleOptions {
  /// Standard deviations an object may move from its detected pose, per axis.
  double bound_sigma = 3.0;
  double max_seconds = 1.5;        ///< simulated time before giving up on rest
  double time_step = 1.0 / 240.0;  ///< seconds
  /// At rest: every free body slower than these for quiet_seconds.
  double max_linear = 0.01;   ///< m/s
  double max_angular = 0.05;  ///< rad/s
  double quiet_seconds = 0.1;
  /// Bullet's damping of every body during the settle (a rest it comes to is a valid rest
  /// whatever the damping; heavy damping keeps a pile that noise loosened from rocking).
  double damping = 0.5;
};

/// The settle of each pose sample (CsoSettings): a draw starts close to rest, so a coarser
/// step and a shorter limit do (measured in docs/evaluation/noise.md).
inline SettleOptions SampleSettleOptions() {
  SettleOptions options;
  options.max_seconds = 0.4;
  return options;
}

struct SettleResult {
  std::vector<Pose> poses;  ///< one per object; static and exact ones unchanged
  bool settled = false;     ///< every free body came to rest within max_seconds
  /// The free bodies held at their bound when the settle ended (their rest needs a pose the
  /// bound does not allow: they would have fallen or rolled further).
  std::vector<int> held_at_bound;
  double simulated_s = 0.0;
};

/// Settles `objects` from their poses under gravity (0, 0, −9.81) in Bullet: static objects
/// and objects with exact poses (zero covariance) stay where they are; every other object
/// moves freely within bound_sigma σ of `anchors` (its detected pose, one per object); one that
/// leaves that bound is put back onto it at rest, free to move back inside. Bullet
/// also pushes penetrating objects apart, so the settle resolves penetrations, gaps and tilts
/// together.
/// @throws InputError when an object's shape cannot be built.
SettleResult SettleWithinBounds(const std::vector<SceneObject>& objects, const std::vector<Pose>& anchors,
                                const SettleOptions& options);

}  // namespace pilesafe
