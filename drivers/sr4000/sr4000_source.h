#pragma once

#include <memory>

#include "drivers/common/frame_source.h"
#include "drivers/common/sensor_driver.h"

namespace pilesafe::drivers {

/// The SR-4000's device backend, through MESA's libmesasr loaded at run time (camera.library,
/// default libmesasr.so): distance, amplitude and confidence images (drivers/common/tof_frame.h),
/// filtered by `camera`'s thresholds, with the sensor's nominal intrinsics (43° × 34°,
/// 176 × 144) unless `camera` gives them. `device` is the camera's serial number (default 0:
/// the first on USB).
/// @throws DeviceError when the library is absent or no camera opens.
std::unique_ptr<FrameSource> OpenSr4000(const DriverConfig& config, const RangeSensor& sensor);

}  // namespace pilesafe::drivers
