// pilesafe-support: objects/refined → support/graph, as its own process.
#include "services/common/process.h"
#include "services/support/support_service.h"

int main(int argc, char** argv) {
  return pilesafe::services::SingleServiceMain<pilesafe::services::SupportService>(
      argc, argv, "pilesafe-support",
      "pilesafe-support: contacts, ACT and SUPP relations of the refined objects "
      "(rt/pilesafe/objects/refined -> rt/pilesafe/support/graph).");
}
