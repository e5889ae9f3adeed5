// pilesafe-driver-fotonic: the fotonic's point clouds on rt/pilesafe/fotonic/points.
#include "drivers/common/sensor_driver.h"

int main(int argc, char** argv) { return pilesafe::drivers::DriverMain(argc, argv, "fotonic"); }
