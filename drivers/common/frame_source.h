#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pilesafe::drivers {

/// The sensor is absent, silent, gone or refuses what was asked (the message says which).
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One frame in the sensor frame S (x forward, y left, z up; metres), row-major from the top
/// left as the sensor looks, NaN where there is no return; `intensity` is the amplitude or
/// remission where the sensor gives one, else 0. `stamp`: when it was measured (a sweep: its
/// first line); unset, the driver stamps it when it publishes it.
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_S;
  std::vector<float> intensity;
  std::optional<std::chrono::system_clock::time_point> stamp;
};

/// Pinhole intrinsics, pixels: column u, row v from the top left; the camera's optical frame
/// has z forward, x right, y down.
struct PinholeIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

/// Where a driver's frames come from: the simulated sensor or a device backend.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame, or std::nullopt when none came within `timeout`.
  /// @throws DeviceError when the device is gone or answers nonsense.
  virtual std::optional<Frame> Next(std::chrono::milliseconds timeout) = 0;
  /// Frames the device made that were lost on the way (bad checksums, overwritten, late).
  virtual std::uint64_t dropped() const = 0;
  /// What it is, for logs and health: "sim", "libfreenect device 0", "/dev/ttyUSB0".
  virtual std::string description() const = 0;
};

}  // namespace pilesafe::drivers
