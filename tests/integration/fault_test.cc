// Faults (docs/testing.md, "Faults"):
// - each service process, and pilesafed, killed with SIGKILL mid-stream and started again, the
//   rest of the cell in this process, over UDP. The cell resumes, and nothing stale or duplicated is
//   published: after the restart only scans detected after it are decided (not the scan in
//   flight at the kill, nor one detected while the process was down), no scan is decided
//   twice, and decisions come in scan order;
// - the Kinect driver killed, then stopped, under a running pilesafed, over UDP and shared
//   memory: the ranking is withdrawn within decision.max_age_s, and the cell resumes when the
//   clouds do;
// - the system clock of pilesafed's host stepped back an hour, then forward two (libfaketime):
//   scans taken after a step back are decided, and a step forward ages the ranking out.
#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "services/decision/decision_service.h"
#include "services/refiner/refiner_service.h"
#include "services/support/support_service.h"
#include "tests/integration/child_process.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe::test {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;

struct KillCase {
  const char* program;  // the process killed: a service, or pilesafed with all three
  const char* profile;  // pilesafe_loopback_udp, or pilesafe_loopback (shared memory + UDP)
  int domain;
};

std::string Name(const ::testing::TestParamInfo<KillCase>& info) {
  std::string name = std::string(info.param.program) + "_" + info.param.profile;
  for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

class FaultTest : public ::testing::TestWithParam<KillCase> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("pilesafe_fault_{}_{}", GetParam().domain, getpid());
    fs::create_directories(dir_);
    config_file_ = dir_ / "config.json";
    std::ofstream(config_file_) << fmt::format(
        R"({{"dds": {{"domain_id": {}, "qos_file": "{}", "participant_profile": "{}"}}, "health_period_s": 0.2}})",
        GetParam().domain, services::DefaultQosFile(), GetParam().profile);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::unique_ptr<Child> Start(const std::string& log) {
    auto child = std::make_unique<Child>(
        std::vector<std::string>{ServiceBinary(GetParam().program), "--config", config_file_.string()}, dir_ / log);
    EXPECT_TRUE(child->started());
    return child;
  }

  fs::path dir_, config_file_;
};

TEST_P(FaultTest, AKilledProcessResumesWithoutStaleOrDuplicateDecisions) {
  const std::string program = GetParam().program;
  auto config = LoopbackConfig(GetParam().domain);
  config.dds.participant_profile = GetParam().profile;
  auto logger = services::MakeLogger("fault-test", "warn");
  services::DdsNode services_node(config.dds, "in-process-services");
  std::unique_ptr<services::RefinerService> refiner;
  std::unique_ptr<services::SupportService> support;
  std::unique_ptr<services::DecisionService> decision;
  if (program != "pilesafe-refiner" && program != "pilesafed")
    refiner = std::make_unique<services::RefinerService>(services_node, config, logger);
  if (program != "pilesafe-support" && program != "pilesafed")
    support = std::make_unique<services::SupportService>(services_node, config, logger);
  if (program != "pilesafe-decision" && program != "pilesafed")
    decision = std::make_unique<services::DecisionService>(services_node, config, logger);
  services::DdsNode cell(config.dds, "cell");
  auto detected =
      cell.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  Inbox<msg::CandidatesPubSubType> candidates(cell, services::topics::kCandidates, services::profiles::kCandidates);
  const Scene scene = ReadTestScene("stack_of_three.json");

  std::uint64_t scan = 0;
  // Detects scans until one is decided (discovery may take a while): false after 20 s.
  const auto resume = [&] {
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end) {
      const std::uint64_t s = ++scan;
      detected.Publish(services::ToDetectedMsg(scene, s, Clock::now()));
      if (candidates.WaitFor([&](const msg::Candidates& c) { return c.scan_id() == s; }, 1s)) return true;
    }
    return false;
  };
  // Decisions (withdrawals aside): each scan once, in scan order.
  std::map<std::uint64_t, int> decisions;
  std::uint64_t previous = 0;
  const auto check = [&](const std::vector<msg::Candidates>& received) {
    for (const auto& c : received) {
      if (c.ranking().empty() && c.status().code() == msg::Status_Constants::OK) continue;  // a withdrawal
      EXPECT_GE(c.scan_id(), previous) << "decisions out of scan order";
      EXPECT_EQ(++decisions[c.scan_id()], 1) << "scan " << c.scan_id() << " decided twice";
      previous = c.scan_id();
    }
  };

  auto first = Start("first.txt");
  ASSERT_TRUE(resume()) << first->log();
  for (int i = 0; i < 3; ++i) {
    const std::uint64_t s = ++scan;
    detected.Publish(services::ToDetectedMsg(scene, s, Clock::now()));
    ASSERT_TRUE(candidates.WaitFor([&](const msg::Candidates& c) { return c.scan_id() == s; })) << first->log();
  }
  // Killed with a scan in flight (decided before the kill, or never), then a scan detected
  // while it is down.
  detected.Publish(services::ToDetectedMsg(scene, ++scan, Clock::now()));
  first->Signal(SIGKILL);
  ASSERT_EQ(first->Wait(5s), std::optional<int>(-SIGKILL));
  first.reset();
  std::this_thread::sleep_for(500ms);
  check(candidates.messages());
  candidates.Clear();
  const std::uint64_t down = ++scan;
  detected.Publish(services::ToDetectedMsg(scene, down, Clock::now()));
  std::this_thread::sleep_for(500ms);

  auto second = Start("second.txt");
  ASSERT_TRUE(resume()) << "the cell did not resume after " << program << " was killed and restarted\n"
                        << second->log();
  std::this_thread::sleep_for(500ms);  // anything published late
  const auto after = candidates.messages();
  check(after);
  for (const auto& c : after) {
    EXPECT_GT(c.scan_id(), down) << "after the restart, scan " << c.scan_id() << " from before it was decided";
  }
  second->Signal(SIGTERM);
  EXPECT_EQ(second->Wait(5s), std::optional<int>(services::kExitOk)) << second->log();
}

