#pragma once

#include "core/detect/detector.h"
#include "core/sensor/sensor_model.h"

namespace pilesafe {

/// The detector's range-noise model for one of the cell's sensors (docs/design.md,
/// "Detector"): the Kinect's noise grows with range squared (the defaults), the
/// time-of-flight cameras' and the laser's is their flat σ.
/// Either detector's settings (DetectorSettings, FpfhNdtSettings).
template <typename Settings>
void UseSensorNoise(const RangeSensor& sensor, Settings& settings) {
  if (sensor.model == RangeSensor::Model::kStructuredLight) return;
  settings.noise_sigma0 = sensor.sigma;
  settings.noise_sigma2 = 0.0;
}

}  // namespace pilesafe
