#include "drivers/sr4000/sr4000_source.h"

#include <cstdint>

#include <fmt/format.h>

#include "drivers/common/tof_frame.h"
#include "drivers/common/vendor_library.h"

namespace pilesafe::drivers {

namespace {

// libmesasr's C interface (libMesaSR.h): a camera is an opaque handle.
using SrCam = void*;
using OpenUsbFn = int(SrCam*, unsigned int);
using CloseFn = int(SrCam);
using AcquireFn = int(SrCam);
using SizeFn = unsigned int(SrCam);
using GetImageFn = void*(SrCam, unsigned char);
using GetModeFn = int(SrCam);
using SetModeFn = int(SrCam, int);
constexpr int kModeConfidenceMap = 0x0100;  // AM_CONF_MAP: a third image, the confidence map
constexpr unsigned char kDistanceImage = 0, kAmplitudeImage = 1, kConfidenceImage = 2;

class Sr4000Source final : public FrameSource {
 public:
  Sr4000Source(const DriverConfig& config, const RangeSensor& sensor, unsigned int serial)
      : library_(config.camera.library.empty() ? "libmesasr.so" : config.camera.library,
                 "the SR-4000's device backend"),
        open_(library_.Get<OpenUsbFn>({"SR_OpenUSB"})),
        close_(library_.Get<CloseFn>({"SR_Close"})),
        acquire_(library_.Get<AcquireFn>({"SR_Acquire"})),
        rows_(library_.Get<SizeFn>({"SR_GetRows"})),
        cols_(library_.Get<SizeFn>({"SR_GetCols"})),
        image_(library_.Get<GetImageFn>({"SR_GetImage"})),
        get_mode_(library_.Get<GetModeFn>({"SR_GetMode"})),
        set_mode_(library_.Get<SetModeFn>({"SR_SetMode"})),
        k_(ConfiguredIntrinsics(IntrinsicsFromFieldOfView(sensor.width, sensor.height, sensor.h_fov, sensor.v_fov),
                                config.camera)),
        filter_{config.camera.amplitude_min, config.camera.confidence_min, config.camera.edge_jump_m},
        modulation_hz_(config.camera.modulation_mhz * 1e6),
        serial_(serial) {
    if (open_(&camera_, serial) <= 0 || camera_ == nullptr) {
      throw DeviceError(serial == 0 ? std::string("libmesasr: no SR-4000 on USB")
                                    : fmt::format("libmesasr: no SR-4000 with serial number {} on USB", serial));
    }
    const int w = static_cast<int>(cols_(camera_)), h = static_cast<int>(rows_(camera_));
    if (w != k_.width || h != k_.height) {
      close_(camera_);
      throw DeviceError(fmt::format("libmesasr: the camera gives {} × {} images, not the SR-4000's {} × {}", w, h,
                                    k_.width, k_.height));
    }
    set_mode_(camera_, get_mode_(camera_) | kModeConfidenceMap);
  }
  ~Sr4000Source() override { close_(camera_); }

  std::optional<Frame> Next(std::chrono::milliseconds) override {
    // SR_Acquire blocks for one frame (about 1 / 35 s at the default integration time).
    if (acquire_(camera_) < 0) throw DeviceError("libmesasr: acquisition failed (camera unplugged?)");
    const auto stamp = std::chrono::system_clock::now();
    const std::size_t n = static_cast<std::size_t>(k_.width) * k_.height;
    const auto* distance = static_cast<const std::uint16_t*>(image_(camera_, kDistanceImage));
    const auto* amplitude = static_cast<const std::uint16_t*>(image_(camera_, kAmplitudeImage));
    const auto* confidence = static_cast<const std::uint16_t*>(image_(camera_, kConfidenceImage));
    if (distance == nullptr || amplitude == nullptr) throw DeviceError("libmesasr: the camera gave no distance image");
    const TofImage image =
        DecodeSr4000({distance, n}, {amplitude, n},
                     confidence ? std::span<const std::uint16_t>(confidence, n) : std::span<const std::uint16_t>(),
                     k_.width, k_.height, modulation_hz_);
    Frame frame = TofToFrame(image, k_, filter_);
    frame.stamp = stamp;
    return frame;
  }
  std::uint64_t dropped() const override { return 0; }  // libmesasr hands out the latest frame; it reports no gaps
  std::string description() const override {
    return fmt::format("SR-4000 {} via {}", serial_ == 0 ? std::string("(first on USB)") : std::to_string(serial_),
                       library_.file());
  }

 private:
  VendorLibrary library_;
  OpenUsbFn* open_;
  CloseFn* close_;
  AcquireFn* acquire_;
  SizeFn *rows_, *cols_;
  GetImageFn* image_;
  GetModeFn* get_mode_;
  SetModeFn* set_mode_;
  PinholeIntrinsics k_;
  TofFilter filter_;
  double modulation_hz_;
  unsigned int serial_;
  SrCam camera_ = nullptr;
};

}  // namespace

std::unique_ptr<FrameSource> OpenSr4000(const DriverConfig& config, const RangeSensor& sensor) {
  return std::make_unique<Sr4000Source>(config, sensor, DeviceNumber(config.device, 0, "an SR-4000 serial number"));
}

}  // namespace pilesafe::drivers
