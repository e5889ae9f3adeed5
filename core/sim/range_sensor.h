#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "core/scene/scene.h"

namespace pilesafe {

/// A simulated range sensor: rays from its origin, the first surface each meets, Gaussian
/// range noise. The sensor frame S is x forward, y left, z up; a pose X_WS places it.
struct RangeSensor {
  std::string name;
  int width = 0;       ///< rays per row (columns)
  int height = 0;      ///< rows
  double h_fov = 0.0;  ///< full horizontal field of view, radians
  double v_fov = 0.0;  ///< full vertical field of view (an actuated scanner: its tilt range), radians
  /// Pinhole rays (uniform on the image plane: Kinect, time-of-flight cameras), or rays
  /// uniform in azimuth and elevation (a scanning laser tilted by an actuator).
  bool spherical = false;
  double min_range = 0.0;  ///< metres; nearer surfaces give no return
  double max_range = 0.0;  ///< metres; farther surfaces give no return
  /// Range noise σ(r) = sigma_a + sigma_b·r² (metres; r in metres).
  double sigma_a = 0.0;
  double sigma_b = 0.0;
  bool has_intensity = false;  ///< amplitude / remission, ∝ cos(incidence) / r² here
};

/// The four sensors of the cell, with their nominal figures:
///  kinect       640 × 480, 57° × 43°, 0.5–4.5 m, σ = 1.5e-3 + 2.85e-3·r² m (Khoshelham & Elberink 2012)
///  sr4000       176 × 144, 43.6° × 34.6°, 0.1–5 m, σ = 4 mm (MESA datasheet, ~1 % of 5 m)
///  fotonic      160 × 120, 70° × 50°, 0.1–7 m, σ = 8 mm
///  sick_lms200  361 beams over 180° at 0.5° × 200 tilt steps over 60°, 0.1–8 m, σ = 10 mm
/// @throws InputError naming the four for any other name.
RangeSensor SensorByName(std::string_view name);

/// The default mounting: 1.5 m in front of the container's open end (x = +1.5 m), 1.6 m
/// above its floor, looking in (towards −x) and 20° down.
Pose DefaultSensorPose();

/// One scan, row-major (row 0 on top, column 0 on the left as the sensor looks).
struct RangeScan {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_S;  ///< metres, in the sensor frame; NaN where no return
  std::vector<float> intensity;           ///< 0 where the sensor gives none or no return
  std::vector<int> object;                ///< index into scene.objects of what each ray hit, or −1
  /// Per object: rays that hit it over rays that would hit it if nothing were in front of it
  /// (0 for objects out of view).
  std::vector<double> visible_fraction;
  int returns() const;
};

/// Casts the sensor's rays from X_WS into the scene's objects (static ones included).
/// The same seed gives the same scan.
RangeScan SimulateScan(const Scene& scene, const RangeSensor& sensor, const Pose& X_WS, std::uint64_t seed);

}  // namespace pilesafe
