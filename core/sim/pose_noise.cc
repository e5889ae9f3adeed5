#include "core/sim/pose_noise.h"

#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace pilesafe {

void ApplyPoseNoise(Scene* scene, double sigma_t, double sigma_r_deg, std::uint64_t seed) {
  if (!(std::isfinite(sigma_t) && sigma_t >= 0) || !(std::isfinite(sigma_r_deg) && sigma_r_deg >= 0)) {
    throw InputError(fmt::format("noise σ {} m and {}° must be finite and non-negative", sigma_t, sigma_r_deg));
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> translation(0.0, sigma_t);
  std::normal_distribution<double> angle(0.0, sigma_r_deg * std::numbers::pi / 180.0);
  const PoseCovariance covariance = DiagonalPoseCovariance(sigma_t, sigma_r_deg * std::numbers::pi / 180.0);
  for (auto& object : scene->objects) {
    if (object.is_static) continue;
    object.pose_covariance = covariance;
    object.pose.p_WB += Eigen::Vector3d(translation(rng), translation(rng), translation(rng));
    const double roll = angle(rng), pitch = angle(rng), yaw = angle(rng);
    const Eigen::Quaterniond error = RollPitchYaw(roll, pitch, yaw);
    object.pose.q_WB = (error * object.pose.q_WB).normalized();
  }
}

void ApplyPoseNoise(SceneFile* file, double sigma_t, double sigma_r_deg, std::uint64_t seed) {
  const std::vector<SceneObject> before = file->TrueObjects();
  ApplyPoseNoise(&file->scene, sigma_t, sigma_r_deg, seed);
  file->truth = before;
  if (file->generator) {
    file->generator->noise_t = sigma_t;
    file->generator->noise_r_deg = sigma_r_deg;
  }
}

}  // namespace pilesafe
