#pragma once

#include <memory>

#include "drivers/common/sensor_driver.h"

/// The simulated backend of every driver ("backend": "sim"): a library of its own, so that the
/// driver framework and the device backends do not link the simulator (docs/design.md,
/// "Layers"); each driver program links it, because any driver config may ask for it.
namespace pilesafe::drivers {

/// Ray-casts the config's scene file, or with `cell` the simulated cell's latest true scene
/// (rt/pilesafe/cell/truth, read through `node`), at `rate_hz`; a frame that could not be taken
/// on time is dropped. A true scene that cannot be ray-cast is refused by name and the last good
/// one kept. @throws InputError when the scene file cannot be read.
std::unique_ptr<FrameSource> OpenSimSource(services::DdsNode& node, const DriverConfig& config,
                                           const RangeSensor& sensor);

}  // namespace pilesafe::drivers
