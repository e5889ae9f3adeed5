#include "core/physics/settle.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/physics/physics_world.h"

namespace pilesafe {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Matrix6d ToMatrix(const PoseCovariance& covariance) {
  return Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(covariance.data());
}

Eigen::Quaterniond FromRotationVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle));
}

Pose Apply(const Pose& anchor, const PoseOffset& offset) {
  Pose pose;
  pose.p_WB = anchor.p_WB + offset.translation;
  pose.q_WB = (FromRotationVector(offset.rotation) * anchor.q_WB).normalized();
  return pose;
}

}  // namespace

PoseBound BoundOf(const PoseCovariance& covariance, double bound_sigma) {
  PoseBound bound;
  for (int i = 0; i < 3; ++i) {
    bound.translation[i] = bound_sigma * std::sqrt(std::max(covariance[7 * i], 0.0));
    bound.rotation[i] = bound_sigma * std::sqrt(std::max(covariance[7 * (i + 3)], 0.0));
  }
  return bound;
}

PoseOffset OffsetOf(const Pose& pose, const Pose& anchor) {
  PoseOffset offset;
  offset.translation = pose.p_WB - anchor.p_WB;
  Eigen::AngleAxisd error((pose.q_WB * anchor.q_WB.inverse()).normalized());
  if (error.angle() > M_PI) error.angle() -= 2.0 * M_PI;
  offset.rotation = error.angle() * error.axis();
  return offset;
}

bool WithinBound(const PoseOffset& offset, const PoseBound& bound, double slack) {
  return (offset.translation.cwiseAbs().array() <= bound.translation.array() + slack).all() &&
         (offset.rotation.cwiseAbs().array() <= bound.rotation.array() + slack).all();
}

Pose ClampToBound(const Pose& pose, const Pose& anchor, const PoseBound& bound) {
  PoseOffset offset = OffsetOf(pose, anchor);
  offset.translation = offset.translation.cwiseMax(-bound.translation).cwiseMin(bound.translation);
  offset.rotation = offset.rotation.cwiseMax(-bound.rotation).cwiseMin(bound.rotation);
  return Apply(anchor, offset);
}

Pose SamplePose(const Pose& pose, const PoseCovariance& covariance, const PoseBound& bound, std::mt19937_64& rng) {
  // Σ = V Λ Vᵀ, and x = V Λ^½ z with z ~ N(0, I): a covariance that is only semi-definite
  // (an axis known exactly) has zero eigenvalues, where a Cholesky factor does not exist.
  const Eigen::SelfAdjointEigenSolver<Matrix6d> solver(ToMatrix(covariance));
  std::normal_distribution<double> normal;
  Vector6d z;
  for (int i = 0; i < 6; ++i) z[i] = normal(rng);
  const Vector6d x = solver.eigenvectors() * (solver.eigenvalues().cwiseMax(0.0).cwiseSqrt().cwiseProduct(z));
  return ClampToBound(Apply(pose, {x.head<3>(), x.tail<3>()}), pose, bound);
}

SettleResult SettleWithinBounds(const std::vector<SceneObject>& objects, const std::vector<Pose>& anchors,
                                const SettleOptions& options) {
  SettleResult result;
  std::vector<SceneObject> bodies = objects;
  std::vector<PoseBound> bounds;
  std::vector<int> free;
  for (size_t i = 0; i < bodies.size(); ++i) {
    bounds.push_back(BoundOf(bodies[i].pose_covariance, options.bound_sigma));
    if (bodies[i].is_static || bounds.back().exact()) {
      bodies[i].is_static = true;  // held where it is
    } else {
      free.push_back(static_cast<int>(i));
    }
    result.poses.push_back(bodies[i].pose);
  }
  if (free.empty()) {
    result.settled = true;
    return result;
  }
  PhysicsOptions physics;
  physics.linear_damping = options.damping;
  physics.angular_damping = options.damping;
  physics.time_step = options.time_step;
  PhysicsWorld world(bodies, physics);
  const int quiet_steps_needed = std::max(1, static_cast<int>(std::lround(options.quiet_seconds / physics.time_step)));
  // A body that leaves its bound is put back onto it at rest, and stays free: the bound is a
  // wall, not a clamp, so a body that later finds a support within it still comes to rest
  // there (holding it where it reached the bound left it hanging in the air).
  std::vector<bool> at_bound(bodies.size(), false);
  int quiet = 0;
  for (; result.simulated_s < options.max_seconds && quiet < quiet_steps_needed;
       result.simulated_s += physics.time_step) {
    world.Step(physics.time_step);
    bool calm = true;
    for (int i : free) {
      const Pose pose = world.pose(i);
      at_bound[i] = !WithinBound(OffsetOf(pose, anchors[i]), bounds[i]);
      if (at_bound[i]) {
        world.Place(i, ClampToBound(pose, anchors[i], bounds[i]));
        continue;  // at rest on its bound
      }
      const bool still = world.linear_speed(i) < options.max_linear && world.angular_speed(i) < options.max_angular;
      calm = calm && still;
    }
    quiet = calm ? quiet + 1 : 0;
  }
  result.settled = quiet >= quiet_steps_needed;
  for (int i : free) {
    result.poses[i] = world.pose(i);
    if (at_bound[i]) result.held_at_bound.push_back(i);
  }
  return result;
}

}  // namespace pilesafe
