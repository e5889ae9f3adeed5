// Latency from a published detection to received candidates, through the three services over
// Fast DDS (in-process, loopback profile, as pilesafed runs them) and as a direct call of the
// same three stages, for 10 and 50 objects; then the throughput of Kinect-size clouds
// (640 × 480, x, y, z, intensity: 4.9 MB) at 30 Hz between two processes. The DDS latency is
// measured twice: plain, and with DDS Security (the services as identity pilesafed, the cell
// as operator, with files make_identities.sh writes in a temporary folder).
//
// The scenes are columns of boxes two high on a floor (exact contacts, nothing to refine),
// so that the figures measure the transport and the analysis, not a search.
//
//   build/release/tests/bench/pipeline_bench [--benchmark_repetitions=1]
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "core/pipeline/pipeline.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/point_cloud.h"
#include "services/common/process.h"
#include "services/decision/decision_service.h"
#include "services/refiner/refiner_service.h"
#include "services/support/support_service.h"

extern char** environ;

namespace pilesafe {
namespace {

using namespace std::chrono_literals;
namespace msg = pilesafe_msgs::msg;
using services::Clock;

services::ServiceConfig BenchConfig(int domain, const std::string& profile = "pilesafe_loopback") {
  return services::ParseServiceConfig(
      fmt::format(R"({{"dds": {{"domain_id": {}, "participant_profile": "{}"}}, "log_level": "warn"}})", domain,
                  profile),
      "bench config", ".");
}

const char* const kCloudProfiles[] = {"pilesafe_loopback", "pilesafe_loopback_udp"};

// n / 2 columns of two boxes (0.4 × 0.4 × 0.3 m), 5 cm apart, on a floor.
Scene Columns(int n) {
  Scene scene;
  scene.objects.push_back(
      {"floor", true, Box{{10, 10, 0.2}}, {{0, 0, -0.1}, Eigen::Quaterniond::Identity()}, {}, {}, ""});
  const int columns = n / 2;
  const int side = static_cast<int>(std::ceil(std::sqrt(columns)));
  for (int c = 0; c < columns; ++c) {
    const double x = (c % side) * 0.45, y = (c / side) * 0.45;
    for (int level = 0; level < 2; ++level) {
      scene.objects.push_back({fmt::format("B{}", 2 * c + level + 1),
                               false,
                               Box{{0.4, 0.4, 0.3}},
                               {{x, y, 0.15 + 0.3 * level}, Eigen::Quaterniond::Identity()},
                               {},
                               {},
                               ""});
    }
  }
  return scene;
}

std::map<std::string, double> g_p50_ms;  // per benchmark name, for the closing ratio table

void Percentiles(benchmark::State& state, std::vector<double> ms, const std::string& key) {
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double p) { return ms[std::min(ms.size() - 1, static_cast<size_t>(p * ms.size()))]; };
  state.counters["p50_ms"] = at(0.5);
  state.counters["p99_ms"] = at(0.99);
  g_p50_ms[key] = at(0.5);
}

void BM_DirectCall(benchmark::State& state) {
  const Scene scene = Columns(static_cast<int>(state.range(0)));
  std::vector<double> ms;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto refined = RunRefineStage(scene, {}, "bench");
    const auto ranking = RunDecisionStage(RunSupportStage(refined.scene, "bench"));
    benchmark::DoNotOptimize(ranking);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (ranking.status != StageStatus::kOk) state.SkipWithError("the scene did not rank");
  }
  Percentiles(state, ms, fmt::format("direct/{}", state.range(0)));
}

// The DDS Security files of a cell, made once per run.
const std::string& SecurityDir() {
  static const std::string dir = [] {
    const std::string path = fmt::format("/tmp/pilesafe_bench_security_{}", getpid());
    const std::string command = fmt::format(
        "{}/deploy/dds/security/make_identities.sh {} pilesafed operator 2>/dev/null", PILESAFE_SOURCE_DIR, path);
    if (std::system(command.c_str()) != 0) throw std::runtime_error("make_identities.sh failed");
    return path;
  }();
  return dir;
}

