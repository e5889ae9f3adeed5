// pilesafe-refiner: objects/detected → objects/refined, as its own process.
#include "services/common/process.h"
#include "services/refiner/refiner_service.h"

int main(int argc, char** argv) {
  using namespace pilesafe::services;
  struct Running {
    std::unique_ptr<DdsNode> node;
    std::unique_ptr<RefinerService> refiner;
  };
  return ServiceMain(argc, argv, "pilesafe-refiner",
                     "pilesafe-refiner: resolves inter-penetrations of detected objects (rt/pilesafe/objects/detected "
                     "-> rt/pilesafe/objects/refined).",
                     [](const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger) {
                       auto running = std::make_unique<Running>();
                       running->node = std::make_unique<DdsNode>(config.dds, "pilesafe-refiner");
                       running->refiner = std::make_unique<RefinerService>(*running->node, config, logger);
                       return running;
                     });
}
