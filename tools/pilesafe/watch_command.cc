// pilesafe watch and pilesafe publish: the arm's and the detector's ends of the cell, for an
// operator or a test on a host of its own. watch prints every ranking as it arrives and the
// decision service's liveliness (docs/interfaces.md); publish feeds a scene file to the cell
// as detections, freshly stamped, as a detector would.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/io/scene_io.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "services/common/convert.h"
#include "services/common/process.h"
#include "services/common/service_config.h"
#include "tools/pilesafe/commands.h"

namespace pilesafe::cli {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;

double Seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

std::string CodeName(std::uint8_t code) {
  return code <= static_cast<std::uint8_t>(StageStatus::kInternal)
             ? std::string(StageStatusName(static_cast<StageStatus>(code)))
             : fmt::format("status {}", code);
}

/// Runs until a shutdown signal or, when `seconds` > 0, for that long; `tick` every 0.1 s.
template <class Tick>
void RunFor(double seconds, Tick tick) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (true) {
    tick();
    const double left =
        seconds > 0.0 ? std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count() : 0.1;
    if (left <= 0.0 || services::WaitForShutdownSignal(std::min(left, 0.1)) != 0) return;
  }
}

struct WatchOptions {
  std::string config_path;
  double seconds = 0.0;
  bool json = false;
};

int RunWatch(const WatchOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  services::BlockShutdownSignals();  // before DDS starts its threads
  services::DdsNode node(config.dds, "pilesafe-watch");
  std::mutex out;
  const auto print = [&](const nlohmann::ordered_json& event, const std::string& text) {
    std::lock_guard lock(out);
    if (options.json) {
      std::fputs((event.dump() + "\n").c_str(), stdout);
    } else {
      const double t = event["time_s"].get<double>();
      const auto seconds = static_cast<std::time_t>(t);
      std::tm utc{};
      gmtime_r(&seconds, &utc);
      fmt::print("{:02d}:{:02d}:{:02d}.{:03d}Z  {}\n", utc.tm_hour, utc.tm_min, utc.tm_sec,
                 static_cast<int>((t - seconds) * 1000), text);
    }
    std::fflush(stdout);
  };
  auto candidates = node.Subscribe<msg::CandidatesPubSubType>(
      services::topics::kCandidates, services::profiles::kCandidates, [&](msg::Candidates&& c) {
        const Clock::time_point now = Clock::now();
        const double age = Seconds(now) - Seconds(services::FromTime(c.header().stamp()));
        const std::string status = CodeName(c.status().code());
        nlohmann::ordered_json event{{"time_s", Seconds(now)},
                                     {"event", "candidates"},
                                     {"decision_id", c.decision_id()},
                                     {"scan_id", c.scan_id()},
                                     {"status", status},
                                     {"reason", c.status().reason()},
                                     {"scan_age_s", age},
                                     {"candidates", c.ranking().size()},
                                     {"best", nullptr}};
        if (!c.ranking().empty()) event["best"] = c.ranking()[0].id();
        std::string text = fmt::format("decision {}, {}: {}", c.decision_id(), services::ScanName(c.scan_id()), status);
        if (!c.ranking().empty()) {
          text += fmt::format(", {} candidates, best \"{}\" (p_safe {:.3f})", c.ranking().size(),
                              services::EscapeForLog(c.ranking()[0].id()), c.ranking()[0].p_safe());
        }
        if (!c.status().reason().empty()) text += ": " + services::EscapeForLog(c.status().reason());
        print(event, text + fmt::format("; the scan is {:.2f} s old", age));
      });
  fmt::print(stderr, "pilesafe watch: {} on DDS domain {}; {}\n", services::topics::kCandidates, config.dds.domain_id,
             options.seconds > 0.0 ? fmt::format("for {} s", options.seconds) : std::string("Ctrl-C stops"));
  int alive = -1;  // the decision service's live writers; -1 before the first look
  RunFor(options.seconds, [&] {
    const int now_alive = candidates->alive_writers();
    if (now_alive == alive) return;
    if (alive >= 0 || now_alive > 0) {
      print({{"time_s", Seconds(Clock::now())}, {"event", "liveliness"}, {"alive_writers", now_alive}},
            now_alive > 0 ? fmt::format("decision service alive ({} writer{})", now_alive, now_alive == 1 ? "" : "s")
                          : std::string("decision service lost: no live writer of the candidates"));
    }
    alive = now_alive;
  });
  return 0;
}

struct PublishOptions {
  std::string scene_path;
  std::string config_path;
  double rate_hz = 1.0;
  double seconds = 0.0;
};

int RunPublish(const PublishOptions& options) {
  const Scene scene = ReadSceneFile(options.scene_path);
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  services::BlockShutdownSignals();
  services::DdsNode node(config.dds, "pilesafe-publish");
  auto writer =
      node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  fmt::print(stderr, "pilesafe publish: {} ({} objects, {}) on {} at {} Hz, DDS domain {}; {}\n", options.scene_path,
             scene.objects.size(), scene.complete ? "complete" : "incomplete", services::topics::kDetected,
             options.rate_hz, config.dds.domain_id,
             options.seconds > 0.0 ? fmt::format("for {} s", options.seconds) : std::string("Ctrl-C stops"));
  const auto period = std::chrono::duration<double>(1.0 / options.rate_hz);
  auto next = std::chrono::steady_clock::now();
  std::uint64_t scan = 0;
  RunFor(options.seconds, [&] {
    while (std::chrono::steady_clock::now() >= next) {
      writer.Publish(services::ToDetectedMsg(scene, ++scan, Clock::now()));
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    }
  });
  fmt::print(stderr, "pilesafe publish: {} scans published\n", scan);
  return 0;
}

}  // namespace

Command WatchCommand() {
  auto o = std::make_shared<WatchOptions>();
  return {"watch",
          "Print every ranking on rt/pilesafe/decision/candidates as it arrives (status, best candidate, age of its "
          "scan), and when the decision service's liveliness is lost or back; Ctrl-C stops.",
          [o](Arguments& args) {
            args.Add({.names = "--config",
                      .target = &o->config_path,
                      .help = "Service config naming the DDS domain and profile",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Add({.names = "--seconds",
                      .target = &o->seconds,
                      .help = "Stop after this many seconds (0: at Ctrl-C)",
                      .check = {.min = 0.0}});
            args.Flag("--json", &o->json, "One JSON object per line on stdout (time_s: this host's clock, Unix s)");
          },
          [o] { return RunWatch(*o); }};
}

Command PublishCommand() {
  auto o = std::make_shared<PublishOptions>();
  return {"publish",
          "Publish a scene file as detections on rt/pilesafe/objects/detected, scan ids from 1, stamped now, at a "
          "fixed rate: the cell without sensors; Ctrl-C stops.",
          [o](Arguments& args) {
            args.Add({.names = "scene",
                      .target = &o->scene_path,
                      .help = "Scene file (docs/design.md, \"Scene files\")",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Add({.names = "--config",
                      .target = &o->config_path,
                      .help = "Service config naming the DDS domain and profile",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Add({.names = "--rate",
                      .target = &o->rate_hz,
                      .help = "Detections per second",
                      .check = {.min = 0.01, .max = 100.0}});
            args.Add({.names = "--seconds",
                      .target = &o->seconds,
                      .help = "Stop after this many seconds (0: at Ctrl-C)",
                      .check = {.min = 0.0}});
          },
          [o] { return RunPublish(*o); }};
}

}  // namespace pilesafe::cli
