// pilesafe-driver-fotonic: the Fotonic B70's point clouds on rt/pilesafe/fotonic/points.
#include "drivers/common/sensor_driver.h"
#include "drivers/common/sim_source.h"
#include "drivers/fotonic/fotonic_source.h"

int main(int argc, char** argv) {
  return pilesafe::drivers::DriverMain(argc, argv, "fotonic", pilesafe::drivers::OpenFotonic,
                                       "a Fotonic B70 through Fotonic's SDK (libfz_api.so, not in Debian: loaded at "
                                       "run time; \"camera.library\" names another file), \"device\" its path.",
                                       pilesafe::drivers::OpenSimSource);
}
