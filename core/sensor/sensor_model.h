#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"

/// The cell's range sensors as models: geometry and error, no simulation (core/sim casts rays
/// with them). Frames: a sensor frame S is x forward, y left, z up; X_WS places it in the world.
namespace pilesafe {

/// A range sensor of the cell: its rays, range limits and published error model (what the
/// detector's noise model and the simulator both use). The sensor frame S is x forward, y left, z up; a pose X_WS
/// places it.
struct RangeSensor {
  /// How ranges go wrong.
  enum class Model {
    /// Structured light: axial (depth) noise σ_z = 0.0012 + 0.0019·(z − 0.4)² m (Nguyen et
    /// al. 2012) and depth quantised in steps of 2.85e-3·z² m (disparity, Khoshelham &
    /// Elberink 2012).
    kStructuredLight,
    /// Time of flight: Gaussian range noise σ, mixed pixels at depth edges.
    kTimeOfFlight,
    /// Scanning laser: a systematic range error drawn once per scan within ±bias, Gaussian
    /// noise σ, mixed measurements at edges.
    kLaser,
  };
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
  double frame_rate_hz = 0.0;
  Model model = Model::kTimeOfFlight;
  double sigma = 0.0;          ///< random range error, metres (time of flight, laser)
  double bias = 0.0;           ///< bound of the systematic range error, metres (laser)
  bool has_intensity = false;  ///< amplitude / remission
};

/// The four sensors of the cell with the properties of thesis Table 3.1:
///  kinect       57° × 43°, 640 × 480, 0.4–3.5 m, 30 Hz, structured light
///  sr4000       43° × 34°, 176 × 144, 0.1–5 m, 35 Hz, time of flight, σ = 1 cm
///  fotonic      70° × 50°, 160 × 120, 0.1–7 m, 25 Hz, time of flight, σ = 1 cm
///  sick_lms200  180° × 45°, 181 beams × 850 tilt steps, 0.1–8 m, 0.1 Hz, laser, ±15 mm
///               systematic and σ = 5 mm random
/// @throws InputError naming the four for any other name.
RangeSensor SensorByName(std::string_view name);

/// The default mounting: 1.5 m in front of the container's open end (x = +1.5 m), 1.6 m
/// above its floor, looking in (towards −x) and 20° down.
Pose DefaultSensorPose();

/// The world-frame points of a scan taken from X_WS (NaN where no return stays NaN).
std::vector<Eigen::Vector3f> ScanPointsInWorld(const std::vector<Eigen::Vector3f>& points_S, const Pose& X_WS);

}  // namespace pilesafe
