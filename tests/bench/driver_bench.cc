// Kinect-size clouds (640 × 480, x y z intensity: 4.9 MB) from a driver to a subscriber over
// loopback DDS (shared memory), at the Kinect's 30 Hz for 5 s: the achieved rate against
// 30 Hz and the latency from the cloud's stamp to its arrival, deserialized. Two sources
// behind the same SensorDriver: arg 0 the simulated Kinect ray-casting a 20-object pile
// (build/demo_pile.json's kind: generated), arg 1 a source handing out one fixed frame at
// 30 Hz, as a device backend would — the reference for what the driver and DDS cost alone.
//
//   build/release/tests/bench/driver_bench
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "core/io/scene_io.h"
#include "core/sim/pile_generator.h"
#include "core/sim/range_sensor.h"
#include "drivers/common/sensor_driver.h"
#include "drivers/common/sim_source.h"
#include "services/common/convert.h"
#include "services/common/process.h"
#include "services/common/service_config.h"

namespace pilesafe {
namespace {

using namespace std::chrono_literals;
constexpr int kDomain = 61;

// One fixed frame every 1/30 s, as a device that delivers frames at its own pace.
class FixedFrameSource final : public drivers::FrameSource {
 public:
  explicit FixedFrameSource(drivers::Frame frame) : frame_(std::move(frame)) {}
  std::optional<drivers::Frame> Next(std::chrono::milliseconds timeout) override {
    const auto now = std::chrono::steady_clock::now();
    if (next_ > now) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(next_ - now, timeout));
      if (std::chrono::steady_clock::now() < next_) return std::nullopt;
    }
    next_ = std::max(next_, now) + 33333us;
    return frame_;
  }
  std::uint64_t dropped() const override { return 0; }
  std::string description() const override { return "fixed frame"; }

 private:
  drivers::Frame frame_;
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now();
};

void BM_KinectDriverToSubscriber(benchmark::State& state) {
  const bool simulated = state.range(0) == 0;
  const std::string scene_path = "/tmp/driver_bench_pile.json";
  PileOptions pile;
  pile.kind = "mix";
  pile.objects = 20;
  pile.seed = 1;
  WriteSceneFile(GeneratePile(pile), scene_path);
  const RangeSensor kinect = SensorByName("kinect");
  for (auto _ : state) {
    const auto service = services::ParseServiceConfig(
        fmt::format(R"({{"dds": {{"domain_id": {}, "participant_profile": "pilesafe_loopback"}}}})", kDomain),
        "bench config", ".");
    drivers::DriverConfig config;
    config.dds = service.dds;
    config.backend = simulated ? "sim" : "device";
    config.frame_id = "kinect";
    config.X_WS = DefaultSensorPose();
    config.rate_hz = 30.0;
    config.scene = scene_path;
    const RangeScan scan = SimulateScan(ReadScene(scene_path), kinect, config.X_WS, 1);
    const drivers::Frame frame{scan.width, scan.height, scan.points_S, scan.intensity, std::nullopt};
    const drivers::DeviceOpener fixed = [&](const drivers::DriverConfig&, const RangeSensor&) {
      return std::make_unique<FixedFrameSource>(frame);
    };

    services::DdsNode receiver(config.dds, "bench-receiver");
    std::mutex mutex;
    std::vector<double> latencies_ms;
    auto subscription = receiver.Subscribe<sensor_msgs::msg::PointCloud2PubSubType>(
        services::topics::Points("kinect"), services::profiles::kSensorData,
        [&](sensor_msgs::msg::PointCloud2&& cloud) {
          const double ms = std::chrono::duration<double, std::milli>(services::Clock::now() -
                                                                      services::FromTime(cloud.header().stamp()))
                                .count();
          std::lock_guard lock(mutex);
          latencies_ms.push_back(ms);
        });
    services::DdsNode node(config.dds, "bench-driver");
    auto driver = std::make_unique<drivers::SensorDriver>(
        node, config, kinect, fixed, services::MakeLogger("bench", "warn"), drivers::OpenSimSource);
    std::this_thread::sleep_for(1s);  // discovery and the first frames
    {
      std::lock_guard lock(mutex);
      latencies_ms.clear();
    }
    const std::uint64_t published_before = driver->frames();
    std::this_thread::sleep_for(5s);
    const std::uint64_t published = driver->frames() - published_before;
    std::vector<double> ms;
    {
      std::lock_guard lock(mutex);
      ms = latencies_ms;
    }
    driver.reset();
    std::sort(ms.begin(), ms.end());
    state.counters["published_Hz"] = published / 5.0;
    state.counters["received_Hz"] = ms.size() / 5.0;
    state.counters["of_30Hz"] = ms.size() / 5.0 / 30.0;
    state.counters["latency_median_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
    state.counters["latency_p95_ms"] = ms.empty() ? 0.0 : ms[ms.size() * 95 / 100];
  }
}
BENCHMARK(BM_KinectDriverToSubscriber)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pilesafe

BENCHMARK_MAIN();
