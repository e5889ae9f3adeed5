#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "drivers/common/frame_source.h"

namespace pilesafe::drivers {

/// The Kinect's depth camera as commonly calibrated (N. Burrus): 640 × 480, fx 594.21,
/// fy 591.04, cx 339.31, cy 242.74 — for when the device's own are not at hand.
inline PinholeIntrinsics KinectDepthIntrinsics() { return {640, 480, 594.21, 591.04, 339.31, 242.74}; }

/// A registered depth image (millimetres along the optical axis, 0 for no reading,
/// row-major from the top left, as libfreenect's FREENECT_DEPTH_MM gives it) to points in
/// the sensor frame of pilesafe (x forward, y left, z up; metres). Pixels without a reading
/// give NaN points, so the cloud stays organised.
/// @pre depth_mm.size() == width · height.
std::vector<Eigen::Vector3f> DepthToPoints(std::span<const std::uint16_t> depth_mm, const PinholeIntrinsics& k);

/// The pixel (column, row) at which a point of the sensor frame projects, and its depth in
/// millimetres: the inverse of DepthToPoints, for tests and simulated depth images.
Eigen::Vector3d ProjectToDepthPixel(const Eigen::Vector3d& p_S, const PinholeIntrinsics& k);

}  // namespace pilesafe::drivers
