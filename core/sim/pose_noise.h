#pragma once

#include <cstdint>

#include "core/scene/scene.h"

namespace pilesafe {

/// Simulates a detector's pose error (thesis §4.3): the scene's objects become `truth`,
/// and each movable object gets Gaussian noise N(0, σ_t²) on every translation component
/// (metres) and N(0, σ_r²) on every roll-pitch-yaw angle about the fixed world x, y, z axes
/// (σ_r given in degrees), composed before its true orientation. Static objects keep their
/// poses. Each noised object's pose_covariance holds σ_t² and σ_r² (radians²) on its diagonal.
/// Records σ_t and σ_r in `generator` when the scene has one.
/// @throws InputError for negative or non-finite σ.
void ApplyPoseNoise(Scene* scene, double sigma_t, double sigma_r_deg, std::uint64_t seed);

}  // namespace pilesafe
