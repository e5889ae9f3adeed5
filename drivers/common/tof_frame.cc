#include "drivers/common/tof_frame.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "drivers/common/mixed_measurements.h"

namespace pilesafe::drivers {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void CheckSize(std::size_t size, std::size_t pixels, const char* what) {
  if (size != pixels) throw DeviceError(fmt::format("{} has {} values for {} pixels", what, size, pixels));
}

}  // namespace

PinholeIntrinsics IntrinsicsFromFieldOfView(int width, int height, double h_fov, double v_fov) {
  return {width,
          height,
          width / 2.0 / std::tan(h_fov / 2.0),
          height / 2.0 / std::tan(v_fov / 2.0),
          (width - 1) / 2.0,
          (height - 1) / 2.0};
}

Frame TofToFrame(const TofImage& image, const PinholeIntrinsics& k, const TofFilter& filter, TofFilterCounts* counts) {
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  if (image.width != k.width || image.height != k.height) {
    throw DeviceError(
        fmt::format("frame of {} × {} pixels from a camera of {} × {}", image.width, image.height, k.width, k.height));
  }
  CheckSize(image.distance_m.size(), pixels, "distance image");
  CheckSize(image.amplitude.size(), pixels, "amplitude image");
  if (!image.confidence.empty()) CheckSize(image.confidence.size(), pixels, "confidence image");

  TofFilterCounts local;
  TofFilterCounts& c = counts ? *counts : local;
  std::vector<float> d(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    d[i] = image.distance_m[i] > 0.0f ? image.distance_m[i] : kNaN;
    if (!std::isfinite(d[i])) continue;
    if (image.amplitude[i] < filter.amplitude_min) {
      d[i] = kNaN;
      ++c.weak;
    } else if (!image.confidence.empty() && image.confidence[i] < filter.confidence_min) {
      d[i] = kNaN;
      ++c.unconfident;
    }
  }
  // Mixed pixels, judged on the distances before any is removed, along rows and columns.
  std::vector<bool> mixed(pixels, false);
  if (filter.edge_jump_m > 0.0) {
    const int w = image.width, h = image.height;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        mixed[i] = (u > 0 && u + 1 < w && IsMixedMeasurement(d[i - 1], d[i], d[i + 1], filter.edge_jump_m)) ||
                   (v > 0 && v + 1 < h && IsMixedMeasurement(d[i - w], d[i], d[i + w], filter.edge_jump_m));
      }
    }
  }
  Frame frame{image.width, image.height, std::vector<Eigen::Vector3f>(pixels), std::vector<float>(pixels, 0.0f),
              std::nullopt};
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * image.width + u;
      if (mixed[i]) ++c.mixed;
      if (mixed[i] || !std::isfinite(d[i])) {
        frame.points_S[i] = Eigen::Vector3f::Constant(kNaN);
        continue;
      }
      // The ray in the optical frame (z forward, x right, y down), then S (x forward, y left, z up).
      const Eigen::Vector3d ray_S(1.0, -(u - k.cx) / k.fx, -(v - k.cy) / k.fy);
      const double scale = image.radial ? d[i] / ray_S.norm() : d[i];
      frame.points_S[i] = (scale * ray_S).cast<float>();
      frame.intensity[i] = image.amplitude[i];
    }
  }
  return frame;
}

TofImage DecodeSr4000(std::span<const std::uint16_t> distance, std::span<const std::uint16_t> amplitude,
                      std::span<const std::uint16_t> confidence, int width, int height, double modulation_hz) {
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  CheckSize(distance.size(), pixels, "SR-4000 distance image");
  CheckSize(amplitude.size(), pixels, "SR-4000 amplitude image");
  if (!confidence.empty()) CheckSize(confidence.size(), pixels, "SR-4000 confidence image");
  constexpr double kSpeedOfLight = 299792458.0;
  const double full_scale_m = kSpeedOfLight / (2.0 * modulation_hz);
  TofImage image{width, height, true, std::vector<float>(pixels), std::vector<float>(pixels), {}};
  for (std::size_t i = 0; i < pixels; ++i) {
    image.distance_m[i] = static_cast<float>(distance[i] * full_scale_m / 65535.0);
    image.amplitude[i] = amplitude[i];
  }
  if (!confidence.empty()) {
    image.confidence.resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i) image.confidence[i] = static_cast<float>(confidence[i] / 65535.0);
  }
  return image;
}

TofImage DecodeFotonicBzxy(std::span<const std::int16_t> pixels, int width, int height) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  CheckSize(pixels.size(), 4 * n, "Fotonic B, Z, X, Y frame (4 components per pixel)");
  TofImage image{width, height, false, std::vector<float>(n), std::vector<float>(n), {}};
  for (std::size_t i = 0; i < n; ++i) {
    image.amplitude[i] = pixels[4 * i];
    image.distance_m[i] = pixels[4 * i + 1] > 0 ? pixels[4 * i + 1] * 1e-3f : 0.0f;
  }
  return image;
}

}  // namespace pilesafe::drivers
