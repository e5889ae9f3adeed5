#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "core/geometry/pose.h"
#include "core/sensor/sensor_model.h"
#include "drivers/common/frame_source.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"

namespace pilesafe::drivers {

/// Intrinsics (pixels; unset: the device's own, else the sensor's nominal field of view) and
/// the time-of-flight filters of a depth camera.
struct CameraOptions {
  std::optional<double> fx, fy, cx, cy;
  double amplitude_min = 0.0;    ///< time of flight: weaker returns are dropped
  double confidence_min = 0.0;   ///< SR-4000: confidence 0..1 below this is dropped
  double edge_jump_m = 0.05;     ///< mixed-pixel rejection at depth edges, metres; 0 = off
  std::string library;           ///< time of flight: the vendor SDK; empty = its usual name
  double modulation_mhz = 30.0;  ///< SR-4000: sets the distance full scale c / 2f
};

/// The actuated LMS-200 (the laser's port is DriverConfig::device).
struct Lms200Config {
  int baud = 38400;
  int angle_deg = 180;
  int resolution_cdeg = 50;
  std::string tilt_port;  ///< the tilt actuator's angle stream (drivers/sick_lms200/tilt_stream.h)
  int tilt_baud = 115200;
  Eigen::Vector3d scan_offset_S = Eigen::Vector3d::Zero();  ///< scan plane origin from the tilt axis, metres
  double mixed_jump_m = 0.05;                               ///< 0 = off
  double answer_timeout_s = 1.0;
};

/// A driver's configuration (schema: DriverConfig in idl/proto/config.proto). SI units.
struct DriverConfig {
  services::DdsSettings dds;
  std::string backend = "sim";  ///< "sim" or "device"
  std::string frame_id;         ///< default: the sensor's name
  Pose X_WS;                    ///< mounting: sensor frame (x forward, z up) in the world frame
  double rate_hz = 0.0;         ///< sim: frames per second; device: the rate health expects
  std::string scene;            ///< sim: the scene file
  bool cell = false;            ///< sim: look at the live simulated cell's true scene instead
  std::uint64_t seed = 1;
  double health_period_s = 1.0;
  std::string log_level = "info";
  std::string device;  ///< device: USB index, serial port or serial number
  CameraOptions camera;
  Lms200Config lms200;
  double retry_max_s = 10.0;  ///< device: longest wait between reconnection attempts
};

/// `nominal` with the focal lengths and principal point the config gives.
PinholeIntrinsics ConfiguredIntrinsics(PinholeIntrinsics nominal, const CameraOptions& camera);

/// `device` as a non-negative number (a USB index, a serial number), `fallback` when empty.
/// @throws InputError saying it is not `what`.
std::uint32_t DeviceNumber(const std::string& device, std::uint32_t fallback, const std::string& what);

/// Reads a driver config for `sensor`. Relative paths are relative to the config's folder.
/// @throws InputError naming the file and the key that is wrong (unknown keys included).
DriverConfig LoadDriverConfig(const std::string& path, const RangeSensor& sensor);

/// Opens a sensor's device backend. @throws DeviceError when the device is absent or refuses,
/// InputError when the config cannot work with it.
using DeviceOpener = std::function<std::unique_ptr<FrameSource>(const DriverConfig&, const RangeSensor&)>;
/// Opens the simulated backend (drivers/common/sim_source.h, OpenSimSource).
using SimOpener =
    std::function<std::unique_ptr<FrameSource>(services::DdsNode&, const DriverConfig&, const RangeSensor&)>;

/// Publishes the sensor's clouds on rt/pilesafe/<name>/points (ROS 2 PointCloud2, organised,
/// x, y, z, intensity, in the sensor frame `frame_id`), its mounting pose on
/// rt/pilesafe/<name>/mounting (latched), and its health (achieved rate, dropped frames,
/// device state) on rt/pilesafe/health as driver/<name>. The `sim` backend is `open_sim`
/// (OpenSimSource), the `device` backend `open_device`, whose frames are taken as they come. A device that fails while
/// running is reported DEGRADED in health and reopened after 0.5 s, 1 s, 2 s, … up to `retry_max_s`. Destroy it before
/// `node`.
class SensorDriver {
 public:
  /// @throws InputError for a backend or scene that cannot be used (the sim backend without
  /// `open_sim` included); DeviceError when the device cannot be opened at start-up (fail fast:
  /// nothing is retried then).
  SensorDriver(services::DdsNode& node, const DriverConfig& config, RangeSensor sensor, const DeviceOpener& open_device,
               std::shared_ptr<spdlog::logger> logger, const SimOpener& open_sim = nullptr);
  ~SensorDriver();
  SensorDriver(const SensorDriver&) = delete;
  SensorDriver& operator=(const SensorDriver&) = delete;

  std::uint64_t frames() const { return frames_; }
  std::uint64_t reconnections() const { return reconnections_; }

 private:
  void Run(std::stop_token stop);
  void Publish(const Frame& frame);
  /// Drops the source after `why`, and reopens it with back-off until it opens or `stop`.
  void Reconnect(std::stop_token stop, const std::string& why);
  double AchievedRate() const;
  std::string Detail(const std::string& device_state) const;

  DriverConfig config_;
  RangeSensor sensor_;
  std::function<std::unique_ptr<FrameSource>()> open_;
  std::shared_ptr<spdlog::logger> logger_;
  services::HealthReporter health_;
  services::Writer<sensor_msgs::msg::PointCloud2PubSubType> points_;
  services::Writer<geometry_msgs::msg::PoseStampedPubSubType> mounting_;
  std::unique_ptr<FrameSource> source_;
  std::uint64_t dropped_by_lost_sources_ = 0;
  std::vector<std::chrono::steady_clock::time_point> recent_;  // the last frames' times, for the achieved rate
  std::atomic<std::uint64_t> frames_{0}, reconnections_{0};
  std::jthread thread_;  // last: starts after, and stops before, everything it uses
};

/// The `main` of pilesafe-driver-<sensor>: --config FILE, --help, signals, exit codes as the
/// services (0 stopped by a signal, 1 runtime failure such as an absent device, 2 bad command
/// line or config). `device_help` says what the device backend needs.
int DriverMain(int argc, char** argv, const std::string& sensor_name, const DeviceOpener& open_device,
               const std::string& device_help, const SimOpener& open_sim);

}  // namespace pilesafe::drivers
