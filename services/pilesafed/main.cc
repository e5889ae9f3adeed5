// pilesafed: the detector, refiner, support and decision services in one process (the
// embedded default), sharing one DDS participant; the config chooses which run.
#include "services/common/process.h"
#include "services/decision/decision_service.h"
#include "services/detector/detector_service.h"
#include "services/refiner/refiner_service.h"
#include "services/support/support_service.h"

int main(int argc, char** argv) {
  using namespace pilesafe::services;
  struct Running {
    std::unique_ptr<DdsNode> node;
    std::unique_ptr<DetectorService> detector;
    std::unique_ptr<RefinerService> refiner;
    std::unique_ptr<SupportService> support;
    std::unique_ptr<DecisionService> decision;
  };
  return ServiceMain(
      argc, argv, "pilesafed",
      "pilesafed: the pilesafe services (detector, refiner, support, decision) in one process; each runs "
      "when its section's \"enabled\" is true (the default, but for the detector).",
      [](const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger) {
        auto running = std::make_unique<Running>();
        running->node = std::make_unique<DdsNode>(config.dds, "pilesafed");
        if (config.detector.enabled)
          running->detector = std::make_unique<DetectorService>(*running->node, config, logger);
        if (config.refiner.enabled) running->refiner = std::make_unique<RefinerService>(*running->node, config, logger);
        if (config.support.enabled) running->support = std::make_unique<SupportService>(*running->node, config, logger);
        if (config.decision.enabled) {
          running->decision = std::make_unique<DecisionService>(*running->node, config, logger);
        }
        logger->info("services: detector {}, refiner {}, support {}, decision {}",
                     config.detector.enabled ? "on" : "off", config.refiner.enabled ? "on" : "off",
                     config.support.enabled ? "on" : "off", config.decision.enabled ? "on" : "off");
        return running;
      });
}
