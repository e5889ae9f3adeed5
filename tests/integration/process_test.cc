// The service processes as a supervisor sees them: exit codes, clean stops on signals, readiness
// and the watchdog (processes killed mid-stream: fault_test.cc).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <sstream>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "pilesafe_version.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/point_cloud.h"
#include "tests/integration/child_process.h"
#include "tests/integration/dds_test_helpers.h"
#include "tests/integration/notify_socket.h"

namespace pilesafe::test {
namespace {

namespace msg = pilesafe_msgs::msg;
namespace fs = std::filesystem;
using services::Clock;

class ProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("pilesafe_{}_{}", ::testing::UnitTest::GetInstance()->current_test_info()->name(), getpid());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path WriteConfig(const std::string& name, const std::string& json) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << json;
    return path;
  }
  fs::path LoopbackConfigFile(int domain, const std::string& profile = kLoopbackProfile) {
    return WriteConfig("config.json", fmt::format(R"({{"dds": {{"domain_id": {}, "qos_file": "{}",
        "participant_profile": "{}"}}, "health_period_s": 0.2}})",
                                                  domain, services::DefaultQosFile(), profile));
  }

  fs::path dir_;
};

TEST_F(ProcessTest, EveryServiceStopsWithinASecondOfSigintOrSigterm) {
#if defined(__SANITIZE_THREAD__)
  constexpr auto kStop = 3s;  // ThreadSanitizer slows every stop: 1.7–1.9 s measured
#else
  constexpr auto kStop = 1s;
#endif
  const fs::path config = LoopbackConfigFile(21);
  for (const char* service :
       {"pilesafed", "pilesafe-refiner", "pilesafe-support", "pilesafe-decision", "pilesafe-detector"}) {
    for (int signal : {SIGINT, SIGTERM}) {
      SCOPED_TRACE(fmt::format("{} signal {}", service, signal));
      Child child({ServiceBinary(service), "--config", config.string()}, dir_ / "log.txt");
      ASSERT_TRUE(child.started());
      // Wait until it runs (it logs once its DDS entities exist).
      const auto end = std::chrono::steady_clock::now() + 10s;
      while (child.log().find("running on DDS domain 21") == std::string::npos) {
        ASSERT_LT(std::chrono::steady_clock::now(), end) << child.log();
        std::this_thread::sleep_for(10ms);
      }
      const auto start = std::chrono::steady_clock::now();
      child.Signal(signal);
      const auto code = child.Wait(5s);
      const auto took = std::chrono::steady_clock::now() - start;
      ASSERT_TRUE(code) << "did not stop";
      EXPECT_EQ(*code, services::kExitOk) << child.log();
      EXPECT_LT(took, kStop);
      EXPECT_NE(child.log().find("stopped"), std::string::npos);
    }
  }
}

TEST_F(ProcessTest, ABadConfigExitsWithCodeTwoNamingTheKey) {
  const fs::path unknown = WriteConfig("unknown.json", R"({"decision": {"max_age": 3}})");
  const fs::path bad_value = WriteConfig("bad.json", R"({"refiner": {"algorithm": "bfs"}})");
  const fs::path bad_catalogue = WriteConfig("catalogue.json", R"({"detector": {"catalogue": "nowhere.json"}})");
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--config", unknown.string()}, "max_age"},
      {{"--config", bad_value.string()}, "refiner.algorithm"},
      {{"--config", bad_catalogue.string()}, "detector.catalogue"},
      {{"--config", (dir_ / "missing.json").string()}, "cannot open"},
      {{}, "--config FILE is required"},
      {{"--frobnicate"}, "unexpected argument"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.expected);
    std::vector<std::string> argv = {ServiceBinary("pilesafed")};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    Child child(argv, dir_ / "log.txt");
    const auto code = child.Wait(5s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, services::kExitBadConfig);
    EXPECT_NE(child.log().find(c.expected), std::string::npos) << child.log();
  }
  Child help({ServiceBinary("pilesafe-decision"), "--help"}, dir_ / "log.txt");
  EXPECT_EQ(help.Wait(5s), std::optional<int>(services::kExitOk));
}

