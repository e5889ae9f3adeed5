#include "services/common/health_reporter.h"

#include <algorithm>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "services/common/convert.h"
#include "services/common/process.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

namespace {
// Every HealthReporter of this process, for StuckWorkers.
std::mutex registry_mutex;
std::vector<const HealthReporter*> registry;
}  // namespace

HealthReporter::HealthReporter(DdsNode& node, std::string service, std::chrono::duration<double> period,
                               std::chrono::duration<double> stuck_after, int refusals_degraded)
    : writer_(node.CreateWriter<msg::HealthPubSubType>(topics::kHealth, profiles::kHealth)),
      period_(period),
      stuck_after_(stuck_after),
      refusals_degraded_(refusals_degraded) {
  health_.service(std::move(service));
  health_.state(msg::Health_Constants::STARTING);
  health_.header().frame_id("world");
  health_.interface_version(msg::Health_Constants::INTERFACE_VERSION);
  health_.software_version(Version());
  {
    std::lock_guard lock(registry_mutex);
    registry.push_back(this);
  }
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
  {
    std::lock_guard lock(registry_mutex);
    registry.erase(std::find(registry.begin(), registry.end(), this));
  }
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

void HealthReporter::Idle() {
  std::lock_guard lock(mutex_);
  working_.reset();
}

void HealthReporter::Answered(std::uint64_t scan_id, double processing_ms, bool ok, const std::string& detail) {
  std::lock_guard lock(mutex_);
  working_.reset();
  health_.last_scan_id(scan_id);
  health_.processing_time_ms(processing_ms);
  health_.published(health_.published() + 1);
  if (!ok) health_.rejected(health_.rejected() + 1);
  refusals_in_a_row_ = ok ? 0 : refusals_in_a_row_ + 1;
  if (ok) {
    health_.state(msg::Health_Constants::OK);
  } else if (refusals_in_a_row_ >= refusals_degraded_) {
    health_.state(msg::Health_Constants::DEGRADED);
  }
  health_.detail(ok || refusals_in_a_row_ < refusals_degraded_
                     ? detail
                     : fmt::format("{} inputs in a row not OK; last: {}", refusals_in_a_row_, detail));
}

void HealthReporter::Fault(const std::string& detail) {
  std::lock_guard lock(mutex_);
  working_.reset();
  health_.state(msg::Health_Constants::DEGRADED);
  health_.detail(detail);
}

std::string HealthReporter::Stuck() const {
  std::lock_guard lock(mutex_);
  if (!working_) return "";
  const std::chrono::duration<double> busy = std::chrono::steady_clock::now() - working_->second;
  if (busy <= stuck_after_) return "";
  return fmt::format("stuck: working on scan {} for {:.1f} s", working_->first, busy.count());
}

std::string HealthReporter::StuckWorkers() {
  std::lock_guard lock(registry_mutex);
  std::vector<std::string> stuck;
  for (const HealthReporter* reporter : registry) {
    if (std::string why = reporter->Stuck(); !why.empty()) {
      std::lock_guard service_lock(reporter->mutex_);
      stuck.push_back(reporter->health_.service() + ": " + why);
    }
  }
  return fmt::format("{}", fmt::join(stuck, "; "));
}

msg::Health HealthReporter::Snapshot() const {
  msg::Health health;
  {
    std::lock_guard lock(mutex_);
    health = health_;
  }
  std::string detail = health.detail();
  const auto append = [&detail](const std::string& what) { detail += (detail.empty() ? "" : "; ") + what; };
  if (const std::string stuck = Stuck(); !stuck.empty()) {
    health.state(msg::Health_Constants::DEGRADED);
    append(stuck);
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
