#pragma once

#include <memory>

#include "drivers/common/frame_source.h"
#include "drivers/common/sensor_driver.h"

namespace pilesafe::drivers {

/// The Fotonic B70's device backend, through Fotonic's fz_api loaded at run time
/// (camera.library, default libfz_api.so): B, Z, X, Y frames (drivers/common/tof_frame.h),
/// filtered by `camera`'s thresholds, with the sensor's nominal intrinsics (70° × 50°,
/// 160 × 120) unless `camera` gives them. `device` is the camera's path as the SDK enumerates
/// it (default: the first camera found). Frame-counter gaps count as dropped frames.
/// @throws DeviceError when the library is absent or no camera opens.
std::unique_ptr<FrameSource> OpenFotonic(const DriverConfig& config, const RangeSensor& sensor);

}  // namespace pilesafe::drivers