TEST_F(ProcessTest, EveryProgramSaysItsVersion) {
  for (const char* program : {"pilesafed", "pilesafe-refiner", "pilesafe-support", "pilesafe-decision",
                              "pilesafe-detector", "pilesafe-driver-kinect", "pilesafe-driver-sr4000",
                              "pilesafe-driver-fotonic", "pilesafe-driver-sick-lms200", "pilesafe-arm-client"}) {
    SCOPED_TRACE(program);
    const std::string name = program;
    const std::string binary = name.starts_with("pilesafe-driver")
                                   ? std::string(PILESAFE_BINARY_DIR) + "/drivers/" + name
                               : name == "pilesafe-arm-client" ? std::string(PILESAFE_BINARY_DIR) + "/examples/" + name
                                                               : ServiceBinary(name);
    Child child({binary, "--version"}, dir_ / "log.txt", dir_ / "version.txt");
    EXPECT_EQ(child.Wait(5s), std::optional<int>(services::kExitOk));
    EXPECT_EQ(Slurp(dir_ / "version.txt"), name + " " + services::Version() + "\n");
  }
  EXPECT_EQ(std::string(services::Version()).rfind("0.1.0", 0), 0u) << services::Version();
}

// Over UDP (loopback): with shared memory, Fast DDS 2.9 may never deliver to a restarted
// process (see deploy/dds/pilesafe_qos.xml).
TEST_F(ProcessTest, TheSimulatedCellUnloadsAPileThroughPilesafed) {
  const fs::path config = LoopbackConfigFile(23);
  Child daemon({ServiceBinary("pilesafed"), "--config", config.string()}, dir_ / "pilesafed.txt");
  const fs::path out = dir_ / "cell.json";
  Child cell({std::string(PILESAFE_BINARY_DIR) + "/tools/pilesafe/pilesafe", "cell", "--json", "--config",
              config.string(), "--timeout-s", "20", std::string(PILESAFE_TEST_DATA_DIR) + "/plank_on_tall_box.json"},
             dir_ / "cell.txt", out);
  const auto code = cell.Wait(60s);
  ASSERT_TRUE(code) << cell.log();
  ASSERT_EQ(*code, 0) << cell.log() << daemon.log();
  std::ifstream in(out);
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["totals"]["removed"], 2);
  EXPECT_EQ(json["totals"]["objects_disturbed"], 0);
  ASSERT_EQ(json["steps"].size(), 2u);
  EXPECT_EQ(json["steps"][0]["removed"], "plank");
  EXPECT_EQ(json["steps"][0]["scan"], 1);
  EXPECT_EQ(json["steps"][1]["removed"], "tall");
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.Wait(5s), std::optional<int>(services::kExitOk));
  // pilesafed logged each scan's decision, and the withdrawal after each removal.
  EXPECT_NE(daemon.log().find("scan 1: 2 candidates, best \"plank\""), std::string::npos) << daemon.log();
  EXPECT_NE(daemon.log().find("the arm removed \"plank\""), std::string::npos) << daemon.log();
}

