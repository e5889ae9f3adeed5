#pragma once

#include <memory>

#include <spdlog/logger.h>

#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"
#include "services/common/latest_input_worker.h"
#include "services/common/service_config.h"

namespace pilesafe::services {

/// objects/detected → objects/refined: resolves the inter-penetrations of each detection
/// (thesis chapter 4). An invalid detection is relayed with INVALID_INPUT and its reason; a
/// search that fails publishes its best state with success false (the support service then
/// finds what still penetrates). Runs until destroyed; destroy it before `node`.
class RefinerService {
 public:
  RefinerService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger);
  const HealthReporter& health() const { return health_; }

 private:
  void Process(pilesafe_msgs::msg::DetectedObjects&& input);

  std::shared_ptr<spdlog::logger> logger_;
  ServiceConfig::Refiner config_;
  HealthReporter health_;
  Writer<pilesafe_msgs::msg::RefinedObjectsPubSubType> writer_;
  LatestInputWorker<pilesafe_msgs::msg::DetectedObjects> worker_;
  std::unique_ptr<Subscription> subscription_;  // last: stops delivering first
};

}  // namespace pilesafe::services
