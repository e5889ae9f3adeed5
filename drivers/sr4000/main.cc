// pilesafe-driver-sr4000: the SwissRanger SR-4000's point clouds on rt/pilesafe/sr4000/points.
#include "drivers/common/sensor_driver.h"
#include "drivers/common/sim_source.h"
#include "drivers/sr4000/sr4000_source.h"

int main(int argc, char** argv) {
  return pilesafe::drivers::DriverMain(argc, argv, "sr4000", pilesafe::drivers::OpenSr4000,
                                       "an SR-4000 on USB through MESA's libmesasr (not in Debian: loaded at run "
                                       "time; \"camera.library\" names another file), \"device\" its serial number.",
                                       pilesafe::drivers::OpenSimSource);
}