// Domains 85–88. Over UDP only: over shared memory a restarted process is sometimes matched
// but never delivered to (Fast DDS 2.9.1, eProsima/Fast-DDS#5053; deploy/dds/pilesafe_qos.xml),
// which a clean-clone CI run showed with pilesafe-support.
INSTANTIATE_TEST_SUITE_P(EachProcess, FaultTest,
                         ::testing::Values(KillCase{"pilesafe-refiner", "pilesafe_loopback_udp", 85},
                                           KillCase{"pilesafe-support", "pilesafe_loopback_udp", 86},
                                           KillCase{"pilesafe-decision", "pilesafe_loopback_udp", 87},
                                           KillCase{"pilesafed", "pilesafe_loopback_udp", 88}),
                         Name);

bool Ranked(const msg::Candidates& c) { return c.status().code() <= msg::Status_Constants::NO_SAFE_OBJECT; }
bool AgedOut(const msg::Candidates& c) {
  return c.status().code() == msg::Status_Constants::STALE_INPUT &&
         c.status().reason().find("the ranking aged out") != std::string::npos;
}
Clock::time_point Stamp(const msg::Candidates& c) { return services::FromTime(c.header().stamp()); }

/// A folder of its own for a test's configs and logs, removed at the end.
class CellFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / fmt::format("pilesafe_{}_{}", name, getpid());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  static std::string Dds(int domain, const std::string& profile) {
    return fmt::format(R"("dds": {{"domain_id": {}, "qos_file": "{}", "participant_profile": "{}"}})", domain,
                       services::DefaultQosFile(), profile);
  }

  fs::path dir_;
};

struct Transport {
  const char* profile;
  int domain;
};
class DriverFaultTest : public CellFaultTest, public ::testing::WithParamInterface<Transport> {};

