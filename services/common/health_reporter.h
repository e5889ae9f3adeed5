#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "services/common/dds_node.h"

namespace pilesafe::services {

/// A service's counters, published on rt/pilesafe/health every period and once more, as
/// STOPPING, when it is destroyed. Thread-safe.
class HealthReporter {
 public:
  HealthReporter(DdsNode& node, std::string service, std::chrono::duration<double> period);
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  /// STARTING until called: the service's endpoints exist.
  void Ready();
  void Received();
  /// An input answered: `ok` false when its status was not OK (the service is DEGRADED until
  /// the next OK).
  void Answered(std::uint64_t scan_id, double processing_ms, bool ok, const std::string& detail);

  pilesafe_msgs::msg::Health Snapshot() const;

 private:
  void Publish();

  Writer<pilesafe_msgs::msg::HealthPubSubType> writer_;
  mutable std::mutex mutex_;
  pilesafe_msgs::msg::Health health_;
  std::chrono::duration<double> period_;
  std::condition_variable_any wake_;
  std::jthread thread_;
};

}  // namespace pilesafe::services
