// pilesafe-driver-sr4000: the sr4000's point clouds on rt/pilesafe/sr4000/points.
#include "drivers/common/sensor_driver.h"

int main(int argc, char** argv) { return pilesafe::drivers::DriverMain(argc, argv, "sr4000"); }
