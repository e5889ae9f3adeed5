// pilesafe-detector: <sensor>/points → objects/detected, as its own process.
#include "services/common/process.h"
#include "services/detector/detector_service.h"

int main(int argc, char** argv) {
  return pilesafe::services::SingleServiceMain<pilesafe::services::DetectorService>(
      argc, argv, "pilesafe-detector",
      "pilesafe-detector: boxes and cylinders from a sensor's point clouds (rt/pilesafe/<sensor>/points and "
      "/mounting -> rt/pilesafe/objects/detected).");
}
