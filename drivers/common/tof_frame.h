#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "drivers/common/frame_source.h"

/// The vendor-independent part of the time-of-flight cameras (SR-4000, Fotonic B70): their
/// frames decoded to SI images, filtered, and turned into points in pilesafe's sensor frame.
namespace pilesafe::drivers {

/// A camera with full fields of view `h_fov` × `v_fov` (radians) and its principal point at
/// the image centre, as the sensor models are (core/sensor/sensor_model.h).
PinholeIntrinsics IntrinsicsFromFieldOfView(int width, int height, double h_fov, double v_fov);

/// A time-of-flight frame in SI, row-major from the top left. `distance_m` is radial (along
/// the pixel's ray) or axial (along the optical axis); 0 or NaN where there is none.
/// `confidence` is 0..1, empty when the camera gives none.
struct TofImage {
  int width = 0;
  int height = 0;
  bool radial = true;
  std::vector<float> distance_m;
  std::vector<float> amplitude;
  std::vector<float> confidence;
};

struct TofFilter {
  double amplitude_min = 0.0;   ///< weaker returns are dropped
  double confidence_min = 0.0;  ///< less confident returns are dropped
  double edge_jump_m = 0.05;    ///< mixed-pixel rejection (IsMixedMeasurement along rows and columns); 0 = off
};

struct TofFilterCounts {
  int weak = 0;         ///< dropped for amplitude
  int unconfident = 0;  ///< dropped for confidence
  int mixed = 0;        ///< dropped as mixed pixels at depth edges
};

/// The frame's points in the sensor frame S (x forward, y left, z up; metres), organised as
/// the image, NaN where there is no return or a filter dropped it; intensity = amplitude.
/// @throws DeviceError when the image's sizes disagree with each other or with `k`.
Frame TofToFrame(const TofImage& image, const PinholeIntrinsics& k, const TofFilter& filter,
                 TofFilterCounts* counts = nullptr);

/// An SR-4000 frame as libmesasr gives it: 16-bit distance images whose full scale 0xFFFF is
/// the non-ambiguity range c / (2 f) (5.0 m at the default 30 MHz), radial; 16-bit amplitude;
/// 16-bit confidence (full scale 0xFFFF = 1), or none.
TofImage DecodeSr4000(std::span<const std::uint16_t> distance, std::span<const std::uint16_t> amplitude,
                      std::span<const std::uint16_t> confidence, int width, int height, double modulation_hz);

/// A Fotonic B70 frame as its SDK gives it with B, Z, X, Y components interleaved per pixel
/// (four int16 per pixel): B the brightness, Z the depth along the optical axis in
/// millimetres (≤ 0: none). X and Y are not used: points come from Z and the intrinsics, so
/// that every camera's frame convention is the same.
TofImage DecodeFotonicBzxy(std::span<const std::int16_t> pixels, int width, int height);

}  // namespace pilesafe::drivers
