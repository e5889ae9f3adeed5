#include "drivers/common/sensor_driver.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <thread>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "drivers/sick_lms200/lms2xx_protocol.h"
#include "proto/config.pb.h"
#include "services/common/convert.h"
#include "services/common/point_cloud.h"
#include "services/common/process.h"

namespace pilesafe::drivers {

namespace fs = std::filesystem;
using services::Clock;

PinholeIntrinsics ConfiguredIntrinsics(PinholeIntrinsics k, const CameraOptions& camera) {
  if (camera.fx) k.fx = *camera.fx;
  if (camera.fy) k.fy = *camera.fy;
  if (camera.cx) k.cx = *camera.cx;
  if (camera.cy) k.cy = *camera.cy;
  return k;
}

std::uint32_t DeviceNumber(const std::string& device, std::uint32_t fallback, const std::string& what) {
  if (device.empty()) return fallback;
  std::uint32_t number = 0;
  const auto [end, error] = std::from_chars(device.data(), device.data() + device.size(), number);
  if (error != std::errc() || end != device.data() + device.size()) {
    throw InputError(fmt::format("device: \"{}\" is not {}", device, what));
  }
  return number;
}

DriverConfig LoadDriverConfig(const std::string& path, const RangeSensor& sensor) {
  proto::DriverConfig p;
  services::config::ParseJson(services::config::ReadFile(path), path, &p);
  const auto fail = [&](std::string_view key, std::string_view problem) {
    throw InputError(fmt::format("{}: {}: {}", path, key, problem));
  };
  const fs::path dir = fs::absolute(path).parent_path();

  DriverConfig c;
  c.dds = services::config::Dds(p.dds(), path, dir.string());
  if (p.has_backend()) c.backend = p.backend();
  if (c.backend != "sim" && c.backend != "device")
    fail("backend", fmt::format("\"{}\" is not \"sim\" or \"device\"", c.backend));
  c.frame_id = p.has_frame_id() ? p.frame_id() : sensor.name;
  if (c.frame_id.empty()) fail("frame_id", "is empty");
  c.X_WS = DefaultSensorPose();
  if (p.mounting_xyz_size() != 0 || p.mounting_rpy_deg_size() != 0) {
    if (p.mounting_xyz_size() != 3 || p.mounting_rpy_deg_size() != 3) {
      fail("mounting_xyz, mounting_rpy_deg", "need 3 numbers each");
    }
    const double deg = std::numbers::pi / 180.0;
    c.X_WS.p_WB = Eigen::Vector3d(p.mounting_xyz(0), p.mounting_xyz(1), p.mounting_xyz(2));
    c.X_WS.q_WB = RollPitchYaw(p.mounting_rpy_deg(0) * deg, p.mounting_rpy_deg(1) * deg, p.mounting_rpy_deg(2) * deg);
    if (!c.X_WS.p_WB.allFinite() || !c.X_WS.q_WB.coeffs().allFinite()) fail("mounting", "is not finite");
  }
  c.rate_hz = p.has_rate_hz() ? p.rate_hz() : sensor.frame_rate_hz;
  if (!(c.rate_hz > 0.0 && c.rate_hz <= 1000.0)) fail("rate_hz", fmt::format("{} is not in (0, 1000] Hz", c.rate_hz));
  if (p.has_scene())
    c.scene = (fs::path(p.scene()).is_relative() ? dir / p.scene() : fs::path(p.scene())).lexically_normal().string();
  c.cell = p.cell();
  if (c.cell && !c.scene.empty())
    fail("cell, scene", "the sim backend looks at the live cell or at a scene file, not both");
  if (c.backend == "sim" && c.scene.empty() && !c.cell) {
    fail("scene", "the sim backend needs the scene file it looks at (or \"cell\": true for the live simulated cell)");
  }
  if (p.has_seed()) c.seed = p.seed();
  if (p.has_health_period_s()) c.health_period_s = p.health_period_s();
  if (p.has_log_level()) c.log_level = p.log_level();
  services::config::CheckHealthAndLogLevel(c.health_period_s, c.log_level, path);
  c.device = p.device();

  const auto& cam = p.camera();
  if (cam.has_fx()) c.camera.fx = cam.fx();
  if (cam.has_fy()) c.camera.fy = cam.fy();
  if (cam.has_cx()) c.camera.cx = cam.cx();
  if (cam.has_cy()) c.camera.cy = cam.cy();
  for (const auto& [key, f] : {std::pair{"camera.fx", c.camera.fx}, {"camera.fy", c.camera.fy}}) {
    if (f && !(*f > 0.0 && std::isfinite(*f)))
      fail(key, fmt::format("{} is not a positive focal length in pixels", *f));
  }
  if (cam.has_amplitude_min()) c.camera.amplitude_min = cam.amplitude_min();
  if (cam.has_confidence_min()) c.camera.confidence_min = cam.confidence_min();
  if (!(c.camera.confidence_min >= 0.0 && c.camera.confidence_min <= 1.0))
    fail("camera.confidence_min", "is not in [0, 1]");
  if (cam.has_edge_jump_m()) c.camera.edge_jump_m = cam.edge_jump_m();
  if (!(c.camera.edge_jump_m >= 0.0)) fail("camera.edge_jump_m", "is negative");
  if (cam.has_library()) c.camera.library = cam.library();
  if (cam.has_modulation_mhz()) c.camera.modulation_mhz = cam.modulation_mhz();
  if (!(c.camera.modulation_mhz > 0.0)) fail("camera.modulation_mhz", "is not positive");

  const auto& l = p.lms200();
  if (l.has_baud()) c.lms200.baud = static_cast<int>(l.baud());
  if (!lms2xx::BaudMode(c.lms200.baud))
    fail("lms200.baud", fmt::format("{} is not 9600, 19200, 38400 or 500000", c.lms200.baud));
  if (l.has_angle_deg()) c.lms200.angle_deg = static_cast<int>(l.angle_deg());
  if (l.has_resolution_cdeg()) c.lms200.resolution_cdeg = static_cast<int>(l.resolution_cdeg());
  if (!lms2xx::IsVariant(c.lms200.angle_deg, c.lms200.resolution_cdeg)) {
    fail("lms200.angle_deg, lms200.resolution_cdeg",
         fmt::format("{}° at {:.2f}° is not a variant of the LMS-200 (180° at 0.5° or 1°; 100° at 0.25°, 0.5° or 1°)",
                     c.lms200.angle_deg, c.lms200.resolution_cdeg / 100.0));
  }
  c.lms200.tilt_port = l.tilt_port();
  if (l.has_tilt_baud()) c.lms200.tilt_baud = static_cast<int>(l.tilt_baud());
  if (l.scan_offset_xyz_size() != 0) {
    if (l.scan_offset_xyz_size() != 3) fail("lms200.scan_offset_xyz", "needs 3 numbers");
    c.lms200.scan_offset_S = Eigen::Vector3d(l.scan_offset_xyz(0), l.scan_offset_xyz(1), l.scan_offset_xyz(2));
  }
  if (l.has_mixed_jump_m()) c.lms200.mixed_jump_m = l.mixed_jump_m();
  if (!(c.lms200.mixed_jump_m >= 0.0)) fail("lms200.mixed_jump_m", "is negative");
  if (l.has_answer_timeout_s()) c.lms200.answer_timeout_s = l.answer_timeout_s();
  if (!(c.lms200.answer_timeout_s > 0.0 && c.lms200.answer_timeout_s <= 60.0))
    fail("lms200.answer_timeout_s", "is not in (0, 60] s");
  if (p.has_retry_max_s()) c.retry_max_s = p.retry_max_s();
  if (!(c.retry_max_s >= 0.5 && c.retry_max_s <= 3600.0)) fail("retry_max_s", "is not in [0.5, 3600] s");
  return c;
}

namespace {

/// Sleeps `seconds`, waking within 50 ms of a stop request.
void SleepFor(std::stop_token stop, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!stop.stop_requested() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(end - std::chrono::steady_clock::now()),
        std::chrono::milliseconds(50)));
  }
}

}  // namespace

