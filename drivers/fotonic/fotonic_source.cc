#include "drivers/fotonic/fotonic_source.h"

#include <cstdint>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "drivers/common/tof_frame.h"
#include "drivers/common/vendor_library.h"

namespace pilesafe::drivers {

namespace {

// fz_api's interface (fz_api.h). Its header declares no C linkage, so each function is looked
// up under its C name and then its C++ (Itanium) mangling.
#pragma pack(push, 4)
struct FzDeviceInfo {
  std::uint32_t type;
  char path[512];
  char short_name[32];
  char serial[16];
  std::uint32_t reserved[64];
};
struct FzFrameHeader {
  std::uint16_t version, bytes_per_pixel, rows, cols;
  std::uint32_t frame_counter, last_error_frame, shutter, mode, reported_frame_rate, measured_frame_rate;
  std::int32_t temperature;
  std::uint32_t timestamp[3];
  std::uint16_t precision_b, format;
};
#pragma pack(pop)
using Handle = std::uint32_t;
using InitFn = int();
using EnumFn = int(FzDeviceInfo*, int*);
using OpenFn = int(const char*, unsigned int, Handle*);
using CloseFn = int(Handle);
using IoctlFn = int(Handle, std::uint16_t, void*, int, std::uint16_t*, void*, int*);
using FormatFn = int(Handle, int, int, int, int, int);
using GetFrameFn = int(Handle, FzFrameHeader*, void*, std::size_t*);
constexpr int kSuccess = 0;
constexpr std::uint16_t kSensorStart = 0x4001, kSensorStop = 0x4002;
constexpr int kFormatBzxyInterleaved = 0x0001 | 0x0004 | 0x0008 | 0x0100;  // B, Z, XY components, per pixel

class FotonicSource final : public FrameSource {
 public:
  FotonicSource(const DriverConfig& config, const RangeSensor& sensor)
      : library_(config.camera.library.empty() ? "libfz_api.so" : config.camera.library,
                 "the Fotonic B70's device backend"),
        init_(library_.Get<InitFn>({"FZ_Init", "_Z7FZ_Initv"})),
        exit_(library_.Get<InitFn>({"FZ_Exit", "_Z7FZ_Exitv"})),
        enumerate_(library_.Get<EnumFn>({"FZ_EnumDevices2", "_Z15FZ_EnumDevices2P14FZ_DEVICE_INFOPi"})),
        open_(library_.Get<OpenFn>({"FZ_Open", "_Z7FZ_OpenPKcjPj"})),
        close_(library_.Get<CloseFn>({"FZ_Close", "_Z8FZ_Closej"})),
        ioctl_(library_.Get<IoctlFn>({"FZ_IOCtl", "_Z8FZ_IOCtljtPviPtS_Pi"})),
        format_(library_.Get<FormatFn>({"FZ_SetFrameDataFmt", "_Z18FZ_SetFrameDataFmtjiiiii"})),
        get_frame_(library_.Get<GetFrameFn>({"FZ_GetFrame", "_Z11FZ_GetFramejP15FZ_FRAME_HEADERPvPm"})),
        k_(ConfiguredIntrinsics(IntrinsicsFromFieldOfView(sensor.width, sensor.height, sensor.h_fov, sensor.v_fov),
                                config.camera)),
        filter_{config.camera.amplitude_min, config.camera.confidence_min, config.camera.edge_jump_m},
        pixels_(4 * static_cast<std::size_t>(k_.width) * k_.height) {
    if (init_() != kSuccess) throw DeviceError("fz_api: FZ_Init failed");
    try {
      path_ = config.device;
      if (path_.empty()) {
        std::vector<FzDeviceInfo> devices(16);
        int count = static_cast<int>(devices.size());
        if (enumerate_(devices.data(), &count) != kSuccess || count <= 0) {
          throw DeviceError("fz_api: no Fotonic camera found");
        }
        path_.assign(devices[0].path, strnlen(devices[0].path, sizeof devices[0].path));
      }
      if (open_(path_.c_str(), 0, &handle_) != kSuccess)
        throw DeviceError(fmt::format("fz_api: cannot open {}", path_));
      opened_ = true;
      if (format_(handle_, 0, 0, k_.width, k_.height, kFormatBzxyInterleaved) != kSuccess ||
          ioctl_(handle_, kSensorStart, nullptr, 0, nullptr, nullptr, nullptr) != kSuccess) {
        throw DeviceError(
            fmt::format("fz_api: {} did not start B, Z, X, Y frames at {} × {}", path_, k_.width, k_.height));
      }
    } catch (...) {
      Close();
      throw;
    }
  }
  ~FotonicSource() override { Close(); }

  std::optional<Frame> Next(std::chrono::milliseconds) override {
    FzFrameHeader header{};
    std::size_t bytes = pixels_.size() * sizeof(std::int16_t);
    if (get_frame_(handle_, &header, pixels_.data(), &bytes) != kSuccess) {
      throw DeviceError(fmt::format("fz_api: no frame from {} (camera unplugged?)", path_));
    }
    const auto stamp = std::chrono::system_clock::now();
    if (header.cols != k_.width || header.rows != k_.height || bytes != pixels_.size() * sizeof(std::int16_t)) {
      throw DeviceError(fmt::format("fz_api: {} sent a {} × {} frame of {} bytes, not {} × {} B, Z, X, Y", path_,
                                    header.cols, header.rows, bytes, k_.width, k_.height));
    }
    if (have_counter_ && header.frame_counter > last_counter_ + 1) dropped_ += header.frame_counter - last_counter_ - 1;
    last_counter_ = header.frame_counter;
    have_counter_ = true;
    Frame frame = TofToFrame(DecodeFotonicBzxy(pixels_, k_.width, k_.height), k_, filter_);
    frame.stamp = stamp;
    return frame;
  }
  std::uint64_t dropped() const override { return dropped_; }
  std::string description() const override { return fmt::format("Fotonic {} via {}", path_, library_.file()); }

 private:
  void Close() {
    if (opened_) {
      ioctl_(handle_, kSensorStop, nullptr, 0, nullptr, nullptr, nullptr);
      close_(handle_);
      opened_ = false;
    }
    exit_();
  }

  VendorLibrary library_;
  InitFn *init_, *exit_;
  EnumFn* enumerate_;
  OpenFn* open_;
  CloseFn* close_;
  IoctlFn* ioctl_;
  FormatFn* format_;
  GetFrameFn* get_frame_;
  PinholeIntrinsics k_;
  TofFilter filter_;
  std::vector<std::int16_t> pixels_;
  std::string path_;
  Handle handle_ = 0;
  bool opened_ = false, have_counter_ = false;
  std::uint32_t last_counter_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> OpenFotonic(const DriverConfig& config, const RangeSensor& sensor) {
  return std::make_unique<FotonicSource>(config, sensor);
}

}  // namespace pilesafe::drivers
