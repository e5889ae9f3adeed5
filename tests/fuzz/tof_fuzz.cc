// Time-of-flight frames (drivers/common/tof_frame.h) as the SR-4000 and Fotonic B70 backends
// hand them over: any image sizes and pixel values are turned into a frame or refused with
// DeviceError, and a frame holds one finite point or NaN per pixel. Bytes: the camera, width,
// height, the filter thresholds, then the pixel words.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>
#include <vector>

#include "drivers/common/frame_source.h"
#include "drivers/common/tof_frame.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace drv = pilesafe::drivers;
  using pilesafe::fuzz::Require;
  if (size < 6) return 0;
  const bool sr4000 = data[0] % 2 == 0;
  const int width = 1 + data[1] % 64;
  const int height = 1 + data[2] % 48;
  const drv::TofFilter filter{
      .amplitude_min = data[3] / 255.0, .confidence_min = data[4] / 255.0, .edge_jump_m = data[5] / 1000.0};
  std::vector<std::uint16_t> words((size - 6) / 2);
  if (!words.empty()) std::memcpy(words.data(), data + 6, 2 * words.size());
  try {
    drv::TofImage image;
    if (sr4000) {
      // distance and amplitude images, then whatever is left as confidence (possibly none)
      std::span<const std::uint16_t> rest(words);
      const auto take = [&rest](std::size_t n) {
        const auto part = rest.first(std::min(n, rest.size()));
        rest = rest.subspan(part.size());
        return part;
      };
      const std::size_t pixels = std::size_t(width) * height;
      const auto distance = take(pixels);
      const auto amplitude = take(pixels);
      image = drv::DecodeSr4000(distance, amplitude, rest, width, height, 30e6);
    } else {
      std::vector<std::int16_t> pixels(words.size());
      if (!words.empty()) std::memcpy(pixels.data(), words.data(), 2 * words.size());
      image = drv::DecodeFotonicBzxy(pixels, width, height);
    }
    const drv::PinholeIntrinsics k = drv::IntrinsicsFromFieldOfView(width, height, 0.76, 0.60);
    const drv::Frame frame = drv::TofToFrame(image, k, filter);
    Require(frame.points_S.size() == std::size_t(width) * height, "a frame has one point per pixel");
    for (const auto& p : frame.points_S) Require(p.allFinite() || p.hasNaN(), "points are finite or NaN");
  } catch (const drv::DeviceError&) {
  }
  return 0;
}
