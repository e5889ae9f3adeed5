#pragma once

#include <vector>

#include <Eigen/Core>

namespace pilesafe::drivers {

/// How the LMS-200 sits on its tilt actuator. Frames: the sensor frame S of the whole
/// actuated scanner (x forward, y left, z up, origin on the tilt axis); the scanner tilts
/// about S's y axis by the actuator angle (positive: nose down); its scan plane is its own
/// x–y plane, `offset_S` from the tilt axis (metres, in the untilted scanner).
struct TiltGeometry {
  double angle_range = 3.14159265358979323846;  ///< radians, the scan's field (100° or 180°)
  Eigen::Vector3d offset_S = Eigen::Vector3d::Zero();
};

/// One scan line: the actuator's angle when it was measured (radians, from its angle stream)
/// and its ranges (metres, NaN for no return), from the right end of the field to the left
/// as the LMS-200 sends them.
struct ScanLine {
  double tilt = 0.0;
  std::vector<float> ranges_m;
};

/// The mixed-measurement filter applied to actuated-laser data: a return whose range differs
/// from both neighbours on its line by more than `jump` (metres), in opposite directions,
/// lies between two surfaces — the beam fell on an edge — and is removed (set to NaN).
/// Returns how many were removed.
int RemoveMixedMeasurements(std::vector<float>* ranges_m, double jump = 0.05);

/// The 3-D cloud of a sweep, in S, one row per line (organised: lines × beams; NaN where
/// there was no return). Every row has the first line's number of beams: a line with another
/// count (a telegram of another variant, a corrupted count) becomes a row of no returns.
std::vector<Eigen::Vector3f> AssembleSweep(const std::vector<ScanLine>& lines, const TiltGeometry& geometry);

}  // namespace pilesafe::drivers
