#include "drivers/sick_lms200/lms200_source.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "drivers/sick_lms200/lms200_link.h"
#include "drivers/sick_lms200/tilt_assembly.h"
#include "drivers/sick_lms200/tilt_stream.h"

namespace pilesafe::drivers {

namespace {

using Clock = std::chrono::steady_clock;

class Lms200Source final : public FrameSource {
 public:
  explicit Lms200Source(const DriverConfig& config)
      : config_(config.lms200),
        port_(config.device),
        timeout_(std::chrono::duration_cast<std::chrono::milliseconds>(
            std::chrono::duration<double>(config.lms200.answer_timeout_s))),
        link_({config.device, config.lms200.baud, config.lms200.angle_deg, config.lms200.resolution_cdeg, timeout_}),
        tilt_(config.lms200.tilt_port, config.lms200.tilt_baud),
        last_scan_(Clock::now()) {
    geometry_.angle_range = config.lms200.angle_deg * std::numbers::pi / 180.0;
    geometry_.offset_S = config.lms200.scan_offset_S;
    // The actuator must speak before the first scan can be placed.
    for (const auto end = Clock::now() + timeout_; !tilt_.angle() && Clock::now() < end;) {
      tilt_.Poll(std::chrono::milliseconds(20));
    }
    if (!tilt_.angle()) {
      throw DeviceError(
          fmt::format("{}: no tilt angle within {} ms (is the actuator's angle stream on this port and "
                      "baud rate?)",
                      tilt_.port(), timeout_.count()));
    }
  }

  std::optional<Frame> Next(std::chrono::milliseconds timeout) override {
    for (const auto end = Clock::now() + timeout; Clock::now() < end;) {
      const auto scan = link_.NextScan(std::chrono::milliseconds(10));
      tilt_.Poll(std::chrono::milliseconds(0));  // the latest angle: the one the scan was taken at
      const auto now = Clock::now();
      if (now - tilt_.updated() > timeout_) {
        throw DeviceError(fmt::format("{}: no tilt angle for {} ms (the actuator stopped answering)", tilt_.port(),
                                      timeout_.count()));
      }
      if (!scan) {
        if (now - last_scan_ > timeout_) {
          throw DeviceError(
              fmt::format("{}: no scan for {} ms (the sensor stopped answering)", port_, timeout_.count()));
        }
        continue;
      }
      last_scan_ = now;
      ScanLine line{*tilt_.angle(), scan->ranges_m};
      if (config_.mixed_jump_m > 0.0) RemoveMixedMeasurements(&line.ranges_m, config_.mixed_jump_m);
      if (auto frame = Add(std::move(line), std::chrono::system_clock::now())) return frame;
    }
    return std::nullopt;
  }

  std::uint64_t dropped() const override { return link_.crc_errors(); }
  std::string description() const override {
    return fmt::format("LMS-200 on {} at {} baud, tilt on {}", port_, config_.baud, tilt_.port());
  }

 private:
  /// Adds a line received at `stamp`; returns the sweep it closes, if it turned the tilt back.
  std::optional<Frame> Add(ScanLine line, std::chrono::system_clock::time_point stamp) {
    std::optional<Frame> sweep;
    if (!lines_.empty()) {
      const double step = line.tilt - lines_.back().tilt;
      const int direction = std::abs(step) < 1e-6 ? 0 : (step > 0 ? 1 : -1);
      if (direction != 0 && direction_ != 0 && direction != direction_ && lines_.size() >= 2) {
        sweep = Assemble();
        lines_.clear();
      }
      if (direction != 0) direction_ = direction;
    }
    if (lines_.empty()) sweep_start_ = stamp;
    lines_.push_back(std::move(line));
    return sweep;
  }

  Frame Assemble() {
    // Top row first: the least nose-down line. Columns from the left: the laser sends right to left.
    if (lines_.front().tilt > lines_.back().tilt) std::reverse(lines_.begin(), lines_.end());
    const auto points = AssembleSweep(lines_, geometry_);
    Frame frame;
    frame.width = static_cast<int>(lines_.front().ranges_m.size());
    frame.height = static_cast<int>(lines_.size());
    frame.points_S.reserve(points.size());
    for (int row = 0; row < frame.height; ++row) {
      for (int column = frame.width - 1; column >= 0; --column)
        frame.points_S.push_back(points[row * frame.width + column]);
    }
    frame.intensity.assign(frame.points_S.size(), 0.0f);
    frame.stamp = sweep_start_;
    return frame;
  }

  Lms200Config config_;
  std::string port_;
  std::chrono::milliseconds timeout_;
  Lms200Link link_;
  TiltStream tilt_;
  TiltGeometry geometry_;
  Clock::time_point last_scan_;
  std::vector<ScanLine> lines_;
  std::chrono::system_clock::time_point sweep_start_;  // when the sweep's first line came
  int direction_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenLms200(const DriverConfig& config, const RangeSensor&) {
  if (config.device.empty()) throw InputError("device: the LMS-200's serial port (e.g. /dev/ttyUSB0) is not set");
  if (config.lms200.tilt_port.empty()) {
    throw InputError("lms200.tilt_port: the tilt actuator's serial port is not set");
  }
  return std::make_unique<Lms200Source>(config);
}

}  // namespace pilesafe::drivers