// The production path from the sensor on: the cell publishes only Kinect clouds (and the
// mounting), pilesafed's detector turns each into the detection, and its refiner, support and
// decision services rank what the detector found. The cell learns the detection from its topic
// and names the objects after the true ones they lie on, to remove them in Bullet.
TEST_F(ProcessTest, TheSimulatedCellUnloadsAPileFromCloudsThroughPilesafedsDetector) {
  const fs::path config = WriteConfig("config.json", fmt::format(R"({{"dds": {{"domain_id": 26, "qos_file": "{}",
        "participant_profile": "{}"}}, "health_period_s": 0.2, "detector": {{"enabled": true, "sensor": "kinect"}}}})",
                                                                 services::DefaultQosFile(), kLoopbackProfile));
  const std::string pilesafe = std::string(PILESAFE_BINARY_DIR) + "/tools/pilesafe/pilesafe";
  const fs::path pile = dir_ / "pile.json";
  Child generate({pilesafe, "generate", "--kind", "box", "--objects", "6", "--seed", "3", "-o", pile.string()},
                 dir_ / "generate.txt");
  ASSERT_EQ(generate.Wait(60s), std::optional<int>(0)) << generate.log();
  Child daemon({ServiceBinary("pilesafed"), "--config", config.string()}, dir_ / "pilesafed.txt");
  const fs::path out = dir_ / "cell.json";
  Child cell({pilesafe, "cell", "--json", "--config", config.string(), "--timeout-s", "20", "--detections", "clouds",
              pile.string()},
             dir_ / "cell.txt", out);
  const auto code = cell.Wait(120s);
  ASSERT_TRUE(code) << cell.log();
  ASSERT_EQ(*code, 0) << cell.log() << daemon.log();
  std::ifstream in(out);
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["totals"]["removed"], 6) << json.dump();
  EXPECT_TRUE(json["totals"]["stopped"].is_null()) << json.dump();
  EXPECT_EQ(json["steps"].size(), 6u) << "each pick took an object: " << json.dump();
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.Wait(5s), std::optional<int>(services::kExitOk));
  // Every scan was detected by pilesafed, and the arm's events named the detector's objects.
  const std::string log = daemon.log();
  size_t detections = 0;
  for (size_t at = log.find("objects in kinect cloud"); at != std::string::npos;
       at = log.find("objects in kinect cloud", at + 1)) {
    ++detections;
  }
  EXPECT_GE(detections, json["steps"].size()) << log;
  EXPECT_NE(log.find("the arm removed \"D"), std::string::npos) << log;
}

// Started by systemd (Type=notify, WatchdogSec): READY=1 once the services run, the watchdog fed,
// STOPPING=1 on SIGTERM.
TEST_F(ProcessTest, PilesafedTellsSystemdItIsReadyFeedsItsWatchdogAndSaysWhenItStops) {
  const fs::path config = LoopbackConfigFile(79);
  NotifySocket socket(dir_ / "notify");
  setenv("NOTIFY_SOCKET", socket.path().c_str(), 1);
  setenv("WATCHDOG_USEC", "300000", 1);  // no WATCHDOG_PID: meant for whichever process reads it
  Child daemon({ServiceBinary("pilesafed"), "--config", config.string()}, dir_ / "pilesafed.txt");
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  const auto ready = socket.WaitFor("READY=1", 10s);
  ASSERT_TRUE(ready) << daemon.log();
  EXPECT_NE(ready->find("STATUS=running on DDS domain 79"), std::string::npos) << *ready;
  EXPECT_TRUE(socket.WaitFor("WATCHDOG=1", 2s));
  EXPECT_TRUE(socket.WaitFor("WATCHDOG=1", 2s)) << "fed again and again";
  daemon.Signal(SIGTERM);
  EXPECT_TRUE(socket.WaitFor("STOPPING=1", 5s));
  EXPECT_EQ(daemon.Wait(5s), std::optional<int>(services::kExitOk));
  EXPECT_NE(daemon.log().find("systemd watchdog: fed every 0.1 s"), std::string::npos) << daemon.log();
}

