#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>

/// The systemd service protocol (sd_notify(3)) for Type=notify units (docs/operations.md). Every
/// call is a no-op when the process was not started by systemd (NOTIFY_SOCKET unset).
namespace pilesafe::services {

/// READY=1 with a STATUS line: every endpoint of the process exists.
void NotifyReady(const std::string& status);
/// STOPPING=1: the process is shutting down.
void NotifyStopping();

/// Feeds the systemd watchdog (WATCHDOG=1) at a third of WatchdogSec, but only while no worker
/// of this process is stuck on one input (HealthReporter::StuckWorkers); while one is, the
/// watchdog goes hungry, STATUS says which, and systemd restarts the unit when WatchdogSec
/// passes. Does nothing when the unit has no watchdog. Stops feeding when destroyed.
class Watchdog {
 public:
  explicit Watchdog(std::shared_ptr<spdlog::logger> logger);
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  /// Whether systemd asked for a watchdog (WATCHDOG_USEC for this process).
  bool enabled() const { return interval_.count() > 0; }

 private:
  std::shared_ptr<spdlog::logger> logger_;
  std::chrono::microseconds interval_{0};
  std::jthread thread_;
};

}  // namespace pilesafe::services
