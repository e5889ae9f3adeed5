// pilesafe-decision: support/graph → decision/candidates, as its own process.
#include "services/common/process.h"
#include "services/decision/decision_service.h"

int main(int argc, char** argv) {
  return pilesafe::services::SingleServiceMain<pilesafe::services::DecisionService>(
      argc, argv, "pilesafe-decision",
      "pilesafe-decision: ranks the safe-to-remove objects of each support graph "
      "(rt/pilesafe/support/graph -> rt/pilesafe/decision/candidates).");
}
