// pilesafe-driver-sick-lms200: the actuated SICK LMS-200's sweeps on rt/pilesafe/sick_lms200/points.
#include "drivers/common/sensor_driver.h"
#include "drivers/common/sim_source.h"
#include "drivers/sick_lms200/lms200_source.h"

int main(int argc, char** argv) {
  return pilesafe::drivers::DriverMain(
      argc, argv, "sick-lms200", pilesafe::drivers::OpenLms200,
      "the LMS-200 on a serial line (\"device\": its port) speaking the LMS2xx telegram protocol, tilted by an "
      "actuator whose angle stream is on another (\"lms200.tilt_port\"); one cloud per sweep.",
      pilesafe::drivers::OpenSimSource);
}
