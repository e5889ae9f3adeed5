// pilesafe soak: the whole cell for a long time. pilesafed runs as a child process, and this
// command plays the sensor and the detection: a fixed Kinect-size cloud at 30 Hz, and a
// detection once a second. It reports, per interval, pilesafed's resident memory, the latency
// from detection to candidates, and the missed and stale decisions (docs/testing.md, "Soak").
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/metrics/metrics.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/convert.h"
#include "services/common/point_cloud.h"
#include "services/common/process.h"
#include "services/common/service_config.h"
#include "tools/pilesafe/commands.h"

extern char** environ;

namespace pilesafe::cli {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;
using SteadyClock = std::chrono::steady_clock;

// Resident memory of a process, MB (VmRSS of /proc/PID/status); -1 when unreadable.
double ResidentMb(pid_t pid) {
  std::ifstream status(fmt::format("/proc/{}/status", pid));
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
    status.ignore(4096, '\n');
  }
  return -1.0;
}

// 20 boxes in ten columns of two on a floor: exact contacts, a ranking every time.
Scene Columns() {
  Scene scene;
  scene.name = "soak-columns";
  SceneObject floor;
  floor.id = "floor";
  floor.is_static = true;
  floor.shape = Box{{10, 10, 0.2}};
  floor.pose = {{0, 0, -0.1}, Eigen::Quaterniond::Identity()};
  floor.object_class = "floor";
  scene.objects.push_back(floor);
  for (int c = 0; c < 10; ++c) {
    for (int level = 0; level < 2; ++level) {
      SceneObject box;
      box.id = fmt::format("B{}", 2 * c + level + 1);
      box.shape = Box{{0.4, 0.4, 0.3}};
      box.pose = {{(c % 4) * 0.45, (c / 4) * 0.45, 0.15 + 0.3 * level}, Eigen::Quaterniond::Identity()};
      scene.objects.push_back(box);
    }
  }
  return scene;
}

struct Interval {
  double end_s = 0;
  double rss_mb = 0;
  int detections = 0;
  int answered = 0;
  int missed = 0;  ///< no candidates within max_age_s
  int stale = 0;   ///< candidates with a STALE or INCONSISTENT status, or for a scan older than one answered before
  double p50_ms = 0, p99_ms = 0;
  int clouds = 0;
};

}  // namespace