// examples/arm_client against pilesafed: it takes the first candidate of an OK ranking, reports
// OBJECT_REMOVED for that scan, and pilesafed withdraws the ranking.
TEST_F(ProcessTest, TheExampleArmClientRemovesTheFirstSafeCandidateAndReportsIt) {
  constexpr int kDomain = 80;
  const fs::path config_file = LoopbackConfigFile(kDomain);
  Child daemon({ServiceBinary("pilesafed"), "--config", config_file.string()}, dir_ / "pilesafed.txt");
  const auto config = LoopbackConfig(kDomain);
  services::DdsNode cell(config.dds, "test-cell");
  auto detected =
      cell.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  Inbox<msg::CandidatesPubSubType> candidates(cell, services::topics::kCandidates, services::profiles::kCandidates);
  Inbox<msg::CellEventPubSubType> events(cell, services::topics::kCellEvents, services::profiles::kObjects);
  ASSERT_TRUE(WaitMatched([&] { return detected.matched(); })) << daemon.log();
  ASSERT_TRUE(WaitMatched([&] { return candidates.matched(); })) << daemon.log();
  // The services inside pilesafed match each other a moment after they exist: a scan published
  // before that is lost, so scans go until one is decided.
  const Scene scene = ReadTestScene("stack_of_three.json");
  std::optional<msg::Candidates> ranked;
  std::uint64_t scan = 0;
  while (!ranked && scan < 5) {
    detected.Publish(services::ToDetectedMsg(scene, ++scan, Clock::now()));
    ranked = candidates.WaitFor([&](const msg::Candidates& c) { return c.scan_id() == scan; }, 3s);
  }
  ASSERT_TRUE(ranked) << daemon.log();
  ASSERT_EQ(ranked->status().code(), msg::Status_Constants::OK);
  const std::string best = ranked->ranking().front().id();

  const fs::path out = dir_ / "arm.txt";
  Child arm({std::string(PILESAFE_BINARY_DIR) + "/examples/pilesafe-arm-client", "--domain", std::to_string(kDomain),
             "--profile", kLoopbackProfile, "--removals", "1", "--timeout", "20", "--grasp-s", "0", "--event-readers",
             "2"},  // pilesafed and this test
            dir_ / "arm_log.txt", out);
  ASSERT_EQ(arm.Wait(30s), std::optional<int>(0)) << arm.log() << Slurp(out);
  EXPECT_NE(Slurp(out).find(fmt::format("scan {}: grasping {}", scan, best)), std::string::npos) << Slurp(out);
  const auto event = events.WaitFor([](const msg::CellEvent&) { return true; });
  ASSERT_TRUE(event);
  EXPECT_EQ(event->kind(), msg::CellEvent_Constants::OBJECT_REMOVED);
  EXPECT_EQ(event->object_id(), best);
  EXPECT_EQ(event->scan_id(), scan);
  const auto withdrawn = candidates.WaitFor([&](const msg::Candidates& c) {
    return c.scan_id() == scan && c.status().code() == msg::Status_Constants::STALE_INPUT;
  });
  ASSERT_TRUE(withdrawn) << daemon.log();
  EXPECT_NE(withdrawn->status().reason().find("removed \"" + best + "\""), std::string::npos)
      << withdrawn->status().reason();
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.Wait(5s), std::optional<int>(services::kExitOk));
}

// A killed decision service is noticed by the arm through the candidates' liveliness.
TEST_F(ProcessTest, TheArmClientNoticesADeadDecisionServiceByTheCandidatesLiveliness) {
  constexpr int kDomain = 81;
  const fs::path config_file = LoopbackConfigFile(kDomain);
  auto daemon = std::make_unique<Child>(
      std::vector<std::string>{ServiceBinary("pilesafed"), "--config", config_file.string()}, dir_ / "pilesafed.txt");
  const fs::path out = dir_ / "arm.txt";
  Child arm({std::string(PILESAFE_BINARY_DIR) + "/examples/pilesafe-arm-client", "--domain", std::to_string(kDomain),
             "--profile", kLoopbackProfile, "--timeout", "30"},
            dir_ / "arm_log.txt", out);
  const auto says = [&](const std::string& text) {
    const auto end = std::chrono::steady_clock::now() + 15s;
    while (std::chrono::steady_clock::now() < end) {
      if (Slurp(out).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  };
  ASSERT_TRUE(says("decision service alive")) << Slurp(out) << arm.log();
  daemon->Signal(SIGKILL);
  ASSERT_EQ(daemon->Wait(5s), std::optional<int>(-SIGKILL));
  EXPECT_TRUE(says("decision service lost")) << Slurp(out) << arm.log();
  arm.Signal(SIGTERM);
  arm.Wait(5s);
}

}  // namespace
}  // namespace pilesafe::test

