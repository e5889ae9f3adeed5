#include "services/common/health_reporter.h"

#include <fmt/format.h>

#include "services/common/convert.h"
#include "services/common/process.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

HealthReporter::HealthReporter(DdsNode& node, std::string service, std::chrono::duration<double> period,
                               std::chrono::duration<double> stuck_after)
    : writer_(node.CreateWriter<msg::HealthPubSubType>(topics::kHealth, profiles::kHealth)),
      period_(period),
      stuck_after_(stuck_after) {
  health_.service(std::move(service));
  health_.state(msg::Health_Constants::STARTING);
  health_.header().frame_id("world");
  health_.interface_version(msg::Health_Constants::INTERFACE_VERSION);
  health_.software_version(Version());
  thread_ = std::jthread([this](std::stop_token stop) {
    std::mutex wait_mutex;
    std::unique_lock lock(wait_mutex);
    while (!stop.stop_requested()) {
      Publish();
      wake_.wait_for(lock, stop, std::chrono::duration_cast<std::chrono::nanoseconds>(period_), [] { return false; });
    }
  });
}

HealthReporter::~HealthReporter() {
  thread_.request_stop();
  thread_.join();
  {
    std::lock_guard lock(mutex_);
    health_.state(msg::Health_Constants::STOPPING);
  }
  Publish();
}

void HealthReporter::Ready() {
  std::lock_guard lock(mutex_);
  health_.state(msg::Health_Constants::OK);
}

void HealthReporter::Received() {
  std::lock_guard lock(mutex_);
  health_.received(health_.received() + 1);
}

void HealthReporter::Working(std::uint64_t scan_id) {
  std::lock_guard lock(mutex_);
  working_ = std::pair(scan_id, std::chrono::steady_clock::now());
}

void HealthReporter::Answered(std::uint64_t scan_id, double processing_ms, bool ok, const std::string& detail) {
  std::lock_guard lock(mutex_);
  working_.reset();
  health_.last_scan_id(scan_id);
  health_.processing_time_ms(processing_ms);
  health_.published(health_.published() + 1);
  if (!ok) health_.rejected(health_.rejected() + 1);
  health_.state(ok ? msg::Health_Constants::OK : msg::Health_Constants::DEGRADED);
  health_.detail(detail);
}

msg::Health HealthReporter::Snapshot() const {
  msg::Health health;
  std::optional<std::pair<std::uint64_t, std::chrono::steady_clock::time_point>> working;
  {
    std::lock_guard lock(mutex_);
    health = health_;
    working = working_;
  }
  std::string detail = health.detail();
  const auto append = [&detail](const std::string& what) { detail += (detail.empty() ? "" : "; ") + what; };
  if (working) {
    const std::chrono::duration<double> busy = std::chrono::steady_clock::now() - working->second;
    if (busy > stuck_after_) {
      health.state(msg::Health_Constants::DEGRADED);
      append(fmt::format("stuck: working on scan {} for {:.1f} s", working->first, busy.count()));
    }
  }
  if (const auto n = MalformedSamples()) append(fmt::format("{} malformed samples dropped", n));
  if (const auto n = ListenerFailures()) append(fmt::format("{} samples whose handling failed", n));
  health.detail(detail);
  return health;
}

void HealthReporter::Publish() {
  msg::Health health = Snapshot();
  health.header().stamp(ToTime(Clock::now()));
  writer_.Publish(health);
}

}  // namespace pilesafe::services