int RunSoak(const SoakOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  const Scene scene = options.scene.empty() ? Columns() : ReadScene(options.scene);
  std::string pilesafed = options.pilesafed;
  if (pilesafed.empty()) {
    pilesafed = (std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path().parent_path() /
                 "services/pilesafed")
                    .string();
    if (!std::filesystem::exists(pilesafed)) {
      pilesafed = (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "pilesafed").string();
    }
  }
  if (!std::filesystem::exists(pilesafed)) throw InputError("no pilesafed at " + pilesafed + " (--pilesafed)");

  services::BlockShutdownSignals();
  pid_t daemon = 0;
  {
    std::vector<std::string> argv = {pilesafed, "--config", options.config_path};
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&daemon, pilesafed.c_str(), nullptr, nullptr, args.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + pilesafed);
    }
  }
  services::DdsNode node(config.dds, "pilesafe-soak");
  const std::string sensor = config.support.reference_sensor;
  auto points = node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points(sensor),
                                                                           services::profiles::kSensorData);
  auto mounting = node.CreateWriter<geometry_msgs::msg::PoseStampedPubSubType>(services::topics::Mounting(sensor),
                                                                               services::profiles::kLatched);
  auto detected =
      node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);

  std::mutex mutex;
  std::map<std::uint64_t, SteadyClock::time_point> sent;  // scans not answered yet
  std::vector<double> latencies_ms;
  int answered = 0, stale = 0;
  std::uint64_t newest_answered = 0;
  auto candidates = node.Subscribe<msg::CandidatesPubSubType>(
      services::topics::kCandidates, services::profiles::kCandidates, [&](msg::Candidates&& c) {
        std::lock_guard lock(mutex);
        const auto code = c.status().code();
        if (c.ranking().empty() && code == msg::Status_Constants::OK) return;  // a withdrawal
        if (code == msg::Status_Constants::STALE_INPUT || code == msg::Status_Constants::INCONSISTENT_INPUT ||
            c.scan_id() < newest_answered) {
          ++stale;
        }
        const auto it = sent.find(c.scan_id());
        if (it == sent.end()) return;
        latencies_ms.push_back(std::chrono::duration<double, std::milli>(SteadyClock::now() - it->second).count());
        sent.erase(it);
        ++answered;
        newest_answered = std::max(newest_answered, c.scan_id());
      });

  // pilesafed's endpoints found, and a second for its own to find each other.
  const auto give_up = SteadyClock::now() + std::chrono::seconds(30);
  while (detected.matched() == 0 || candidates->matched() == 0 || points.matched() == 0) {
    if (SteadyClock::now() > give_up) {
      kill(daemon, SIGTERM);
      waitpid(daemon, nullptr, 0);
      throw std::runtime_error("pilesafed's endpoints were not found within 30 s on DDS domain " +
                               std::to_string(config.dds.domain_id));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  Pose X_WS;
  X_WS.p_WB = {-1.5, 0.0, 1.6};
  mounting.Publish(services::ToPoseStamped(X_WS, sensor, Clock::now()));
  std::atomic<bool> stop{false};
  std::atomic<int> clouds{0};
  // The fixed frame source: a 640 × 480 cloud (x, y, z, intensity: 4.9 MB) at --cloud-hz.
  std::jthread frames([&] {
    const std::uint32_t width = 640, height = 480;
    std::vector<Eigen::Vector3f> cloud(width * height);
    for (std::uint32_t v = 0; v < height; ++v) {
      for (std::uint32_t u = 0; u < width; ++u) {
        cloud[v * width + u] = {2.0f, (u - 320.0f) / 400.0f, (240.0f - v) / 400.0f};
      }
    }
    const std::vector<float> intensity(cloud.size(), 100.0f);
    const auto period =
        std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(1.0 / options.cloud_hz));
    auto next = SteadyClock::now();
    while (!stop) {
      points.Publish(services::ToPointCloud2(cloud, intensity, width, height, sensor, Clock::now()));
      ++clouds;
      next += period;
      std::this_thread::sleep_until(next);
    }
  });

  const double max_age_s = config.decision.max_age_s;
  const auto start = SteadyClock::now();
  const auto total = std::chrono::duration<double>(options.minutes * 60.0);
  std::vector<Interval> intervals;
  std::uint64_t scan = 0;
  int missed_total = 0;
  fmt::print(stderr, "pilesafe soak: pilesafed (pid {}) on DDS domain {} for {} min, {} clouds/s and 1 detection/s\n",
             daemon, config.dds.domain_id, options.minutes, options.cloud_hz);
  Interval current;
  int signal = 0;
  auto next_detection = start;
  auto next_report =
      start + std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(options.interval_s));
  while (SteadyClock::now() - start < total && signal == 0) {
    if (SteadyClock::now() >= next_detection) {
      {
        std::lock_guard lock(mutex);
        sent[++scan] = SteadyClock::now();
      }
      detected.Publish(services::ToDetectedMsg(scene, scan, Clock::now()));
      ++current.detections;
      next_detection += std::chrono::seconds(1);
    }
    if (SteadyClock::now() >= next_report) {
      std::lock_guard lock(mutex);
      for (auto it = sent.begin(); it != sent.end();) {  // unanswered beyond max age: missed
        if (std::chrono::duration<double>(SteadyClock::now() - it->second).count() > max_age_s) {
          ++current.missed;
          it = sent.erase(it);
        } else {
          ++it;
        }
      }
      current.end_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
      current.rss_mb = ResidentMb(daemon);
      current.answered = answered;
      current.stale = stale;
      current.p50_ms = metrics::Percentile(latencies_ms, 0.5);
      current.p99_ms = metrics::Percentile(latencies_ms, 0.99);
      current.clouds = clouds.exchange(0);
      missed_total += current.missed;
      std::FILE* lines = options.json ? stderr : stdout;  // stdout holds the JSON document alone
      fmt::print(lines,
                 "{:7.0f} s  rss {:7.1f} MB  detections {:4d}  answered {:4d}  p50 {:7.1f} ms  p99 {:7.1f} ms  missed "
                 "{:2d}  stale {:2d}  clouds {:5d}\n",
                 current.end_s, current.rss_mb, current.detections, current.answered, current.p50_ms, current.p99_ms,
                 current.missed, current.stale, current.clouds);
      std::fflush(lines);
      intervals.push_back(current);
      current = {};
      answered = stale = 0;
      latencies_ms.clear();
      next_report +=
          std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(options.interval_s));
    }
    signal = services::WaitForShutdownSignal(0.02);
  }
  stop = true;
  frames.join();
  candidates.reset();
  kill(daemon, SIGTERM);
  int status = 0;
  waitpid(daemon, &status, 0);

  // Growth after warm-up: a least-squares line through the intervals after the first.
  double growth = 0.0;
  if (intervals.size() >= 3) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 1; i < intervals.size(); ++i) {
      const double x = intervals[i].end_s / 600.0, y = intervals[i].rss_mb;
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    growth = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  int stale_total = 0, detections = 0, answered_total = 0;
  for (const auto& i : intervals) {
    stale_total += i.stale;
    detections += i.detections;
    answered_total += i.answered;
  }
  const bool clean_exit = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (options.json) {
    nlohmann::ordered_json j = {{"minutes", options.minutes},
                                {"detections", detections},
                                {"answered", answered_total},
                                {"missed", missed_total},
                                {"stale", stale_total},
                                {"rss_growth_mb_per_10_min", growth},
                                {"pilesafed_exit_clean", clean_exit},
                                {"intervals", nlohmann::json::array()}};
    for (const auto& i : intervals) {
      j["intervals"].push_back({{"end_s", i.end_s},
                                {"rss_mb", i.rss_mb},
                                {"p50_ms", i.p50_ms},
                                {"p99_ms", i.p99_ms},
                                {"missed", i.missed},
                                {"stale", i.stale},
                                {"clouds", i.clouds}});
    }
    std::cout << j.dump(2) << "\n";
  }
  fmt::print(stderr,
             "pilesafe soak: {} detections, {} answered, {} missed, {} stale; resident memory after warm-up grows "
             "{:.2f} MB per 10 min; pilesafed {}\n",
             detections, answered_total, missed_total, stale_total, growth,
             clean_exit ? "stopped cleanly" : "did not stop cleanly");
  return missed_total == 0 && stale_total == 0 && clean_exit ? 0 : 1;
}

