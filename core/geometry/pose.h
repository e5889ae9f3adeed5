#pragma once

#include <Eigen/Geometry>

namespace pilesafe {

/// Pose X_WB of a body frame B in the world frame W: position of B's origin in W and the
/// unit quaternion that rotates B's axes into W's. Metres.
struct Pose {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();

  Eigen::Isometry3d ToIsometry() const {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = q_WB.toRotationMatrix();
    X_WB.translation() = p_WB;
    return X_WB;
  }

  bool operator==(const Pose& other) const { return p_WB == other.p_WB && q_WB.coeffs() == other.q_WB.coeffs(); }
};

/// The rotation of roll, then pitch, then yaw (radians) about the fixed x, y, z axes
/// (docs/design.md's Euler convention): Rz(yaw)·Ry(pitch)·Rx(roll).
inline Eigen::Quaterniond RollPitchYaw(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace pilesafe
