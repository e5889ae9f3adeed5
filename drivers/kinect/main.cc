// pilesafe-driver-kinect: the kinect's point clouds on rt/pilesafe/kinect/points.
#include "drivers/common/sensor_driver.h"

int main(int argc, char** argv) { return pilesafe::drivers::DriverMain(argc, argv, "kinect"); }