SensorDriver::SensorDriver(services::DdsNode& node, const DriverConfig& config, RangeSensor sensor,
                           const DeviceOpener& open_device, std::shared_ptr<spdlog::logger> logger,
                           const SimOpener& open_sim)
    : config_(config),
      sensor_(std::move(sensor)),
      logger_(std::move(logger)),
      health_(node, "driver/" + sensor_.name, std::chrono::duration<double>(config.health_period_s)),
      points_(node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points(sensor_.name),
                                                                         services::profiles::kSensorData)),
      mounting_(node.CreateWriter<geometry_msgs::msg::PoseStampedPubSubType>(services::topics::Mounting(sensor_.name),
                                                                             services::profiles::kLatched)) {
  if (config.backend == "sim") {
    if (!open_sim) throw InputError(fmt::format("{}: this driver has no simulated backend", sensor_.name));
    open_ = [this, &node, open_sim] { return open_sim(node, config_, sensor_); };
  } else {
    open_ = [this, open_device] { return open_device(config_, sensor_); };
  }
  source_ = open_();  // fails fast: a device absent at start-up is an error, not a retry loop
  mounting_.Publish(services::ToPoseStamped(config.X_WS, "world", Clock::now()));
  health_.Ready();
  logger_->info(
      "{} publishing from {} ({:.1f} Hz{}) at [{:.3f}, {:.3f}, {:.3f}] in the world, frame \"{}\"", sensor_.name,
      source_->description(), config.rate_hz,
      config.backend == "sim" ? fmt::format(", looking at {}", config.cell ? "the live cell" : config.scene) : "",
      config.X_WS.p_WB.x(), config.X_WS.p_WB.y(), config.X_WS.p_WB.z(), config.frame_id);
  thread_ = std::jthread([this](std::stop_token stop) { Run(stop); });
}

