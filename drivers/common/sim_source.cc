#include "drivers/common/sim_source.h"

#include <algorithm>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/sim/range_sensor.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "services/common/convert.h"

namespace pilesafe::drivers {

namespace {

/// The simulated sensor: ray-casts the scene file, or the simulated cell's latest true scene,
/// at `rate_hz`; a frame that could not be taken on time (the ray cast took longer than a
/// period) is dropped.
class SimSource final : public FrameSource {
 public:
  SimSource(services::DdsNode& node, const DriverConfig& config, const RangeSensor& sensor)
      : sensor_(sensor),
        X_WS_(config.X_WS),
        seed_(config.seed),
        period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(1.0 / config.rate_hz))),
        next_(std::chrono::steady_clock::now()) {
    if (!config.cell) {
      scene_ = std::make_shared<const Scene>(ReadScene(config.scene));
      return;
    }
    truth_ = node.Subscribe<pilesafe_msgs::msg::DetectedObjectsPubSubType>(
        services::topics::kCellTruth, services::profiles::kLatched, [this](pilesafe_msgs::msg::DetectedObjects&& m) {
          // A scene that cannot be ray-cast (unknown shape kind, zero edge, NaN pose) is
          // refused by name; the driver goes on with the last good one.
          std::shared_ptr<const Scene> scene;
          try {
            Scene truth = services::SceneFromDetected(m);
            ValidateScene(truth, "cell truth (" + services::ScanName(m.scan_id()) + ")");
            BuildPolyhedra(truth.objects, "cell truth");
            scene = std::make_shared<const Scene>(std::move(truth));
          } catch (const InputError& e) {
            spdlog::warn("{}: refused, keeping the last good scene", services::EscapeForLog(e.what()));
            return;
          }
          std::lock_guard lock(mutex_);
          scene_ = std::move(scene);
        });
  }

  std::optional<Frame> Next(std::chrono::milliseconds timeout) override {
    const auto now = std::chrono::steady_clock::now();
    std::shared_ptr<const Scene> scene;
    {
      std::lock_guard lock(mutex_);
      scene = scene_;
    }
    if (scene == nullptr) {  // the cell has not said what it holds yet: nothing is late
      std::this_thread::sleep_for(timeout);
      next_ = std::chrono::steady_clock::now();
      return std::nullopt;
    }
    if (now < next_) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(next_ - now, timeout));
      if (std::chrono::steady_clock::now() < next_) return std::nullopt;
    }
    const auto stamp = std::chrono::system_clock::now();
    const RangeScan scan = SimulateScan(*scene, sensor_, X_WS_, seed_ + frame_++);
    next_ += period_;
    for (const auto late = std::chrono::steady_clock::now(); next_ + period_ <= late; next_ += period_) ++dropped_;
    return Frame{scan.width, scan.height, scan.points_S, scan.intensity, stamp};
  }
  std::uint64_t dropped() const override { return dropped_; }
  std::string description() const override { return truth_ ? "sim, live cell" : "sim"; }

 private:
  RangeSensor sensor_;
  Pose X_WS_;
  std::uint64_t seed_;
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point next_;
  std::uint64_t frame_ = 0, dropped_ = 0;
  std::mutex mutex_;
  std::shared_ptr<const Scene> scene_;
  std::unique_ptr<services::Subscription> truth_;  // last: stops delivering before the rest goes
};

}  // namespace

std::unique_ptr<FrameSource> OpenSimSource(services::DdsNode& node, const DriverConfig& config,
                                           const RangeSensor& sensor) {
  return std::make_unique<SimSource>(node, config, sensor);
}

}  // namespace pilesafe::drivers