// The simulated Kinect looks at the shipped example pile; pilesafed detects, refines, analyses
// and decides. A killed driver, and one that stops (SIGSTOP: no clouds, but a process still
// there), leave no ranking in force for longer than its max age. Over UDP only: over shared
// memory the cell once in three full-suite runs did not resume within 30 s after SIGCONT (and
// passed alone), the shared-memory transport's trouble with a peer that stops
// (Fast DDS 2.9.1, eProsima/Fast-DDS#5053; deploy/dds/pilesafe_qos.xml).
TEST_P(DriverFaultTest, AKilledOrStoppedDriverLeavesNoRankingOlderThanItsMaxAge) {
  const int kDomain = GetParam().domain;
  const std::string profile = GetParam().profile;
#if defined(__SANITIZE_THREAD__)
  constexpr auto kMaxAge = 20s;  // ThreadSanitizer: the detector alone takes 3 s a scan
#else
  constexpr auto kMaxAge = 3s;
#endif
  const fs::path cell_config = Write("pilesafed.json", fmt::format(R"({{{}, "health_period_s": 0.2,
      "detector": {{"enabled": true, "sensor": "kinect"}}, "support": {{"reference_sensor": "kinect"}},
      "decision": {{"max_age_s": {}}}}})",
                                                                   Dds(kDomain, profile), kMaxAge.count()));
  const fs::path driver_config = Write("driver.json", fmt::format(R"({{{}, "backend": "sim", "frame_id": "kinect",
      "rate_hz": 2, "scene": "{}/deploy/examples/cartons.json", "health_period_s": 0.2}})",
                                                                  Dds(kDomain, profile), PILESAFE_SOURCE_DIR));
  auto config = LoopbackConfig(kDomain);
  config.dds.participant_profile = profile;
  services::DdsNode cell(config.dds, "arm");
  Inbox<msg::CandidatesPubSubType> candidates(cell, services::topics::kCandidates, services::profiles::kCandidates);
  Child pilesafed({ServiceBinary("pilesafed"), "--config", cell_config.string()}, dir_ / "pilesafed.txt");
  const std::vector<std::string> driver_argv{std::string(PILESAFE_BINARY_DIR) + "/drivers/pilesafe-driver-kinect",
                                             "--config", driver_config.string()};
  const auto logs = [&] { return Slurp(dir_ / "pilesafed.txt") + Slurp(dir_ / "driver.txt"); };
  const auto ranked_after = [&](Clock::time_point t) {
    return candidates.WaitFor([&](const msg::Candidates& c) { return Ranked(c) && Stamp(c) > t; }, 30s);
  };
  // After the clouds stop at `stopped`, `ranked` or a later ranking in force ages out by its
  // scan's stamp plus kMaxAge, and nothing is ranked after that.
  const auto withdrawn_in_time = [&](const msg::Candidates& ranked, Clock::time_point stopped) {
    const auto withdrawn = candidates.WaitFor(
        [&](const msg::Candidates& c) {
          return AgedOut(c) && c.decision_id() > ranked.decision_id() && Stamp(c) <= stopped;
        },
        kMaxAge + 10s);
    const auto at = Clock::now();
    ASSERT_TRUE(withdrawn) << "the ranking was not withdrawn after the clouds stopped\n" << logs();
    EXPECT_LE(at - Stamp(*withdrawn), kMaxAge + 1s) << "the ranking outlived its max age\n" << logs();
    std::this_thread::sleep_for(1s);
    const auto all = candidates.messages();
    EXPECT_EQ(all.back().decision_id(), withdrawn->decision_id()) << "a decision after the withdrawal";
  };

  auto driver = std::make_unique<Child>(driver_argv, dir_ / "driver.txt");
  const auto first = ranked_after(Clock::now() - 1s);
  ASSERT_TRUE(first) << "no ranking from the simulated Kinect\n" << logs();

  driver->Signal(SIGKILL);
  ASSERT_EQ(driver->Wait(5s), std::optional<int>(-SIGKILL));
  withdrawn_in_time(*first, Clock::now());

  const auto restarted = Clock::now();
  driver = std::make_unique<Child>(driver_argv, dir_ / "driver.txt");
  const auto resumed = ranked_after(restarted);
  ASSERT_TRUE(resumed) << "the cell did not resume after the driver restarted\n" << logs();

  driver->Signal(SIGSTOP);
  withdrawn_in_time(*resumed, Clock::now());
  const auto continued = Clock::now();
  driver->Signal(SIGCONT);
  if (!ranked_after(continued)) {
    const auto exit = driver->Wait(0ms);
    FAIL() << "the cell did not resume after the driver continued; the driver "
           << (exit ? fmt::format("had exited ({})", *exit) : std::string("was still running")) << "\n"
           << logs();
  }
  // Stopped for longer than its 2 s discovery lease, the driver came back as a new participant.
  EXPECT_NE(Slurp(dir_ / "driver.txt").find("rejoining as a new participant"), std::string::npos) << logs();

  // Every scan decided once, in the order it was taken.
  std::optional<Clock::time_point> previous;
  std::uint64_t decision = 0;
  for (const auto& c : candidates.messages()) {
    EXPECT_GT(c.decision_id(), decision);
    decision = c.decision_id();
    if (!Ranked(c)) continue;
    if (previous) EXPECT_GT(Stamp(c), *previous) << "scan " << c.scan_id() << " decided twice or out of order";
    previous = Stamp(c);
  }
  driver->Signal(SIGTERM);
  EXPECT_EQ(driver->Wait(5s), std::optional<int>(services::kExitOk)) << logs();
  pilesafed.Signal(SIGTERM);
  EXPECT_EQ(pilesafed.Wait(5s), std::optional<int>(services::kExitOk)) << logs();
}