SensorDriver::~SensorDriver() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
  const std::uint64_t dropped = dropped_by_lost_sources_ + (source_ ? source_->dropped() : 0);
  logger_->info("{}: {} frames published, {} dropped, {} reconnections", sensor_.name, frames_.load(), dropped,
                reconnections_.load());
}

double SensorDriver::AchievedRate() const {
  if (recent_.size() < 2) return 0.0;
  return (recent_.size() - 1) / std::max(1e-9, std::chrono::duration<double>(recent_.back() - recent_.front()).count());
}

std::string SensorDriver::Detail(const std::string& device_state) const {
  const std::uint64_t dropped = dropped_by_lost_sources_ + (source_ ? source_->dropped() : 0);
  return fmt::format("{:.1f} Hz of {:.1f}, {} frames dropped, device {}", AchievedRate(), config_.rate_hz, dropped,
                     device_state);
}

void SensorDriver::Publish(const Frame& frame) {
  const auto begin = std::chrono::steady_clock::now();
  points_.Publish(services::ToPointCloud2(frame.points_S, frame.intensity, static_cast<std::uint32_t>(frame.width),
                                          static_cast<std::uint32_t>(frame.height), config_.frame_id,
                                          frame.stamp.value_or(Clock::now())));
  const std::uint64_t id = frames_++;
  // The achieved rate over the last ten frames, so that it recovers after an outage.
  recent_.push_back(std::chrono::steady_clock::now());
  if (recent_.size() > 10) recent_.erase(recent_.begin());
  const bool on_rate = recent_.size() < 3 || AchievedRate() >= 0.9 * config_.rate_hz;
  health_.Answered(id, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count(),
                   on_rate, Detail(fmt::format("ok ({})", source_->description())));
}

void SensorDriver::Reconnect(std::stop_token stop, const std::string& why) {
  logger_->warn("{}: {}; reconnecting", sensor_.name, why);
  if (source_) dropped_by_lost_sources_ += source_->dropped();
  source_.reset();
  recent_.clear();
  for (int attempt = 1; !stop.stop_requested(); ++attempt) {
    try {
      health_.Working(frames_);  // an open that hangs is a stuck driver (the watchdog stops)
      source_ = open_();
      ++reconnections_;
      logger_->info("{}: reconnected to {} (attempt {})", sensor_.name, source_->description(), attempt);
      return;
    } catch (const std::exception& e) {  // DeviceError, or a config the device now refuses
      const double wait = std::min(config_.retry_max_s, 0.5 * std::pow(2.0, std::min(attempt - 1, 30)));
      const std::string state =
          fmt::format("lost ({}); attempt {} failed: {}; next in {:.1f} s", why, attempt, e.what(), wait);
      logger_->warn("{}: {}", sensor_.name, state);
      health_.Fault(Detail(state));
      SleepFor(stop, wait);
    }
  }
}

