#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <spdlog/logger.h>
#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "core/learn/support_classifier.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/convert.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"
#include "services/common/latest_input_worker.h"
#include "services/common/service_config.h"

namespace pilesafe::services {

/// objects/refined (or objects/detected with refinement off) → support/graph. A complete
/// detection gets contacts, ACT and SUPP (thesis §5.2); objects still penetrating by more than
/// ε give INCONSISTENT_INPUT. An incomplete one gets the configured classifier's support
/// probabilities (ICSO, §5.3) from the reference sensor's cloud of the same scan (same stamp;
/// else the newest within 0.5 s of it, waited for up to support.cloud_wait_s), placed in the
/// world by the sensor's mounting topic; without a classifier, cloud or mounting it is
/// INVALID_INPUT saying which. A non-OK input status is relayed. Destroy it before `node`.
class SupportService {
 public:
  SupportService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger);
  const HealthReporter& health() const { return health_; }
  /// Readers matched on support/graph (the decision services listening).
  int graph_readers() const { return writer_.matched(); }
  /// Points of the latest reference cloud received (0 before the first).
  std::uint64_t latest_cloud_points() const;
  /// Whether the reference sensor's mounting has been received.
  bool has_mounting() const;

 private:
  struct Cloud {
    Clock::time_point stamp;
    sensor_msgs::msg::PointCloud2 message;
  };
  /// The reference cloud for a detection stamped `stamp`, in the world frame, waiting for it
  /// up to the configured time; or a message saying what is missing.
  std::variant<std::vector<Eigen::Vector3f>, std::string> CloudFor(Clock::time_point stamp);
  using Input = std::variant<pilesafe_msgs::msg::RefinedObjects, pilesafe_msgs::msg::DetectedObjects>;
  void Process(Input&& input);

  std::shared_ptr<spdlog::logger> logger_;
  HealthReporter health_;
  Writer<pilesafe_msgs::msg::SupportGraphPubSubType> writer_;
  std::string reference_sensor_;
  std::chrono::duration<double> cloud_wait_;
  CsoSettings cso_;
  std::optional<SupportClassifier> classifier_;
  mutable std::mutex cloud_mutex_;
  std::condition_variable cloud_arrived_;
  std::deque<Cloud> clouds_;  // the latest few, oldest first
  std::optional<Pose> mounting_;
  LatestInputWorker<Input> worker_;
  std::unique_ptr<Subscription> objects_;  // last: stop delivering first
  std::unique_ptr<Subscription> cloud_;
  std::unique_ptr<Subscription> mounting_subscription_;
};

}  // namespace pilesafe::services
