// pilesafe-driver-sick-lms200: the actuated SICK LMS-200's point clouds on rt/pilesafe/sick_lms200/points.
#include "drivers/common/sensor_driver.h"

int main(int argc, char** argv) { return pilesafe::drivers::DriverMain(argc, argv, "sick-lms200"); }