void SensorDriver::Run(std::stop_token stop) {
  while (!stop.stop_requested()) {
    try {
      // A read that hangs is a stuck driver; one that times out waits for the device.
      health_.Working(frames_);
      if (auto frame = source_->Next(std::chrono::milliseconds(50))) {
        Publish(*frame);
      } else {
        health_.Idle();
      }
    } catch (const DeviceError& e) {
      health_.Fault(Detail(fmt::format("lost ({})", e.what())));
      Reconnect(stop, e.what());
    } catch (const std::exception& e) {  // a frame that cannot be made or sent: dropped, never fatal
      const std::string why = fmt::format("frame dropped: {}", services::EscapeForLog(e.what()));
      logger_->error("{}: {}", sensor_.name, why);
      health_.Answered(frames_, 0.0, false, Detail(why));
      SleepFor(stop, 0.1);
    }
  }
}

int DriverMain(int argc, char** argv, const std::string& sensor_name, const DeviceOpener& open_device,
               const std::string& device_help, const SimOpener& open_sim) {
  const std::string name = "pilesafe-driver-" + sensor_name;
  const RangeSensor sensor = SensorByName(sensor_name == "sick-lms200" ? "sick_lms200" : sensor_name);
  // The node and the driver on it, made again with a new participant when the process has been
  // suspended (SIGSTOP, a paused VM) for longer than its discovery lease: its peers have then
  // dropped it, and Fast DDS 2.9 does not always match the same participant again when it
  // comes back (docs/design.md, "DDS").
  struct Running {
    std::unique_ptr<services::DdsNode> node;
    std::unique_ptr<SensorDriver> driver;  // destroyed before the node
    std::jthread rejoin;                   // destroyed first
  };
  return services::ProcessMain(
      argc, argv, name,
      fmt::format("{}: publishes {} point clouds on {}, in the sensor frame (x forward, y left, z up; metres). "
                  "Backend \"sim\": a simulated {} looking at a scene file. Backend \"device\": {} "
                  "Config keys: DriverConfig in idl/proto/config.proto, example /etc/pilesafe/driver_{}.json.",
                  name, sensor.name, services::topics::Points(sensor.name), sensor.name, device_help, sensor.name),
      [&](const std::string& path) { return LoadDriverConfig(path, sensor); },
      [&](const DriverConfig& config, std::shared_ptr<spdlog::logger> logger) {
        auto running = std::make_unique<Running>();
        const auto start = [&, logger, r = running.get()] {
          r->node = std::make_unique<services::DdsNode>(config.dds, name);
          r->driver = std::make_unique<SensorDriver>(*r->node, config, sensor, open_device, logger, open_sim);
        };
        start();
        running->rejoin = std::jthread([start, logger, r = running.get()](std::stop_token stop) {
          const std::chrono::duration<double> lease = r->node->lease();
          for (auto last = std::chrono::steady_clock::now(); !stop.stop_requested();) {
            SleepFor(stop, 0.1);
            const std::chrono::duration<double> gap = std::chrono::steady_clock::now() - last;
            if (gap >= lease || !r->driver) {
              if (r->driver) {
                logger->warn(
                    "suspended for {:.1f} s, longer than the DDS lease ({:.1f} s): rejoining as a new participant",
                    gap.count(), lease.count());
              }
              try {
                r->driver.reset();
                r->node.reset();
                start();
              } catch (const std::exception& e) {
                logger->error("cannot rejoin: {}; next attempt in 1 s", e.what());
                SleepFor(stop, 1.0);
              }
            }
            last = std::chrono::steady_clock::now();
          }
        });
        return running;
      });
}

}  // namespace pilesafe::drivers
