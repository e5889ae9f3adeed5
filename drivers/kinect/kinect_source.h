#pragma once

#include <memory>

#include "drivers/common/frame_source.h"
#include "drivers/common/sensor_driver.h"

namespace pilesafe::drivers {

/// The Kinect's device backend, through libfreenect: depth frames registered to the colour
/// camera (FREENECT_DEPTH_REGISTERED, millimetres, 640 × 480, 30 Hz), turned into points with
/// the device's intrinsics — focal length from its factory zero-plane data, f = reference
/// distance / (2 · reference pixel size), principal point at the image centre — or those of
/// `camera` where the config gives them. `device` is the USB index (default 0).
/// @throws DeviceError when libfreenect finds no Kinect or cannot start its depth stream.
std::unique_ptr<FrameSource> OpenKinect(const DriverConfig& config, const RangeSensor& sensor);

}  // namespace pilesafe::drivers
