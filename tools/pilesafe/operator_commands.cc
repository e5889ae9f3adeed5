// The operator's commands: health, a live table of every service and driver; watch, every
// ranking as the arm receives it and the decision service's liveliness (docs/interfaces.md);
// publish, a scene file fed to the cell as freshly stamped detections, as a detector would;
// web, a live page of the cell over HTTP.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "services/common/convert.h"
#include "services/common/process.h"
#include "services/common/service_config.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/web_page.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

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

/// hh:mm:ss.mmm (UTC) of Unix seconds `t`.
std::string ClockTime(double t) {
  const auto seconds = static_cast<std::time_t>(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  return fmt::format("{:02d}:{:02d}:{:02d}.{:03d}Z", utc.tm_hour, utc.tm_min, utc.tm_sec,
                     static_cast<int>((t - seconds) * 1000));
}

struct HealthOptions {
  std::string config_path;
  double seconds = 0.0;
  double silent_s = 5.0;
  bool json = false;
};

std::string StateName(std::uint8_t state) {
  switch (state) {
    case msg::Health_Constants::STARTING: return "STARTING";
    case msg::Health_Constants::OK: return "OK";
    case msg::Health_Constants::DEGRADED: return "DEGRADED";
    case msg::Health_Constants::STOPPING: return "STOPPING";
    default: return fmt::format("state {}", state);
  }
}

// A health message as `health --json` and the web page give it; time_s: when it was heard.
nlohmann::ordered_json HealthJson(const msg::Health& h, double time_s) {
  return {{"time_s", time_s},
          {"service", h.service()},
          {"state", StateName(h.state())},
          {"last_scan_id", h.last_scan_id()},
          {"processing_time_ms", h.processing_time_ms()},
          {"received", h.received()},
          {"published", h.published()},
          {"rejected", h.rejected()},
          {"detail", h.detail()},
          {"interface_version", h.interface_version()},
          {"software_version", h.software_version()}};
}

int RunHealth(const HealthOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  services::BlockShutdownSignals();
  services::DdsNode node(config.dds, "pilesafe-health");
  struct Seen {
    msg::Health health;
    double at_s = 0.0;  ///< received, this host's clock
  };
  std::mutex mutex;
  std::map<std::string, Seen> heard;  // by service name
  auto subscription = node.Subscribe<msg::HealthPubSubType>(
      services::topics::kHealth, services::profiles::kHealth, [&](msg::Health&& h) {
        const double now = Seconds(Clock::now());
        std::lock_guard lock(mutex);
        if (options.json) {
          std::fputs((HealthJson(h, now).dump() + "\n").c_str(), stdout);
          std::fflush(stdout);
        }
        const std::string name = h.service();
        heard[name] = {std::move(h), now};
      });
  fmt::print(stderr, "pilesafe health: {} on DDS domain {}; {}\n", services::topics::kHealth, config.dds.domain_id,
             options.seconds > 0.0 ? fmt::format("for {} s", options.seconds) : std::string("Ctrl-C stops"));
  if (options.json) {
    RunFor(options.seconds, [] {});
    return 0;
  }
  // The table: redrawn in place on a terminal, else printed once a second.
  const bool terminal = isatty(STDOUT_FILENO) != 0;
  auto next = std::chrono::steady_clock::now();
  RunFor(options.seconds, [&] {
    if (std::chrono::steady_clock::now() < next) return;
    next += std::chrono::seconds(1);
    const double now = Seconds(Clock::now());
    std::string table =
        fmt::format("pilesafe health, DDS domain {}, {}\n{:<22} {:<16} {:>8} {:>9} {:>8} {:>9} {:>8}  {:<22} {}\n",
                    config.dds.domain_id, ClockTime(now), "SERVICE", "STATE", "SCAN", "LAST MS", "RECEIVED",
                    "PUBLISHED", "REJECTED", "VERSION", "DETAIL");
    std::lock_guard lock(mutex);
    if (heard.empty()) table += "(no service or driver heard yet)\n";
    for (const auto& [name, seen] : heard) {
      const auto& h = seen.health;
      const double quiet = now - seen.at_s;
      const std::string state = quiet > options.silent_s ? fmt::format("SILENT {:.0f} s", quiet) : StateName(h.state());
      table +=
          fmt::format("{:<22} {:<16} {:>8} {:>9.1f} {:>8} {:>9} {:>8}  {:<22} {}\n", services::EscapeForLog(name, 22),
                      state, h.last_scan_id(), h.processing_time_ms(), h.received(), h.published(), h.rejected(),
                      services::EscapeForLog(h.software_version(), 22), services::EscapeForLog(h.detail(), 120));
    }
    if (terminal) table = "\x1b[H\x1b[J" + table;  // home, clear: the table in place
    std::fputs(table.c_str(), stdout);
    if (!terminal) std::fputs("\n", stdout);
    std::fflush(stdout);
  });
  return 0;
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
      fmt::print("{}  {}\n", ClockTime(event["time_s"].get<double>()), text);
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
  const Scene scene = ReadScene(options.scene_path);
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
  const auto start = std::chrono::steady_clock::now();
  bool matched = false;
  RunFor(options.seconds, [&] {
    if (!matched && writer.matched() > 0) {
      matched = true;
      fmt::print(stderr, "pilesafe publish: a subscriber matched after {:.2f} s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    while (std::chrono::steady_clock::now() >= next) {
      writer.Publish(services::ToDetectedMsg(scene, ++scan, Clock::now()));
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    }
  });
  fmt::print(stderr, "pilesafe publish: {} scans published; {} subscriber{} matched at the end\n", scan,
             writer.matched(), writer.matched() == 1 ? "" : "s");
  return 0;
}

struct WebOptions {
  std::string config_path;
  std::string bind = "127.0.0.1";
  int port = 8080;
  double seconds = 0.0;
};

// What the page shows, as the subscriptions last saw it (kWebPage reads it from /state.json).
class WebState {
 public:
  void Candidates(const msg::Candidates& c) {
    nlohmann::ordered_json ranking = nlohmann::ordered_json::array();
    for (const auto& r : c.ranking()) {
      ranking.push_back({{"id", r.id()},
                         {"object_class", r.object_class()},
                         {"p_safe", r.p_safe()},
                         {"expected_cost", r.expected_cost()},
                         {"would_move", r.would_move()}});
    }
    nlohmann::ordered_json out{{"decision_id", c.decision_id()},
                               {"scan_id", c.scan_id()},
                               {"status", CodeName(c.status().code())},
                               {"reason", c.status().reason()},
                               {"scan_age_s", Seconds(Clock::now()) - Seconds(services::FromTime(c.header().stamp()))},
                               {"ranking", std::move(ranking)},
                               {"unexplained", c.unexplained()}};
    std::lock_guard lock(mutex_);
    candidates_ = std::move(out);
  }
  void Markers(const visualization_msgs::msg::MarkerArray& array) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& m : array.markers()) {
      if (m.action() == visualization_msgs::msg::Marker_Constants::DELETEALL) {
        out.clear();
        continue;
      }
      nlohmann::ordered_json points = nlohmann::ordered_json::array();
      for (const auto& p : m.points()) points.push_back({p.x(), p.y(), p.z()});
      const auto& q = m.pose().orientation();
      out.push_back({{"ns", m.ns()},
                     {"id", m.id()},
                     {"type", m.type()},
                     {"p", {m.pose().position().x(), m.pose().position().y(), m.pose().position().z()}},
                     {"q", {q.w(), q.x(), q.y(), q.z()}},
                     {"scale", {m.scale().x(), m.scale().y(), m.scale().z()}},
                     {"color", {m.color().r(), m.color().g(), m.color().b(), m.color().a()}},
                     {"points", std::move(points)},
                     {"text", m.text()}});
    }
    std::lock_guard lock(mutex_);
    markers_ = std::move(out);
  }
  void Health(const msg::Health& h) {
    std::lock_guard lock(mutex_);
    health_[h.service()] = HealthJson(h, Seconds(Clock::now()));
  }
  std::string Json() const {
    const double now = Seconds(Clock::now());
    std::lock_guard lock(mutex_);
    nlohmann::ordered_json health = nlohmann::ordered_json::array();
    for (auto [name, h] : health_) {
      h["age_s"] = now - h["time_s"].get<double>();
      health.push_back(std::move(h));
    }
    return nlohmann::ordered_json{
        {"time_s", now}, {"candidates", candidates_}, {"markers", markers_}, {"health", health}}
        .dump();
  }

 private:
  mutable std::mutex mutex_;
  nlohmann::ordered_json candidates_;  // null until the first decision
  nlohmann::ordered_json markers_ = nlohmann::ordered_json::array();
  std::map<std::string, nlohmann::ordered_json> health_;
};