namespace pilesafe::test {
namespace {

// Each driver in sim mode: organised clouds of its sensor's size in the configured frame, at
// the configured rate (a lenient count: the machine may be loaded), its mounting latched, and
// its health.
// The operator's view: `pilesafe health --json` hears every service of pilesafed, with its
// state and version.
TEST_F(ProcessTest, PilesafeHealthHearsEveryServiceOfPilesafed) {
  const fs::path config = LoopbackConfigFile(19);
  Child daemon({ServiceBinary("pilesafed"), "--config", config.string()}, dir_ / "pilesafed.txt");
  const fs::path out = dir_ / "health.jsonl";
  Child health({std::string(PILESAFE_BINARY_DIR) + "/tools/pilesafe/pilesafe", "health", "--json", "--seconds", "3",
                "--config", config.string()},
               dir_ / "health.txt", out);
  ASSERT_EQ(health.Wait(20s), std::optional<int>(0)) << health.log();
  std::map<std::string, nlohmann::json> latest;
  std::istringstream lines(Slurp(out));
  for (std::string line; std::getline(lines, line);) {
    const auto h = nlohmann::json::parse(line);
    latest[h["service"]] = h;
  }
  for (const char* service : {"refiner", "support", "decision"}) {
    ASSERT_TRUE(latest.count(service)) << service << " not heard\n" << Slurp(out) << daemon.log();
    EXPECT_EQ(latest[service]["state"], "OK") << latest[service];
    EXPECT_EQ(latest[service]["interface_version"], 1);
    EXPECT_TRUE(latest[service]["software_version"].get<std::string>().starts_with(pilesafe::kVersion))
        << latest[service];
  }
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.Wait(5s), std::optional<int>(services::kExitOk)) << daemon.log();
}

TEST_F(ProcessTest, EachSimulatedDriverPublishesCloudsItsMountingAndItsHealth) {
  struct Expected {
    const char* sensor;
    const char* binary;
    std::uint32_t width, height;
  };
  int domain = 70;
  for (const Expected& e :
       {Expected{"sr4000", "sr4000", 176, 144}, Expected{"kinect", "kinect", 640, 480},
        Expected{"fotonic", "fotonic", 160, 120}, Expected{"sick_lms200", "sick-lms200", 181, 850}}) {
    SCOPED_TRACE(e.sensor);
    const fs::path config = WriteConfig("driver.json", fmt::format(R"({{
        "dds": {{"domain_id": {}, "qos_file": "{}", "participant_profile": "{}"}},
        "frame_id": "{}_left", "mounting_xyz": [3.0, 0.0, 0.6], "mounting_rpy_deg": [0, 0, 180], "rate_hz": 4,
        "scene": "{}/stack_of_three.json", "health_period_s": 0.2}})",
                                                                   domain, services::DefaultQosFile(), kLoopbackProfile,
                                                                   e.sensor, PILESAFE_TEST_DATA_DIR));
    auto settings = LoopbackConfig(domain++);
    services::DdsNode node(settings.dds, "test-arm");
    Inbox<sensor_msgs::msg::PointCloud2PubSubType> clouds(node, services::topics::Points(e.sensor),
                                                          services::profiles::kSensorData);
    Inbox<geometry_msgs::msg::PoseStampedPubSubType> mounting(node, services::topics::Mounting(e.sensor),
                                                              services::profiles::kLatched);
    Inbox<pilesafe_msgs::msg::HealthPubSubType> health(node, services::topics::kHealth, services::profiles::kHealth);
    Child driver(
        {std::string(PILESAFE_BINARY_DIR) + "/drivers/pilesafe-driver-" + e.binary, "--config", config.string()},
        dir_ / "driver.txt");

    const auto cloud = clouds.WaitFor([](const auto&) { return true; }, 20s);
    ASSERT_TRUE(cloud) << driver.log();
    EXPECT_EQ(cloud->header().frame_id(), fmt::format("{}_left", e.sensor));
    EXPECT_EQ(cloud->width(), e.width);
    EXPECT_EQ(cloud->height(), e.height);
    ASSERT_EQ(cloud->fields().size(), 4u);
    EXPECT_EQ(cloud->fields()[3].name(), "intensity");
    const auto points = services::FromPointCloud2(*cloud);
    int returns = 0;
    for (const auto& p : points) returns += std::isfinite(p.x()) ? 1 : 0;
    EXPECT_GT(returns, 1000) << "the stack is in view";
    // 4 Hz: at least 3 more clouds within 3 s.
    std::this_thread::sleep_for(3s);
    EXPECT_GE(clouds.messages().size(), 4u);
    const auto pose = mounting.WaitFor([](const auto&) { return true; });
    ASSERT_TRUE(pose) << "the mounting is latched for late readers";
    EXPECT_EQ(pose->header().frame_id(), "world");
    EXPECT_DOUBLE_EQ(pose->pose().position().x(), 3.0);
    EXPECT_NEAR(std::abs(pose->pose().orientation().z()), 1.0, 1e-12) << "yaw 180°";
    const std::string service = fmt::format("driver/{}", e.sensor);
    const auto h = health.WaitFor(
        [&](const pilesafe_msgs::msg::Health& m) { return m.service() == service && m.published() > 0; });
    ASSERT_TRUE(h);
    EXPECT_NE(h->detail().find("Hz of 4.0"), std::string::npos) << h->detail();
    EXPECT_NE(h->detail().find("device ok (sim)"), std::string::npos) << h->detail();
    driver.Signal(SIGTERM);
    EXPECT_EQ(driver.Wait(5s), std::optional<int>(services::kExitOk)) << driver.log();
  }
}

