#include "core/sensor/sensor_model.h"

#include <numbers>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace pilesafe {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

RangeSensor SensorByName(std::string_view name) {
  using M = RangeSensor::Model;
  if (name == "kinect") {
    return {"kinect", 640, 480, 57 * kDeg, 43 * kDeg, false, 0.4, 3.5, 30, M::kStructuredLight, 0.0, 0.0, false};
  }
  if (name == "sr4000") {
    return {"sr4000", 176, 144, 43 * kDeg, 34 * kDeg, false, 0.1, 5.0, 35, M::kTimeOfFlight, 0.01, 0.0, true};
  }
  if (name == "fotonic") {
    return {"fotonic", 160, 120, 70 * kDeg, 50 * kDeg, false, 0.1, 7.0, 25, M::kTimeOfFlight, 0.01, 0.0, true};
  }
  if (name == "sick_lms200") {
    return {"sick_lms200", 181, 850, 180 * kDeg, 45 * kDeg, true, 0.1, 8.0, 0.1, M::kLaser, 0.005, 0.015, true};
  }
  throw InputError(fmt::format("unknown sensor \"{}\": expected kinect, sr4000, fotonic or sick_lms200", name));
}

Pose DefaultSensorPose() {
  Pose X_WS;
  X_WS.p_WB = Eigen::Vector3d(1.5, 0.0, 1.6);
  // Yaw 180° (look towards −x), then pitch 20° down about the sensor's own y axis.
  X_WS.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ())) *
              Eigen::Quaterniond(Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitY()));
  return X_WS;
}

std::vector<Eigen::Vector3f> ScanPointsInWorld(const std::vector<Eigen::Vector3f>& points_S, const Pose& X_WS) {
  const Eigen::Isometry3f X = X_WS.ToIsometry().cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(points_S.size());
  for (const auto& p : points_S) out.push_back(p.allFinite() ? Eigen::Vector3f(X * p) : p);
  return out;
}

}  // namespace pilesafe
