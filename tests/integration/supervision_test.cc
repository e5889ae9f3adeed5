// What a supervisor sees of a pilesafe process: its health states (DEGRADED is a fault that lasts,
// docs/operations.md) and the systemd protocol (services/common/systemd_notify.h) against a real
// notify socket: the watchdog is fed while the workers answer and goes hungry, saying which, while
// one is stuck on an input.
#include "services/common/systemd_notify.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include "services/common/health_reporter.h"
#include "tests/integration/dds_test_helpers.h"
#include "tests/integration/notify_socket.h"

namespace pilesafe::test {
namespace {

// NOTIFY_SOCKET and the watchdog's period for this process, as systemd sets them.
class SystemdEnvironment {
 public:
  SystemdEnvironment(const NotifySocket& socket, std::chrono::microseconds watchdog) {
    setenv("NOTIFY_SOCKET", socket.path().c_str(), 1);
    setenv("WATCHDOG_USEC", std::to_string(watchdog.count()).c_str(), 1);
    setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  }
  ~SystemdEnvironment() {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
};

namespace msg = pilesafe_msgs::msg;

TEST(HealthTest, OneRefusedInputIsNotDegradedThreeInARowAre) {
  const auto config = LoopbackConfig(78);
  services::DdsNode node(config.dds, "test-health-states");
  services::HealthReporter health(node, "support", std::chrono::seconds(10));
  health.Ready();
  health.Answered(1, 5.0, false, "INVALID_INPUT: a NaN");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK) << "one refusal is the input's fault";
  health.Answered(2, 5.0, false, "INVALID_INPUT: a NaN");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK);
  health.Answered(3, 5.0, false, "INVALID_INPUT: a NaN");
  const msg::Health degraded = health.Snapshot();
  EXPECT_EQ(degraded.state(), msg::Health_Constants::DEGRADED);
  EXPECT_EQ(degraded.detail(), "3 inputs in a row not OK; last: INVALID_INPUT: a NaN");
  EXPECT_EQ(degraded.rejected(), 3u);
  health.Answered(4, 5.0, true, "");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK);
  health.Answered(5, 5.0, false, "STALE_INPUT");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK) << "the count starts again after an OK";
}

TEST(HealthTest, AFaultIsDegradedAtOnceUntilTheNextGoodAnswer) {
  const auto config = LoopbackConfig(78);
  services::DdsNode node(config.dds, "test-health-fault");
  services::HealthReporter health(node, "driver/kinect", std::chrono::seconds(10));
  health.Ready();
  health.Fault("lost (no frame for 1 s)");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::DEGRADED);
  EXPECT_EQ(health.Snapshot().detail(), "lost (no frame for 1 s)");
  health.Answered(1, 2.0, true, "ok");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK);
}

TEST(SystemdNotifyTest, ReadyAndStoppingReachTheNotifySocket) {
  NotifySocket socket(std::filesystem::temp_directory_path() / fmt::format("pilesafe_notify_{}", getpid()));
  SystemdEnvironment environment(socket, std::chrono::seconds(0));
  services::NotifyReady("running on DDS domain 77");
  const auto ready = socket.Receive(1s);
  ASSERT_TRUE(ready);
  EXPECT_NE(ready->find("READY=1"), std::string::npos);
  EXPECT_NE(ready->find("STATUS=running on DDS domain 77"), std::string::npos);
  services::NotifyStopping();
  const auto stopping = socket.Receive(1s);
  ASSERT_TRUE(stopping);
  EXPECT_NE(stopping->find("STOPPING=1"), std::string::npos);
}

TEST(SystemdNotifyTest, TheWatchdogIsFedOnlyWhileNoWorkerIsStuck) {
  NotifySocket socket(std::filesystem::temp_directory_path() / fmt::format("pilesafe_watchdog_{}", getpid()));
  SystemdEnvironment environment(socket, std::chrono::milliseconds(150));  // fed every 50 ms
  const auto config = LoopbackConfig(77);
  services::DdsNode node(config.dds, "test-watchdog");
  services::HealthReporter health(node, "decision", std::chrono::seconds(10), std::chrono::milliseconds(100));
  health.Ready();
  services::Watchdog watchdog(spdlog::default_logger());
  ASSERT_TRUE(watchdog.enabled());
  ASSERT_TRUE(socket.WaitFor("WATCHDOG=1", 2s)) << "fed while idle";

  health.Working(7);
  const auto hungry = socket.WaitFor("STATUS=decision: stuck: working on scan 7", 2s);
  ASSERT_TRUE(hungry) << "the stuck worker is named";
  EXPECT_EQ(hungry->find("WATCHDOG=1"), std::string::npos);
  // Ten feeding periods pass without a WATCHDOG=1.
  const auto end = std::chrono::steady_clock::now() + 500ms;
  while (std::chrono::steady_clock::now() < end) {
    const auto message = socket.Receive(50ms);
    if (message) {
      EXPECT_EQ(message->find("WATCHDOG=1"), std::string::npos) << *message;
    }
  }

  health.Answered(7, 600.0, true, "");
  EXPECT_TRUE(socket.WaitFor("WATCHDOG=1", 2s)) << "fed again once the worker answers";
  EXPECT_TRUE(services::HealthReporter::StuckWorkers().empty());
}

TEST(SystemdNotifyTest, WithoutSystemdNothingIsSentAndNoWatchdogRuns) {
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  services::NotifyReady("running");  // no socket: a no-op, not an error
  services::Watchdog watchdog(spdlog::default_logger());
  EXPECT_FALSE(watchdog.enabled());
}

}  // namespace
}  // namespace pilesafe::test