// Arguments: objects, secured (0 or 1).
void BM_ThroughDds(benchmark::State& state) {
  const Scene scene = Columns(static_cast<int>(state.range(0)));
  const bool secured = state.range(1) != 0;
  auto config = BenchConfig(140 + static_cast<int>(state.range(0)) % 50 + (secured ? 1 : 0));
  auto cell_config = config;
  if (secured) {
    config.dds.security = services::DdsSettings::Security{SecurityDir(), "pilesafed"};
    cell_config.dds.security = services::DdsSettings::Security{SecurityDir(), "operator"};
  }
  auto logger = services::MakeLogger("bench", "warn");
  services::DdsNode services_node(config.dds, "bench-services");
  auto refiner = std::make_unique<services::RefinerService>(services_node, config, logger);
  auto support = std::make_unique<services::SupportService>(services_node, config, logger);
  auto decision = std::make_unique<services::DecisionService>(services_node, config, logger);
  services::DdsNode cell(cell_config.dds, "bench-cell");
  auto writer =
      cell.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  std::mutex mutex;
  std::condition_variable arrived;
  std::uint64_t answered = 0;
  auto reader = cell.Subscribe<msg::CandidatesPubSubType>(services::topics::kCandidates,
                                                          services::profiles::kCandidates, [&](msg::Candidates&& c) {
                                                            std::lock_guard lock(mutex);
                                                            answered = std::max(answered, c.scan_id());
                                                            arrived.notify_all();
                                                          });
  while (writer.matched() == 0 || reader->matched() == 0 || support->graph_readers() == 0)
    std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(200ms);
  std::vector<double> ms;
  std::uint64_t scan = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    writer.Publish(services::ToDetectedMsg(scene, ++scan, Clock::now()));
    std::unique_lock lock(mutex);
    if (!arrived.wait_for(lock, 10s, [&] { return answered >= scan; })) {
      state.SkipWithError("no candidates within 10 s");
      break;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  if (!ms.empty()) Percentiles(state, ms, fmt::format("{}/{}", secured ? "secured" : "dds", state.range(0)));
  reader.reset();
}

constexpr std::uint32_t kCloudWidth = 640, kCloudHeight = 480;
constexpr int kClouds = 90;
constexpr int kCloudDomain = 139;

// The receiving process (this program run with --receive-clouds FD PROFILE): counts the intact
// clouds that arrive within 10 s and writes the count to FD.
int ReceiveCloudsFrom(int fd, const std::string& profile) {
  std::atomic<int> count{0};
  {
    services::DdsNode node(BenchConfig(kCloudDomain, profile).dds, "cloud-receiver");
    auto sub = node.Subscribe<sensor_msgs::msg::PointCloud2PubSubType>(
        services::topics::Points("kinect"), services::profiles::kSensorData, [&](sensor_msgs::msg::PointCloud2&& c) {
          count += c.data().size() == kCloudWidth * kCloudHeight * 16u ? 1 : 0;
        });
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end && count < kClouds) std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(300ms);
  }
  const int received = count;
  return write(fd, &received, sizeof received) == sizeof received ? 0 : 1;
}

// Clouds at 30 Hz to another process, with shared memory (arg 0) or over UDP only (arg 1);
// counts what arrives intact.
void BM_KinectCloudsAt30Hz(benchmark::State& state) {
  for (auto _ : state) {
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) {
      state.SkipWithError("pipe");
      return;
    }
    const std::string fd = std::to_string(pipe_fd[1]);
    const std::string profile = kCloudProfiles[state.range(0)];
    char* argv[] = {const_cast<char*>("pipeline_bench"), const_cast<char*>("--receive-clouds"),
                    const_cast<char*>(fd.c_str()), const_cast<char*>(profile.c_str()), nullptr};
    pid_t child = 0;
    if (posix_spawn(&child, "/proc/self/exe", nullptr, nullptr, argv, environ) != 0) {
      state.SkipWithError("cannot start the receiving process");
      return;
    }
    close(pipe_fd[1]);
    services::DdsNode node(BenchConfig(kCloudDomain, profile).dds, "cloud-sender");
    auto writer = node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                             services::profiles::kSensorData);
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while (writer.matched() == 0 && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(5ms);
    std::this_thread::sleep_for(300ms);
    const std::vector<Eigen::Vector3f> points(kCloudWidth * kCloudHeight, Eigen::Vector3f(0.1f, 0.2f, 1.5f));
    const std::vector<float> intensity(kCloudWidth * kCloudHeight, 100.0f);
    auto next = std::chrono::steady_clock::now();
    const auto start = next;
    for (int i = 0; i < kClouds; ++i) {
      writer.Publish(services::ToPointCloud2(points, intensity, kCloudWidth, kCloudHeight, "kinect", Clock::now()));
      next += std::chrono::microseconds(33333);
      std::this_thread::sleep_until(next);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    int received = 0;
    if (read(pipe_fd[0], &received, sizeof received) != sizeof received) received = -1;
    close(pipe_fd[0]);
    waitpid(child, nullptr, 0);
    state.counters["sent"] = kClouds;
    state.counters["received"] = received;
    state.counters["sent_hz"] = kClouds / seconds;
    state.counters["MB_per_s"] = kClouds * kCloudWidth * kCloudHeight * 16.0 / seconds / 1e6;
  }
}

BENCHMARK(BM_DirectCall)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ThroughDds)
    ->Args({10, 0})
    ->Args({50, 0})
    ->Args({10, 1})
    ->Args({50, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);
BENCHMARK(BM_KinectCloudsAt30Hz)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int ReceiveClouds(int fd, const std::string& profile) { return ReceiveCloudsFrom(fd, profile); }

}  // namespace pilesafe

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--receive-clouds")
    return pilesafe::ReceiveClouds(std::stoi(argv[2]), argv[3]);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nDDS overhead (p50 through the three services over DDS / p50 of the direct call):\n");
  for (int n : {10, 50}) {
    const auto d = pilesafe::g_p50_ms.find(fmt::format("direct/{}", n));
    const auto s = pilesafe::g_p50_ms.find(fmt::format("dds/{}", n));
    if (d != pilesafe::g_p50_ms.end() && s != pilesafe::g_p50_ms.end()) {
      std::printf("  %2d objects: %.3f ms / %.3f ms = %.2f\n", n, s->second, d->second, s->second / d->second);
    }
  }
  std::printf("DDS Security overhead (p50 secured / p50 plain, both over DDS):\n");
  for (int n : {10, 50}) {
    const auto p = pilesafe::g_p50_ms.find(fmt::format("dds/{}", n));
    const auto s = pilesafe::g_p50_ms.find(fmt::format("secured/{}", n));
    if (p != pilesafe::g_p50_ms.end() && s != pilesafe::g_p50_ms.end()) {
      std::printf("  %2d objects: %.3f ms / %.3f ms = %.2f\n", n, s->second, p->second, s->second / p->second);
    }
  }
  std::system(fmt::format("rm -rf /tmp/pilesafe_bench_security_{}", getpid()).c_str());
  return 0;
}
