#pragma once

#include <cstdint>

#include "core/scene/scene_file.h"

namespace pilesafe {

/// Simulates a detector's pose error (thesis §4.3): each movable object of `scene` gets
/// Gaussian noise N(0, σ_t²) on every translation component (metres) and N(0, σ_r²) on every
/// roll-pitch-yaw angle about the fixed world x, y, z axes (σ_r given in degrees), composed
/// before its true orientation. Static objects keep their poses. Each noised object's
/// pose_covariance holds σ_t² and σ_r² (radians²) on its diagonal.
/// @throws InputError for negative or non-finite σ.
void ApplyPoseNoise(Scene* scene, double sigma_t, double sigma_r_deg, std::uint64_t seed);

/// The same on a file's scene, whose true objects are kept in `truth` (the ones it already
/// has, or the scene's objects before the noise); σ_t and σ_r are recorded in `generator`
/// when the file has one.
void ApplyPoseNoise(SceneFile* file, double sigma_t, double sigma_r_deg, std::uint64_t seed);

}  // namespace pilesafe
