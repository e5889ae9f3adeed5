// Recording Kinect-size clouds (640 × 480, x y z intensity: 4.9 MB) from a publisher over
// loopback DDS (shared memory), at 30 Hz and as fast as the publisher can write. Reference,
// in the same run: a subscriber that only counts what arrives (typed, deserialized). The
// recorder keeps the raw bytes and writes them to a capture file in /tmp.
//
//   build/release/tests/bench/capture_bench
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/capture/capture.h"
#include "services/common/point_cloud.h"
#include "services/common/service_config.h"

namespace pilesafe {
namespace {

using namespace std::chrono_literals;
constexpr int kDomain = 60;
constexpr int kClouds = 90;
constexpr int kWidth = 640, kHeight = 480;

services::ServiceConfig Config() {
  return services::ParseServiceConfig(
      fmt::format(R"({{"dds": {{"domain_id": {}, "participant_profile": "pilesafe_loopback"}}, "log_level": "warn"}})",
                  kDomain),
      "bench config", ".");
}

// arg 0: 0 counting subscriber, 1 recorder; arg 1: 0 at 30 Hz, 1 as fast as possible.
void BM_RecordClouds(benchmark::State& state) {
  const bool record = state.range(0) == 1;
  const bool paced = state.range(1) == 0;
  const std::filesystem::path file = std::filesystem::temp_directory_path() / fmt::format("bench_{}.capture", getpid());
  for (auto _ : state) {
    const auto config = Config();
    services::DdsNode receiver(config.dds, "bench-receiver");
    std::atomic<int> counted{0};
    std::unique_ptr<services::Subscription> subscription;
    std::unique_ptr<services::CaptureRecorder> recorder;
    if (record) {
      recorder = std::make_unique<services::CaptureRecorder>(
          receiver, file, std::vector<std::string>{services::topics::Points("kinect")});
    } else {
      subscription = receiver.Subscribe<sensor_msgs::msg::PointCloud2PubSubType>(
          services::topics::Points("kinect"), services::profiles::kSensorData,
          [&](sensor_msgs::msg::PointCloud2&&) { ++counted; });
    }
    services::DdsNode sender(config.dds, "bench-sender");
    auto writer = sender.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                               services::profiles::kSensorData);
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while (writer.matched() == 0 && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(5ms);
    std::this_thread::sleep_for(300ms);
    const std::vector<Eigen::Vector3f> points(kWidth * kHeight, Eigen::Vector3f(0.1f, 0.2f, 1.5f));
    const std::vector<float> intensity(kWidth * kHeight, 100.0f);
    const auto cloud = services::ToPointCloud2(points, intensity, kWidth, kHeight, "kinect", services::Clock::now());
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    for (int i = 0; i < kClouds; ++i) {
      writer.Publish(cloud);
      if (paced) {
        next += 33333us;
        std::this_thread::sleep_until(next);
      }
    }
    const auto received = [&] { return record ? static_cast<int>(recorder->samples()) : counted.load(); };
    for (auto until = std::chrono::steady_clock::now() + 10s;
         received() < kClouds && std::chrono::steady_clock::now() < until;) {
      std::this_thread::sleep_for(5ms);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.counters["sent"] = kClouds;
    state.counters["received"] = received();
    state.counters["received_MB_per_s"] = received() * (kWidth * kHeight * 16.0) / seconds / 1e6;
    recorder.reset();
    subscription.reset();
  }
  std::filesystem::remove(file);
}
BENCHMARK(BM_RecordClouds)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pilesafe

BENCHMARK_MAIN();
