// pilesafe-decision: support/graph → decision/candidates, as its own process.
#include "services/common/process.h"
#include "services/decision/decision_service.h"

int main(int argc, char** argv) {
  using namespace pilesafe::services;
  struct Running {
    std::unique_ptr<DdsNode> node;
    std::unique_ptr<DecisionService> decision;
  };
  return ServiceMain(argc, argv, "pilesafe-decision",
                     "pilesafe-decision: ranks the safe-to-remove objects of each support graph "
                     "(rt/pilesafe/support/graph -> rt/pilesafe/decision/candidates).",
                     [](const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger) {
                       auto running = std::make_unique<Running>();
                       running->node = std::make_unique<DdsNode>(config.dds, "pilesafe-decision");
                       running->decision = std::make_unique<DecisionService>(*running->node, config, logger);
                       return running;
                     });
}
