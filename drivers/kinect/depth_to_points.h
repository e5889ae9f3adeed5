#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace pilesafe::drivers {

/// Pinhole intrinsics of a depth camera, pixels. The defaults are the Kinect's depth camera
/// as commonly calibrated (N. Burrus): fx 594.21, fy 591.04, cx 339.31, cy 242.74, 640 × 480.
struct DepthIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 594.21;
  double fy = 591.04;
  double cx = 339.31;
  double cy = 242.74;
};

/// A registered depth image (millimetres along the optical axis, 0 for no reading,
/// row-major from the top left, as libfreenect's FREENECT_DEPTH_MM gives it) to points in
/// the sensor frame of pilesafe (x forward, y left, z up; metres). Pixels without a reading
/// give NaN points, so the cloud stays organised.
/// @pre depth_mm.size() == width · height.
std::vector<Eigen::Vector3f> DepthToPoints(std::span<const std::uint16_t> depth_mm, const DepthIntrinsics& k);

/// The pixel (column, row) at which a point of the sensor frame projects, and its depth in
/// millimetres: the inverse of DepthToPoints, for tests and simulated depth images.
Eigen::Vector3d ProjectToDepthPixel(const Eigen::Vector3d& p_S, const DepthIntrinsics& k);

}  // namespace pilesafe::drivers
