// pilesafe-support: objects/refined → support/graph, as its own process.
#include "services/common/process.h"
#include "services/support/support_service.h"

int main(int argc, char** argv) {
  using namespace pilesafe::services;
  struct Running {
    std::unique_ptr<DdsNode> node;
    std::unique_ptr<SupportService> support;
  };
  return ServiceMain(argc, argv, "pilesafe-support",
                     "pilesafe-support: contacts, ACT and SUPP relations of the refined objects "
                     "(rt/pilesafe/objects/refined -> rt/pilesafe/support/graph).",
                     [](const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger) {
                       auto running = std::make_unique<Running>();
                       running->node = std::make_unique<DdsNode>(config.dds, "pilesafe-support");
                       running->support = std::make_unique<SupportService>(*running->node, config, logger);
                       return running;
                     });
}