// Start-up fails fast, with the reason, when the device is absent (no Kinect on this machine's
// USB, no vendor SDK for the time-of-flight cameras, no serial port) or the config is wrong.
TEST_F(ProcessTest, ADriverWithoutItsDeviceFailsFastSayingWhy) {
  const std::string dds = fmt::format(R"("dds": {{"domain_id": 75, "qos_file": "{}",
      "participant_profile": "pilesafe_loopback"}})",
                                      services::DefaultQosFile());
  struct Case {
    const char* binary;
    std::string extra;
    int exit_code;
    const char* message;
  };
  for (const Case& c :
       {Case{"kinect", "", services::kExitFailure, "libfreenect: "},
        Case{"sr4000", "", services::kExitFailure, "libmesasr.so cannot be loaded"},
        Case{"fotonic", "", services::kExitFailure, "libfz_api.so cannot be loaded"},
        Case{"sick-lms200", R"(, "device": "/dev/pilesafe-absent", "lms200": {"tilt_port": "/dev/x"})",
             services::kExitFailure, "/dev/pilesafe-absent: cannot open"},
        Case{"sick-lms200", "", services::kExitBadConfig, "device: the LMS-200's serial port"},
        Case{"sick-lms200", R"(, "lms200": {"angle_deg": 100, "resolution_cdeg": 33})", services::kExitBadConfig, "33"},
        Case{"kinect", R"(, "device": "first")", services::kExitBadConfig, "is not a Kinect's USB index"}}) {
    SCOPED_TRACE(fmt::format("{}{}", c.binary, c.extra));
    const fs::path config = WriteConfig("device.json", fmt::format(R"({{{}, "backend": "device"{}}})", dds, c.extra));
    Child driver(
        {std::string(PILESAFE_BINARY_DIR) + "/drivers/pilesafe-driver-" + c.binary, "--config", config.string()},
        dir_ / "driver.txt");
    EXPECT_EQ(driver.Wait(10s), std::optional<int>(c.exit_code)) << driver.log();
    EXPECT_NE(driver.log().find(c.message), std::string::npos) << driver.log();
  }
  const fs::path no_scene = WriteConfig("noscene.json", R"({"backend": "sim"})");
  Child again({std::string(PILESAFE_BINARY_DIR) + "/drivers/pilesafe-driver-kinect", "--config", no_scene.string()},
              dir_ / "driver.txt");
  EXPECT_EQ(again.Wait(10s), std::optional<int>(services::kExitBadConfig));
  EXPECT_NE(again.log().find("scene: the sim backend needs"), std::string::npos) << again.log();
}

}  // namespace
}  // namespace pilesafe::test
