// pilesafe-driver-kinect: the Kinect's point clouds on rt/pilesafe/kinect/points.
#include "drivers/common/sensor_driver.h"
#include "drivers/common/sim_source.h"
#include "drivers/kinect/kinect_source.h"

int main(int argc, char** argv) {
  return pilesafe::drivers::DriverMain(argc, argv, "kinect", pilesafe::drivers::OpenKinect,
                                       "a Kinect on USB through libfreenect (\"device\": its index, default 0), "
                                       "registered depth with the device's intrinsics unless \"camera\" gives them.",
                                       pilesafe::drivers::OpenSimSource);
}