// Answers one HTTP/1.1 request on `client` and closes it: GET / (the page), GET /state.json.
void Answer(int client, const WebState& state) {
  std::string request;
  char buffer[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 16384) {
    pollfd ready{client, POLLIN, 0};
    if (poll(&ready, 1, 2000) <= 0) break;
    const ssize_t n = read(client, buffer, sizeof buffer);
    if (n <= 0) break;
    request.append(buffer, static_cast<size_t>(n));
  }
  const auto line_end = request.find("\r\n");
  std::istringstream line(request.substr(0, line_end));
  std::string method, path;
  line >> method >> path;
  std::string status = "200 OK", type = "text/html; charset=utf-8", body;
  if (method != "GET") {
    status = "405 Method Not Allowed", type = "text/plain", body = "GET only\n";
  } else if (path == "/" || path == "/index.html") {
    body = kWebPage;
  } else if (path == "/state.json") {
    type = "application/json", body = state.Json();
  } else {
    status = "404 Not Found", type = "text/plain", body = "not found: " + path + "\n";
  }
  const std::string response = fmt::format(
      "HTTP/1.1 {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n{}",
      status, type, body.size(), body);
  for (size_t sent = 0; sent < response.size();) {
    const ssize_t n = send(client, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<size_t>(n);
  }
  close(client);
}

int RunWeb(const WebOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(options.port));
  if (inet_pton(AF_INET, options.bind.c_str(), &address.sin_addr) != 1) {
    throw InputError(fmt::format("--bind {}: not an IPv4 address", options.bind));
  }
  const int listener = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int yes = 1;
  setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  if (listener < 0 || bind(listener, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
      listen(listener, 16) != 0) {
    const std::string why = std::strerror(errno);
    if (listener >= 0) close(listener);
    throw InputError(fmt::format("cannot listen on {}:{}: {}", options.bind, options.port, why));
  }
  services::BlockShutdownSignals();  // before DDS starts its threads
  services::DdsNode node(config.dds, "pilesafe-web");
  WebState state;
  auto candidates =
      node.Subscribe<msg::CandidatesPubSubType>(services::topics::kCandidates, services::profiles::kCandidates,
                                                [&](msg::Candidates&& c) { state.Candidates(c); });
  auto markers = node.Subscribe<visualization_msgs::msg::MarkerArrayPubSubType>(
      services::topics::kMarkers, services::profiles::kLatched,
      [&](visualization_msgs::msg::MarkerArray&& m) { state.Markers(m); });
  auto health = node.Subscribe<msg::HealthPubSubType>(services::topics::kHealth, services::profiles::kHealth,
                                                      [&](msg::Health&& h) { state.Health(h); });
  std::jthread server([&](std::stop_token stop) {
    while (!stop.stop_requested()) {
      pollfd ready{listener, POLLIN, 0};
      if (poll(&ready, 1, 100) <= 0) continue;
      if (const int client = accept4(listener, nullptr, nullptr, SOCK_CLOEXEC); client >= 0) Answer(client, state);
    }
  });
  fmt::print(stderr, "pilesafe web: http://{}:{}/ for DDS domain {}; {}\n", options.bind, options.port,
             config.dds.domain_id,
             options.seconds > 0.0 ? fmt::format("for {} s", options.seconds) : std::string("Ctrl-C stops"));
  RunFor(options.seconds, [] {});
  server.request_stop();
  server.join();
  close(listener);
  return 0;
}

}  // namespace

