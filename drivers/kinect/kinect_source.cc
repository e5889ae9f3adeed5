#include "drivers/kinect/kinect_source.h"

#include <sys/time.h>

#include <cstring>
#include <mutex>

#include <fmt/format.h>
#include <libfreenect.h>
#include <libfreenect_registration.h>

#include "core/common/input_error.h"
#include "drivers/kinect/depth_to_points.h"

namespace pilesafe::drivers {

namespace {

using Clock = std::chrono::steady_clock;

class KinectSource final : public FrameSource {
 public:
  KinectSource(const DriverConfig& config, int index) : index_(index) {
    if (freenect_init(&context_, nullptr) < 0) {
      throw DeviceError("libfreenect: cannot initialise USB (freenect_init failed; is libusb able to see the bus?)");
    }
    try {
      freenect_set_log_level(context_, FREENECT_LOG_ERROR);
      freenect_select_subdevices(context_, FREENECT_DEVICE_CAMERA);
      const int count = freenect_num_devices(context_);
      if (count <= 0)
        throw DeviceError("libfreenect: no Kinect on USB (0 devices found; is it plugged in and powered?)");
      if (index >= count) throw DeviceError(fmt::format("libfreenect: no Kinect {} ({} found)", index, count));
      if (freenect_open_device(context_, &device_, index) < 0) {
        throw DeviceError(
            fmt::format("libfreenect: cannot open Kinect {} (in use by another process, or no "
                        "permission on its USB device?)",
                        index));
      }
      const freenect_frame_mode mode = freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_REGISTERED);
      if (!mode.is_valid || freenect_set_depth_mode(device_, mode) < 0) {
        throw DeviceError(fmt::format("libfreenect: Kinect {} refused registered depth at 640 × 480", index));
      }
      intrinsics_.width = mode.width;
      intrinsics_.height = mode.height;
      freenect_registration registration = freenect_copy_registration(device_);
      const auto& zero_plane = registration.zero_plane_info;
      if (zero_plane.reference_pixel_size > 0.0f && zero_plane.reference_distance > 0.0f) {
        // The zero plane's pixel size is given for the 1280-wide sensor; frames are 640 wide.
        intrinsics_.fx = intrinsics_.fy = zero_plane.reference_distance / (2.0 * zero_plane.reference_pixel_size);
        intrinsics_.cx = (intrinsics_.width - 1) / 2.0;
        intrinsics_.cy = (intrinsics_.height - 1) / 2.0;
      }
      freenect_destroy_registration(&registration);
      intrinsics_ = ConfiguredIntrinsics(intrinsics_, config.camera);
      buffer_.resize(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
      latest_.resize(buffer_.size());
      freenect_set_user(device_, this);
      freenect_set_depth_buffer(device_, buffer_.data());
      freenect_set_depth_callback(device_, [](freenect_device* device, void* depth, std::uint32_t) {
        static_cast<KinectSource*>(freenect_get_user(device))->OnDepth(static_cast<const std::uint16_t*>(depth));
      });
      if (freenect_start_depth(device_) < 0)
        throw DeviceError(fmt::format("libfreenect: Kinect {} did not start depth", index));
    } catch (...) {
      Close();
      throw;
    }
    last_frame_ = Clock::now();
  }

  ~KinectSource() override { Close(); }

  std::optional<Frame> Next(std::chrono::milliseconds timeout) override {
    timeval tv{static_cast<time_t>(timeout.count() / 1000), static_cast<suseconds_t>(timeout.count() % 1000 * 1000)};
    if (freenect_process_events_timeout(context_, &tv) < 0) {
      throw DeviceError(fmt::format("libfreenect: USB error on Kinect {} (unplugged?)", index_));
    }
    if (!fresh_) {
      if (Clock::now() - last_frame_ > std::chrono::seconds(2)) {
        throw DeviceError(fmt::format("libfreenect: no depth frame from Kinect {} for 2 s", index_));
      }
      return std::nullopt;
    }
    fresh_ = false;
    last_frame_ = Clock::now();
    Frame frame;
    frame.stamp = latest_stamp_;
    frame.width = intrinsics_.width;
    frame.height = intrinsics_.height;
    frame.points_S = DepthToPoints(latest_, intrinsics_);
    frame.intensity.assign(frame.points_S.size(), 0.0f);
    return frame;
  }

  std::uint64_t dropped() const override { return overwritten_; }
  std::string description() const override {
    return fmt::format("Kinect {} via libfreenect (fx {:.1f}, fy {:.1f}, cx {:.1f}, cy {:.1f})", index_, intrinsics_.fx,
                       intrinsics_.fy, intrinsics_.cx, intrinsics_.cy);
  }

 private:
  // libfreenect calls this from freenect_process_events, in Next's thread.
  void OnDepth(const std::uint16_t* depth) {
    if (fresh_) ++overwritten_;  // the previous frame was never taken
    std::memcpy(latest_.data(), depth, latest_.size() * sizeof(std::uint16_t));
    latest_stamp_ = std::chrono::system_clock::now();
    fresh_ = true;
  }

  void Close() {
    if (device_ != nullptr) {
      freenect_stop_depth(device_);
      freenect_close_device(device_);
      device_ = nullptr;
    }
    if (context_ != nullptr) {
      freenect_shutdown(context_);
      context_ = nullptr;
    }
  }

  int index_;
  freenect_context* context_ = nullptr;
  freenect_device* device_ = nullptr;
  PinholeIntrinsics intrinsics_ = KinectDepthIntrinsics();
  std::vector<std::uint16_t> buffer_, latest_;
  std::chrono::system_clock::time_point latest_stamp_;
  bool fresh_ = false;
  std::uint64_t overwritten_ = 0;
  Clock::time_point last_frame_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenKinect(const DriverConfig& config, const RangeSensor&) {
  const auto index = DeviceNumber(config.device, 0, "a Kinect's USB index (0, 1, …)");
  return std::make_unique<KinectSource>(config, static_cast<int>(std::min<std::uint32_t>(index, 1u << 30)));
}

}  // namespace pilesafe::drivers
