// pilesafe-refiner: objects/detected → objects/refined, as its own process.
#include "services/common/process.h"
#include "services/refiner/refiner_service.h"

int main(int argc, char** argv) {
  return pilesafe::services::SingleServiceMain<pilesafe::services::RefinerService>(
      argc, argv, "pilesafe-refiner",
      "pilesafe-refiner: resolves inter-penetrations of detected objects (rt/pilesafe/objects/detected "
      "-> rt/pilesafe/objects/refined).");
}