void DeclareServiceConfigOption(Arguments& args, std::string* config_path) {
  args.Add({.names = "--config",
            .target = config_path,
            .help = "Service config naming the DDS domain and profile",
            .required = true,
            .check = {.existing_file = true}});
}

void DeclareSecondsOption(Arguments& args, double* seconds) {
  args.Add({.names = "--seconds",
            .target = seconds,
            .help = "Stop after this many seconds (0: at Ctrl-C)",
            .check = {.min = 0.0}});
}

Command WebCommand() {
  auto o = std::make_shared<WebOptions>();
  return {"web",
          "Serve a live web page of the cell: the pile in 3D as the decision's markers draw it, the ranking, the "
          "unexplained objects and every service's health (GET / and /state.json); Ctrl-C stops.",
          [o](Arguments& args) {
            DeclareServiceConfigOption(args, &o->config_path);
            args.Add({.names = "--bind", .target = &o->bind, .help = "IPv4 address to listen on (0.0.0.0: every one)"});
            args.Add({.names = "--port", .target = &o->port, .help = "TCP port", .check = {.min = 1, .max = 65535}});
            DeclareSecondsOption(args, &o->seconds);
          },
          [o] { return RunWeb(*o); }};
}

Command HealthCommand() {
  auto o = std::make_shared<HealthOptions>();
  return {"health",
          "A live table of every service and driver on rt/pilesafe/health: state, last scan, processing time, "
          "counters, version, detail; redrawn in place on a terminal; Ctrl-C stops.",
          [o](Arguments& args) {
            DeclareServiceConfigOption(args, &o->config_path);
            DeclareSecondsOption(args, &o->seconds);
            args.Add({.names = "--silent-s",
                      .target = &o->silent_s,
                      .help = "A service not heard for this long is shown SILENT",
                      .check = {.positive = true}});
            args.Flag("--json", &o->json,
                      "One JSON object per health message on stdout instead of the table (time_s: this host's clock, "
                      "Unix s)");
          },
          [o] { return RunHealth(*o); }};
}

Command WatchCommand() {
  auto o = std::make_shared<WatchOptions>();
  return {"watch",
          "Print every ranking on rt/pilesafe/decision/candidates as it arrives (status, best candidate, age of its "
          "scan), and when the decision service's liveliness is lost or back; Ctrl-C stops.",
          [o](Arguments& args) {
            DeclareServiceConfigOption(args, &o->config_path);
            DeclareSecondsOption(args, &o->seconds);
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
            DeclareServiceConfigOption(args, &o->config_path);
            args.Add({.names = "--rate",
                      .target = &o->rate_hz,
                      .help = "Detections per second",
                      .check = {.min = 0.01, .max = 100.0}});
            DeclareSecondsOption(args, &o->seconds);
          },
          [o] { return RunPublish(*o); }};
}

}  // namespace pilesafe::cli
