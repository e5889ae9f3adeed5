#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "core/scene/scene.h"
#include "core/sensor/sensor_model.h"

namespace pilesafe {

/// Reflectivity (0..1) of an object's `surface`: carton 0.7, metal 0.5, rubber 0.05 (dark,
/// absorbing: tires lose returns, as the thesis observed), anything else 0.6. A return needs
/// signal: it is kept with probability 1 − exp(−s / 0.0125) for s = reflectivity·cos(incidence)
/// / r² (r in metres), so that dark rubber at 3 m loses about two returns in three.
double SurfaceReflectivity(std::string_view surface);

/// One scan, row-major (row 0 on top, column 0 on the left as the sensor looks).
struct RangeScan {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_S;  ///< metres, in the sensor frame; NaN where no return
  std::vector<float> intensity;           ///< the signal s above; 0 where the sensor gives none or no return
  /// Index into scene.objects of what each ray hit, or −1 (no return). A mixed pixel keeps
  /// the label of the surface its ray met, though its point floats between two surfaces.
  std::vector<int> object;
  /// Per object: rays that hit it over rays that would hit it if nothing were in front of it
  /// (0 for objects out of view).
  std::vector<double> visible_fraction;
  int returns() const;
};

/// Casts the sensor's rays from X_WS into the scene's objects (static ones included).
/// The same seed gives the same scan.
RangeScan SimulateScan(const Scene& scene, const RangeSensor& sensor, const Pose& X_WS, std::uint64_t seed);

}  // namespace pilesafe
