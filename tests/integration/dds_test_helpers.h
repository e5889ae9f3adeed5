#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/io/scene_io.h"
#include "pilesafe_msgs/msg/CellEvent.h"
#include "services/common/convert.h"
#include "services/common/dds_node.h"
#include "services/common/process.h"
#include "services/common/service_config.h"

/// Helpers for tests over real Fast DDS: every test passes its own domain id and uses the
/// loopback profile (shared memory + UDP on 127.0.0.1 only). Test domains are 1–100 (and
/// not 42, the demo's): a domain's discovery port is 7400 + 250·d, and from d = 102 on it
/// lies in Linux's ephemeral port range (32768–60999), where any socket on the machine may
/// already hold it and the domain never discovers anything (ServicesTest failed so once).
inline bool IsSafeTestDomain(int domain) { return domain >= 1 && domain <= 100 && domain != 42; }
namespace pilesafe::test {

using namespace std::chrono_literals;

/// The tests' loopback profile: shared memory and UDP on 127.0.0.1, but UDP alone under
/// ThreadSanitizer, which cannot follow the synchronisation inside shared-memory segments
/// between processes (tests/sanitizers/README.md). The release and ASan suites run both.
#if defined(__SANITIZE_THREAD__)
inline constexpr const char* kLoopbackProfile = "pilesafe_loopback_udp";
#else
inline constexpr const char* kLoopbackProfile = "pilesafe_loopback";
#endif

/// A service config on `domain` with kLoopbackProfile; `sections` adds JSON members
/// (e.g. R"("decision": {"max_age_s": 1})").
inline services::ServiceConfig LoopbackConfig(int domain, const std::string& sections = "") {
  if (!IsSafeTestDomain(domain))
    throw std::invalid_argument(fmt::format("test domain {} is not in 1–100 (or is 42)", domain));
  const std::string json = fmt::format(
      R"({{"dds": {{"domain_id": {}, "participant_profile": "{}"}}, "log_level": "warn",
           "health_period_s": 0.2{}{}}})",
      domain, kLoopbackProfile, sections.empty() ? "" : ", ", sections);
  return services::ParseServiceConfig(json, "test config", ".");
}

/// Every message of one topic, as it arrives.
template <class PubSubType>
class Inbox {
 public:
  using Message = typename PubSubType::type;
  Inbox(services::DdsNode& node, const std::string& topic, const std::string& profile)
      : subscription_(node.Subscribe<PubSubType>(topic, profile, [this](Message&& m) {
          std::lock_guard lock(mutex_);
          messages_.push_back(std::move(m));
          arrived_.notify_all();
        })) {}

  /// Waits up to `timeout` for a message that satisfies `accept`; returns a copy of it.
  std::optional<Message> WaitFor(std::function<bool(const Message&)> accept, std::chrono::milliseconds timeout = 10s) {
    std::unique_lock lock(mutex_);
    std::optional<Message> found;
    arrived_.wait_for(lock, timeout, [&] {
      for (const auto& m : messages_) {
        if (accept(m)) {
          found = m;
          return true;
        }
      }
      return false;
    });
    return found;
  }

  std::vector<Message> messages() const {
    std::lock_guard lock(mutex_);
    return messages_;
  }
  int matched() const { return subscription_->matched(); }
  void Clear() {
    std::lock_guard lock(mutex_);
    messages_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<Message> messages_;
  std::unique_ptr<services::Subscription> subscription_;  // last: stops delivering first
};

/// Waits until `matched()` reaches `count` (discovery), up to `timeout`.
template <class F>
bool WaitMatched(F matched, int count = 1, std::chrono::milliseconds timeout = 10s) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (matched() < count) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

/// A cell event of `kind` about `object` of scan `scan_id`, stamped now.
inline pilesafe_msgs::msg::CellEvent CellEventMsg(std::uint8_t kind, const std::string& object, std::uint64_t scan_id) {
  pilesafe_msgs::msg::CellEvent event;
  event.header().stamp(services::ToTime(services::Clock::now()));
  event.kind(kind);
  event.object_id(object);
  event.scan_id(scan_id);
  return event;
}

inline Scene ReadTestScene(const std::string& name) {
  return ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/" + name);
}

}  // namespace pilesafe::test
