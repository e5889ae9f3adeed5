#include "services/common/systemd_notify.h"

#include <condition_variable>
#include <mutex>

#include <systemd/sd-daemon.h>

#include "services/common/health_reporter.h"

namespace pilesafe::services {

void NotifyReady(const std::string& status) { sd_notify(0, ("READY=1\nSTATUS=" + status).c_str()); }

void NotifyStopping() { sd_notify(0, "STOPPING=1\nSTATUS=stopping"); }

Watchdog::Watchdog(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return;
  interval_ = std::chrono::microseconds(usec / 3);
  logger_->info("systemd watchdog: fed every {:.1f} s while no worker is stuck", interval_.count() / 1e6);
  thread_ = std::jthread([this](std::stop_token stop) {
    std::mutex mutex;
    std::unique_lock lock(mutex);
    std::condition_variable_any wake;
    bool hungry = false;
    while (!stop.stop_requested()) {
      const std::string stuck = HealthReporter::StuckWorkers();
      if (stuck.empty()) {
        sd_notify(0, hungry ? "WATCHDOG=1\nSTATUS=running" : "WATCHDOG=1");
        if (hungry) logger_->info("systemd watchdog fed again: no worker is stuck");
        hungry = false;
      } else if (!hungry) {
        sd_notify(0, ("STATUS=" + stuck).c_str());
        logger_->error("systemd watchdog no longer fed: {}", stuck);
        hungry = true;
      }
      wake.wait_for(lock, stop, interval_, [] { return false; });
    }
  });
}

Watchdog::~Watchdog() = default;

}  // namespace pilesafe::services