Command SoakCommand() {
  auto o = std::make_shared<SoakOptions>();
  return {"soak",
          "Run pilesafed for a long time under a fixed Kinect-size cloud stream and a detection per second; report "
          "its resident memory, latency p50/p99, missed and stale decisions per interval.",
          [o](Arguments& args) {
            args.Add({.names = "--config",
                      .target = &o->config_path,
                      .help = "Service config of pilesafed and of this command (DDS domain, profile, limits)",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Add({.names = "--minutes", .target = &o->minutes, .help = "How long", .check = {.positive = true}});
            args.Add({.names = "--interval-s",
                      .target = &o->interval_s,
                      .help = "Seconds between report lines",
                      .check = {.positive = true}});
            args.Add({.names = "--cloud-hz",
                      .target = &o->cloud_hz,
                      .help = "Clouds per second on the reference sensor's points topic",
                      .check = {.min = 0.1, .max = 100.0}});
            args.Add({.names = "--scene",
                      .target = &o->scene,
                      .help = "Scene file of the detections (default: 20 boxes in columns of two)",
                      .check = {.existing_file = true}});
            args.Add({.names = "--pilesafed",
                      .target = &o->pilesafed,
                      .help = "The pilesafed program (default: the one beside this program)"});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunSoak(*o); }};
}

}  // namespace pilesafe::cli
