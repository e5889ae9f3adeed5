#include "services/common/point_cloud.h"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "sensor_msgs/msg/PointField.h"

namespace pilesafe::services {

namespace {
constexpr const char* kFields[] = {"x", "y", "z", "intensity"};
constexpr std::uint32_t kPointStep = 16;
}  // namespace

sensor_msgs::msg::PointCloud2 ToPointCloud2(std::span<const Eigen::Vector3f> points, std::span<const float> intensity,
                                            std::uint32_t width, std::uint32_t height, const std::string& frame_id,
                                            Clock::time_point stamp) {
  sensor_msgs::msg::PointCloud2 cloud;
  cloud.header().stamp(ToTime(stamp));
  cloud.header().frame_id(frame_id);
  cloud.width(width);
  cloud.height(height);
  for (std::uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::msg::PointField field;
    field.name(kFields[i]);
    field.offset(4 * i);
    field.datatype(sensor_msgs::msg::PointField_Constants::FLOAT32);
    field.count(1);
    cloud.fields().push_back(field);
  }
  cloud.is_bigendian(false);
  cloud.point_step(kPointStep);
  cloud.row_step(kPointStep * width);
  cloud.data().resize(points.size() * kPointStep);
  bool dense = true;
  for (size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* at = cloud.data().data() + i * kPointStep;
    std::memcpy(at, points[i].data(), 12);
    std::memcpy(at + 12, &intensity[i], 4);
    dense = dense && points[i].allFinite();
  }
  cloud.is_dense(dense);
  return cloud;
}

std::vector<Eigen::Vector4f> FromPointCloud2(const sensor_msgs::msg::PointCloud2& cloud) {
  const auto& fields = cloud.fields();
  if (fields.size() < 4 || cloud.point_step() < kPointStep || cloud.is_bigendian()) {
    throw InputError(fmt::format("point cloud \"{}\": expected little-endian x, y, z, intensity",
                                 EscapeForLog(cloud.header().frame_id())));
  }
  for (std::uint32_t i = 0; i < 4; ++i) {
    if (fields[i].name() != kFields[i] || fields[i].offset() != 4 * i ||
        fields[i].datatype() != sensor_msgs::msg::PointField_Constants::FLOAT32) {
      throw InputError(fmt::format("point cloud \"{}\": field {} is \"{}\", expected FLOAT32 \"{}\" at offset {}",
                                   EscapeForLog(cloud.header().frame_id()), i, EscapeForLog(fields[i].name()),
                                   kFields[i], 4 * i));
    }
  }
  // Each factor is bounded before any product, so that none can wrap in 64 bits.
  if (cloud.point_step() > kMaxPointStep) {
    throw InputError(fmt::format("point cloud \"{}\": point_step {} is more than {} bytes",
                                 EscapeForLog(cloud.header().frame_id()), cloud.point_step(), kMaxPointStep));
  }
  const std::uint64_t n = static_cast<std::uint64_t>(cloud.width()) * cloud.height();  // < 2^64: two 32-bit factors
  if (n > kMaxCloudPoints) {
    throw InputError(fmt::format("point cloud \"{}\": {} × {} points, more than {}",
                                 EscapeForLog(cloud.header().frame_id()), cloud.width(), cloud.height(),
                                 kMaxCloudPoints));
  }
  if (cloud.data().size() != n * cloud.point_step()) {
    throw InputError(fmt::format("point cloud \"{}\": {} bytes of data for {} × {} points of {} bytes",
                                 EscapeForLog(cloud.header().frame_id()), cloud.data().size(), cloud.width(),
                                 cloud.height(), cloud.point_step()));
  }
  std::vector<Eigen::Vector4f> points(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    std::memcpy(points[i].data(), cloud.data().data() + i * cloud.point_step(), kPointStep);
  }
  return points;
}

}  // namespace pilesafe::services
