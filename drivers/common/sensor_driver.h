#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "core/geometry/pose.h"
#include "core/scene/scene.h"
#include "core/sim/range_sensor.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"

namespace pilesafe::drivers {

/// A driver's configuration (schema: DriverConfig in idl/proto/config.proto). SI units.
struct DriverConfig {
  services::DdsSettings dds;
  std::string backend = "sim";  ///< "sim" or "device"
  std::string frame_id;         ///< default: the sensor's name
  Pose X_WS;                    ///< mounting: sensor frame (x forward, z up) in the world frame
  double rate_hz = 0.0;         ///< default: the sensor's frame rate
  std::string scene;            ///< sim: the scene file
  std::uint64_t seed = 1;
  double health_period_s = 1.0;
  std::string log_level = "info";
  std::string device;
};

/// Reads a driver config for `sensor`. Relative paths are relative to the config's folder.
/// @throws InputError naming the file and the key that is wrong (unknown keys included).
DriverConfig LoadDriverConfig(const std::string& path, const RangeSensor& sensor);

/// Publishes the sensor's clouds on rt/pilesafe/<name>/points (ROS 2 PointCloud2, organised,
/// x, y, z, intensity, in the sensor frame `frame_id`) at `rate_hz`, its mounting pose on
/// rt/pilesafe/<name>/mounting (latched), and its health (achieved rate, dropped frames) on
/// rt/pilesafe/health. The `sim` backend ray-casts the configured scene (core/sim); the
/// `device` backend is not built yet and is refused at start-up. Destroy it before `node`.
class SensorDriver {
 public:
  /// @throws InputError for a backend or scene that cannot be used.
  SensorDriver(services::DdsNode& node, const DriverConfig& config, RangeSensor sensor,
               std::shared_ptr<spdlog::logger> logger);
  ~SensorDriver();
  SensorDriver(const SensorDriver&) = delete;
  SensorDriver& operator=(const SensorDriver&) = delete;

  std::uint64_t frames() const { return frames_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  void Run(std::stop_token stop);

  DriverConfig config_;
  RangeSensor sensor_;
  std::shared_ptr<spdlog::logger> logger_;
  Scene scene_;
  services::HealthReporter health_;
  services::Writer<sensor_msgs::msg::PointCloud2PubSubType> points_;
  services::Writer<geometry_msgs::msg::PoseStampedPubSubType> mounting_;
  std::atomic<std::uint64_t> frames_{0}, dropped_{0};
  std::jthread thread_;  // last: starts after, and stops before, everything it uses
};

/// The `main` of pilesafe-driver-<sensor>: --config FILE, --help, signals, exit codes as the
/// services (0 stopped by a signal, 1 runtime failure, 2 bad command line or config).
int DriverMain(int argc, char** argv, const std::string& sensor_name);

}  // namespace pilesafe::drivers
