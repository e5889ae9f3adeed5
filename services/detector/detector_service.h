#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include <spdlog/logger.h>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"
#include "services/common/latest_input_worker.h"
#include "services/common/service_config.h"

namespace pilesafe::services {

/// <sensor>/points + <sensor>/mounting → objects/detected: pilesafe's detector
/// (docs/design.md, "Detector") on the newest cloud of detector.sensor, moved into the world
/// frame by the sensor's latched mounting. Each detection gets the next scan id (from 1, per
/// process), the cloud's stamp, the container's static objects and complete: false. A cloud
/// that cannot be read (fields, sizes, limits) or arrives before any mounting is refused by
/// name in the log and the health, and the service goes on. Destroy it before `node`.
class DetectorService {
 public:
  DetectorService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger);
  const HealthReporter& health() const { return health_; }

 private:
  void Process(sensor_msgs::msg::PointCloud2&& cloud);

  std::shared_ptr<spdlog::logger> logger_;
  ServiceConfig::Detector config_;
  DetectorSettings settings_;
  HealthReporter health_;
  Writer<pilesafe_msgs::msg::DetectedObjectsPubSubType> writer_;
  std::mutex mounting_mutex_;
  std::optional<Pose> mounting_;
  std::uint64_t next_scan_id_ = 1;
  LatestInputWorker<sensor_msgs::msg::PointCloud2> worker_;
  std::unique_ptr<Subscription> mounting_subscription_;
  std::unique_ptr<Subscription> cloud_subscription_;  // last: stops delivering first
};

}  // namespace pilesafe::services
