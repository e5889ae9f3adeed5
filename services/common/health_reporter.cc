#include "services/common/health_reporter.h"

#include "services/common/convert.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

HealthReporter::HealthReporter(DdsNode& node, std::string service, std::chrono::duration<double> period)
    : writer_(node.CreateWriter<msg::HealthPubSubType>(topics::kHealth, profiles::kHealth)), period_(period) {
  health_.service(std::move(service));
  health_.state(msg::Health_Constants::STARTING);
  health_.header().frame_id("world");
  health_.interface_version(msg::Health_Constants::INTERFACE_VERSION);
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

void HealthReporter::Answered(std::uint64_t scan_id, double processing_ms, bool ok, const std::string& detail) {
  std::lock_guard lock(mutex_);
  health_.last_scan_id(scan_id);
  health_.processing_time_ms(processing_ms);
  health_.published(health_.published() + 1);
  if (!ok) health_.rejected(health_.rejected() + 1);
  health_.state(ok ? msg::Health_Constants::OK : msg::Health_Constants::DEGRADED);
  health_.detail(detail);
}

msg::Health HealthReporter::Snapshot() const {
  std::lock_guard lock(mutex_);
  return health_;
}

void HealthReporter::Publish() {
  msg::Health health = Snapshot();
  health.header().stamp(ToTime(Clock::now()));
  writer_.Publish(health);
}

}  // namespace pilesafe::services
