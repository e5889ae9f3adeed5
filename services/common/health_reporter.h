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
///
/// DEGRADED means a fault that lasts (docs/operations.md, "Health"), never one refused input:
///  - `refusals_degraded` answers in a row that were not OK;
///  - a Fault (a lost device), until the next OK answer;
///  - a worker stuck on one input for longer than `stuck_after`, until it answers.
class HealthReporter {
 public:
  HealthReporter(DdsNode& node, std::string service, std::chrono::duration<double> period,
                 std::chrono::duration<double> stuck_after = std::chrono::seconds(10), int refusals_degraded = 3);
  ~HealthReporter();
  HealthReporter(const HealthReporter&) = delete;
  HealthReporter& operator=(const HealthReporter&) = delete;

  /// STARTING until called: the service's endpoints exist.
  void Ready();
  void Received();
  /// Work on the input of `scan_id` begins.
  void Working(std::uint64_t scan_id);
  /// The worker waits for input again without having answered (a driver's frame loop that
  /// found no frame): it is not stuck.
  void Idle();
  /// An input answered: `ok` false when its status was not OK.
  void Answered(std::uint64_t scan_id, double processing_ms, bool ok, const std::string& detail);
  /// A fault of the service itself (a lost device): DEGRADED at once, until the next OK answer.
  void Fault(const std::string& detail);

  /// What the next publication says: the counters, a stuck worker, and the samples this
  /// process dropped as malformed (MalformedSamples, ListenerFailures) appended to the detail.
  pilesafe_msgs::msg::Health Snapshot() const;

  /// A description of a worker of this process stuck beyond its `stuck_after` ("decision:
  /// stuck: working on scan 9 for 12.0 s"), empty when none is. What the systemd watchdog
  /// asks before it is fed (services/common/systemd_notify.h).
  static std::string StuckWorkers();

 private:
  void Publish();
  /// "stuck: working on scan N for X s" when stuck, else empty.
  std::string Stuck() const;

  Writer<pilesafe_msgs::msg::HealthPubSubType> writer_;
  mutable std::mutex mutex_;
  pilesafe_msgs::msg::Health health_;
  std::chrono::duration<double> period_;
  std::chrono::duration<double> stuck_after_;
  int refusals_degraded_;
  int refusals_in_a_row_ = 0;
  std::optional<std::pair<std::uint64_t, std::chrono::steady_clock::time_point>> working_;  ///< scan, since
  std::condition_variable_any wake_;
  std::jthread thread_;
};

}  // namespace pilesafe::services
