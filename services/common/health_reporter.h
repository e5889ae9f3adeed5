#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "services/common/dds_node.h"

namespace pilesafe::services {

/// A service's counters, published on rt/pilesafe/health every period and once more, as
/// STOPPING, when it is destroyed. Thread-safe.
class HealthReporter {
 public:
  /// A service that works on one input for longer than `stuck_after` is reported DEGRADED
  /// ("stuck") until it answers.
  HealthReporter(DdsNode& node, std::string service, std::chrono::duration<double> period,
                 std::chrono::duration<double> stuck_after = std::chrono::seconds(10));
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  /// STARTING until called: the service's endpoints exist.
  void Ready();
  void Received();
  /// Work on the input of `scan_id` begins.
  void Working(std::uint64_t scan_id);
  /// An input answered: `ok` false when its status was not OK (the service is DEGRADED until
  /// the next OK).
  void Answered(std::uint64_t scan_id, double processing_ms, bool ok, const std::string& detail);

  /// What the next publication says: the counters, a stuck worker, and the samples this
  /// process dropped as malformed (MalformedSamples, ListenerFailures) appended to the detail.
  pilesafe_msgs::msg::Health Snapshot() const;

 private:
  void Publish();

  Writer<pilesafe_msgs::msg::HealthPubSubType> writer_;
  mutable std::mutex mutex_;
  pilesafe_msgs::msg::Health health_;
  std::chrono::duration<double> period_;
  std::chrono::duration<double> stuck_after_;
  std::optional<std::pair<std::uint64_t, std::chrono::steady_clock::time_point>> working_;  ///< scan, since
  std::condition_variable_any wake_;
  std::jthread thread_;
};

}  // namespace pilesafe::services
