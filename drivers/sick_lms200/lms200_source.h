#pragma once

#include <memory>

#include "drivers/common/frame_source.h"
#include "drivers/common/sensor_driver.h"

namespace pilesafe::drivers {

/// The actuated LMS-200's device backend: scans from the laser (DriverConfig::device, the
/// LMS2xx protocol at `lms200.baud`), each paired with the tilt actuator's latest angle
/// (`lms200.tilt_port`), filtered for mixed measurements, and gathered into one frame per
/// sweep: a sweep ends where the tilt turns back. Rows run from the highest line (least
/// tilt) down, columns from the left end of the field to the right, as the sensor looks.
/// @throws DeviceError when either device cannot be opened or answers; InputError when the
/// laser's port or the actuator's is not configured.
std::unique_ptr<FrameSource> OpenLms200(const DriverConfig& config, const RangeSensor& sensor);

}  // namespace pilesafe::drivers
