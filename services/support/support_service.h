#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <variant>

#include <spdlog/logger.h>

#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"
#include "services/common/latest_input_worker.h"
#include "services/common/service_config.h"

namespace pilesafe::services {

/// objects/refined (or objects/detected with refinement off) → support/graph: contacts, ACT
/// and SUPP with the complete set of objects (thesis §5.2). A non-OK input status is relayed;
/// objects still penetrating by more than ε give INCONSISTENT_INPUT. Keeps the latest cloud of
/// the reference sensor for the incomplete-set analysis (ICSO), which needs a trained model
/// this build does not have: incomplete detections give INVALID_INPUT saying so.
/// Destroy it before `node`.
class SupportService {
 public:
  SupportService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger);
  const HealthReporter& health() const { return health_; }
  /// Readers matched on support/graph (the decision services listening).
  int graph_readers() const { return writer_.matched(); }
  /// Points of the latest reference cloud received (0 before the first).
  std::uint64_t latest_cloud_points() const;

 private:
  using Input = std::variant<pilesafe_msgs::msg::RefinedObjects, pilesafe_msgs::msg::DetectedObjects>;
  void Process(Input&& input);

  std::shared_ptr<spdlog::logger> logger_;
  HealthReporter health_;
  Writer<pilesafe_msgs::msg::SupportGraphPubSubType> writer_;
  mutable std::mutex cloud_mutex_;
  std::uint64_t cloud_points_ = 0;
  LatestInputWorker<Input> worker_;
  std::unique_ptr<Subscription> objects_;  // last: stop delivering first
  std::unique_ptr<Subscription> cloud_;
};

}  // namespace pilesafe::services
