#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sensor_msgs/msg/PointCloud2.h"
#include "services/common/convert.h"

namespace pilesafe::services {

/// A ROS 2 PointCloud2 with fields x, y, z, intensity (FLOAT32, offsets 0, 4, 8, 12,
/// point_step 16, little-endian), organised width × height when height > 1. Points are
/// metres in `frame_id`; a NaN point marks no return (is_dense false then).
/// @pre points.size() == intensity.size() == width * height.
sensor_msgs::msg::PointCloud2 ToPointCloud2(std::span<const Eigen::Vector3f> points, std::span<const float> intensity,
                                            std::uint32_t width, std::uint32_t height, const std::string& frame_id,
                                            Clock::time_point stamp);

/// Limits on a cloud from the wire: 16 million points (a Kinect frame has 0.3 million, an
/// LMS-200 sweep of 850 lines 0.31 million) and 4 KiB per point.
inline constexpr std::uint64_t kMaxCloudPoints = 16'000'000;
inline constexpr std::uint32_t kMaxPointStep = 4096;

/// The x, y, z, intensity of each point of a cloud made as above.
/// @throws InputError when the cloud lacks those fields as FLOAT32, is beyond the limits
/// above (checked before any size is multiplied), or its sizes disagree.
std::vector<Eigen::Vector4f> FromPointCloud2(const sensor_msgs::msg::PointCloud2& cloud);

}  // namespace pilesafe::services