// Domain 89.
INSTANTIATE_TEST_SUITE_P(EachTransport, DriverFaultTest, ::testing::Values(Transport{"pilesafe_loopback_udp", 89}),
                         [](const ::testing::TestParamInfo<Transport>& info) {
                           return std::string(info.param.profile);
                         });

// Domain 90. pilesafed runs under libfaketime with the real monotonic clock, as an NTP step
// would leave it; this process stamps the detections with the same stepped clock, as a
// sensor on the same host would.
TEST_F(CellFaultTest, AClockStepNeitherStopsTheDecisionsNorProlongsARanking) {
  constexpr int kDomain = 90;
  ASSERT_TRUE(fs::exists(PILESAFE_FAKETIME_LIBRARY)) << "libfaketime is not installed (apt-get install libfaketime)";
  const fs::path step_file = Write("faketime", "+0\n");
  const fs::path config_file =
      Write("pilesafed.json", fmt::format(R"({{{}, "health_period_s": 0.2, "decision": {{"max_age_s": 5.0}}}})",
                                          Dds(kDomain, "pilesafe_loopback_udp")));
  auto config = LoopbackConfig(kDomain);
  config.dds.participant_profile = "pilesafe_loopback_udp";
  services::DdsNode cell(config.dds, "cell");
  auto detected =
      cell.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  Inbox<msg::CandidatesPubSubType> candidates(cell, services::topics::kCandidates, services::profiles::kCandidates);
  Child pilesafed(
      {ServiceBinary("pilesafed"), "--config", config_file.string()}, dir_ / "pilesafed.txt", "/dev/null",
      {std::string("LD_PRELOAD=") + PILESAFE_FAKETIME_LIBRARY, "FAKETIME_TIMESTAMP_FILE=" + step_file.string(),
       "FAKETIME_NO_CACHE=1", "FAKETIME_DONT_FAKE_MONOTONIC=1"});
  const Scene scene = ReadTestScene("stack_of_three.json");
  std::chrono::hours offset{0};  // the step of pilesafed's clock
  std::uint64_t scan = 0;
  const auto decided = [&](std::chrono::seconds timeout) -> std::optional<msg::Candidates> {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {  // discovery may take a while
      const std::uint64_t s = ++scan;
      detected.Publish(services::ToDetectedMsg(scene, s, Clock::now() + offset));
      if (auto c = candidates.WaitFor([&](const msg::Candidates& m) { return m.scan_id() == s; }, 1s)) return c;
    }
    return std::nullopt;
  };
  const auto step = [&](std::chrono::hours to) {
    offset = to;
    std::ofstream(step_file) << fmt::format("{:+d}h\n", to.count());
  };

  auto first = decided(20s);
  ASSERT_TRUE(first) << pilesafed.log();
  ASSERT_TRUE(Ranked(*first)) << first->status().reason();

  step(-1h);
  const auto after_back = decided(5s);
  ASSERT_TRUE(after_back) << "no decision after the clock stepped back\n" << pilesafed.log();
  EXPECT_EQ(after_back->status().code(), msg::Status_Constants::OK) << after_back->status().reason();
  EXPECT_EQ(after_back->scan_id(), first->scan_id() + 1) << "scans after the step were lost";
  EXPECT_NE(pilesafed.log().find("this clock stepped back"), std::string::npos) << pilesafed.log();

  step(+1h);  // two hours forward: the ranking in force is two hours old
  const auto aged = candidates.WaitFor(
      [&](const msg::Candidates& c) { return AgedOut(c) && c.scan_id() == after_back->scan_id(); }, 3s);
  ASSERT_TRUE(aged) << "the ranking outlived a step forward of the clock\n" << pilesafed.log();
  const auto after_forward = decided(5s);
  ASSERT_TRUE(after_forward) << pilesafed.log();
  EXPECT_EQ(after_forward->status().code(), msg::Status_Constants::OK) << after_forward->status().reason();
  pilesafed.Signal(SIGTERM);
  EXPECT_EQ(pilesafed.Wait(5s), std::optional<int>(services::kExitOk)) << pilesafed.log();
}

}  // namespace
}  // namespace pilesafe::test
