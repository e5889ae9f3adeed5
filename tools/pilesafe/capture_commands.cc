// pilesafe record, replay and capture info: topics captured as raw bytes.
#include <poll.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "services/capture/capture.h"
#include "services/capture/mcap_export.h"
#include "services/common/process.h"
#include "services/common/service_config.h"
#include "tools/pilesafe/commands.h"

namespace pilesafe::cli {
int RunRecord(const RecordOptions& options) {
  std::vector<std::string> topics = options.topics;
  if (topics.empty()) {
    for (const auto& t : services::KnownTopics()) topics.push_back(t.name);
  }
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  services::BlockShutdownSignals();  // before DDS starts its threads
  services::DdsNode node(config.dds, "pilesafe-record");
  // MCAP has no record that stays readable when the writer dies mid-file, so an MCAP recording
  // is a capture (flushed record by record) beside the output, exported when recording ends.
  const bool mcap = options.format == "mcap";
  const std::string capture_path = mcap ? options.output + ".capture" : options.output;
  services::CaptureRecorder recorder(node, capture_path, topics);
  fmt::print(stderr, "pilesafe record: {} topics on DDS domain {} into {}; {}\n", topics.size(), config.dds.domain_id,
             options.output,
             options.seconds > 0.0 ? fmt::format("for {} s", options.seconds) : std::string("Ctrl-C stops"));
  // Until a signal, the time is up, or writing fails (a full disk).
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.seconds);
  while (recorder.error().empty()) {
    const double left =
        options.seconds > 0.0 ? std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count() : 0.2;
    if (left <= 0.0 || services::WaitForShutdownSignal(std::min(left, 0.2)) != 0) break;
  }
  recorder.Stop();
  if (mcap && recorder.error().empty()) {
    services::ExportMcap(capture_path, options.output);
    std::filesystem::remove(capture_path);
  }
  const auto samples = recorder.samples();
  const auto bytes = recorder.bytes();
  const auto dropped = recorder.dropped();
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"file", options.output}, {"topics", topics},   {"samples", samples},
                                        {"payload_bytes", bytes}, {"dropped", dropped}, {"error", recorder.error()}}
                     .dump(2)
              << "\n";
  } else {
    fmt::print("{}: {} samples, {:.1f} MB of payload{}\n", options.output, samples, bytes / 1e6,
               dropped ? fmt::format("; {} samples dropped: {}", dropped,
                                     recorder.error().empty() ? "the disk did not keep up" : "not written")
                       : std::string());
  }
  if (const std::string error = recorder.error(); !error.empty()) {
    fmt::print(stderr, "pilesafe record: {}{}\n", error,
               mcap ? "; not exported to MCAP (pilesafe capture export --mcap --salvage " + capture_path + ")" : "");
    return 1;
  }
  return 0;
}

namespace {

/// Replay controls from another process: SIGUSR1 pauses or resumes, SIGUSR2 steps one sample.
/// The signals must be blocked before any thread starts (see RunReplay).
void ServeControlSignals(services::ReplayControl& control, std::stop_token stop) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  sigaddset(&set, SIGUSR2);
  const timespec tick{0, 100'000'000};
  while (!stop.stop_requested()) {
    const int signal = sigtimedwait(&set, nullptr, &tick);
    if (signal == SIGUSR1) control.TogglePause();
    if (signal == SIGUSR2) control.Step();
  }
}

/// Replay controls from the terminal, when stdin is one: space pauses or resumes, n steps one
/// sample, q stops. The terminal is put back as it was.
void ServeControlKeys(services::ReplayControl& control, std::stop_token stop) {
  termios saved{};
  if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved) != 0) return;
  termios raw = saved;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  while (!stop.stop_requested()) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    char key = 0;
    if (::read(STDIN_FILENO, &key, 1) != 1) break;
    if (key == ' ') {
      control.TogglePause();
      fmt::print(stderr, "pilesafe replay: {}\n", control.paused() ? "paused (space resumes, n steps)" : "playing");
    } else if (key == 'n') {
      control.Step();
    } else if (key == 'q') {
      kill(getpid(), SIGTERM);
    }
  }
  tcsetattr(STDIN_FILENO, TCSANOW, &saved);
}

}  // namespace

int RunReplay(const ReplayCommandOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  services::BlockShutdownSignals();
  sigset_t control_signals;
  sigemptyset(&control_signals);
  sigaddset(&control_signals, SIGUSR1);
  sigaddset(&control_signals, SIGUSR2);
  pthread_sigmask(SIG_BLOCK, &control_signals, nullptr);  // before DDS starts its threads
  services::DdsNode node(config.dds, "pilesafe-replay");
  services::ReplayControl control(options.replay.paused);
  if (options.replay.paused) {
    fmt::print(stderr, "pilesafe replay: paused; space (or SIGUSR1) resumes, n (or SIGUSR2) steps one sample\n");
  }
  std::stop_source stop;
  std::jthread signals([&](std::stop_token token) { ServeControlSignals(control, token); });
  std::jthread keys([&](std::stop_token token) { ServeControlKeys(control, token); });
  std::int64_t published = 0;
  std::exception_ptr error;
  std::jthread player([&] {
    try {
      published =
          services::ReplayCapture(node, options.input, options.replay, options.salvage, stop.get_token(), &control);
    } catch (...) {
      error = std::current_exception();
    }
    if (!stop.stop_requested()) kill(getpid(), SIGTERM);  // done: wake the wait below
  });
  services::WaitForShutdownSignal();
  stop.request_stop();
  player.join();
  keys.request_stop();
  keys.join();
  if (error) std::rethrow_exception(error);
  fmt::print(stderr, "pilesafe replay: {} samples published on DDS domain {}\n", published, config.dds.domain_id);
  return 0;
}

int RunCaptureExport(const CaptureExportOptions& options) {
  if (!options.mcap) throw InputError("capture export: say the format (--mcap, the only one)");
  const services::McapExportResult result = services::ExportMcap(options.input, options.output, options.salvage);
  if (options.json) {
    const nlohmann::ordered_json out = {{"file", options.output},  {"format", "mcap"},
                                        {"profile", "ros2"},       {"messages", result.messages},
                                        {"topics", result.topics}, {"damage", result.damage}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} messages on {} topics (MCAP, ros2 profile){}\n", options.output, result.messages,
             result.topics.size(), result.damage.empty() ? "" : " (salvaged: " + result.damage + ")");
  return 0;
}

int RunCaptureInfo(const CaptureInfoOptions& options) {
  services::CaptureReader reader(options.input, options.salvage);
  struct Count {
    std::int64_t samples = 0, bytes = 0;
  };
  const auto& topics = reader.topics();
  std::vector<Count> counts(topics.size());
  std::int64_t total = 0, first = 0, last = 0;
  for (services::CapturedSample s; reader.Next(&s); ++total) {
    ++counts[s.topic].samples;
    counts[s.topic].bytes += static_cast<std::int64_t>(s.sample.bytes.size());
    if (total == 0) first = s.receive_time_ns;
    last = s.receive_time_ns;
  }
  const double duration = (last - first) * 1e-9;
  const std::string& damage = reader.damage();
  if (options.json) {
    nlohmann::ordered_json out = {{"file", options.input},
                                  {"samples", total},
                                  {"duration_s", duration},
                                  {"damage", damage},
                                  {"topics", nlohmann::ordered_json::array()}};
    for (size_t i = 0; i < topics.size(); ++i) {
      out["topics"].push_back({{"name", topics[i].name},
                               {"type", topics[i].type_name},
                               {"profile", topics[i].profile},
                               {"samples", counts[i].samples},
                               {"payload_bytes", counts[i].bytes}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} samples over {:.3f} s{}\n", options.input, total, duration,
             damage.empty() ? "" : " (salvaged: " + damage + ")");
  for (size_t i = 0; i < topics.size(); ++i) {
    fmt::print("  {:<34} {:<44} {:>7} samples {:>10.3f} MB  ({})\n", topics[i].name, topics[i].type_name,
               counts[i].samples, counts[i].bytes / 1e6, topics[i].profile);
  }
  return 0;
}

Command RecordCommand() {
  auto o = std::make_shared<RecordOptions>();
  return {
      "record", "Record DDS topics as received (raw serialized samples) into a capture file; Ctrl-C stops.",
      [o](Arguments& args) {
        args.Add({.names = "topics", .target = &o->topics, .help = "Topics to record (default: every pilesafe topic)"});
        DeclareServiceConfigOption(args, &o->config_path);
        DeclareSecondsOption(args, &o->seconds);
        args.Add({.names = "-o,--output", .target = &o->output, .help = "Capture file to write", .required = true});
        args.Add({.names = "--format",
                  .target = &o->format,
                  .help = "capture, or mcap (recorded as a capture beside the output, exported when recording ends)",
                  .check = {.choices = {"capture", "mcap"}}});
        args.Flag("--json", &o->json, kJsonHelp);
      },
      [o] { return RunRecord(*o); }};
}

Command ReplayCommand() {
  auto o = std::make_shared<ReplayCommandOptions>();
  return {"replay", "Republish a capture with its recorded timing and QoS profiles; Ctrl-C stops.",
          [o](Arguments& args) {
            args.Add({.names = "capture",
                      .target = &o->input,
                      .help = "Capture file (pilesafe record)",
                      .required = true,
                      .check = {.existing_file = true}});
            DeclareServiceConfigOption(args, &o->config_path);
            args.Add({.names = "--rate",
                      .target = &o->replay.rate,
                      .help = "Speed factor (2: twice as fast; 0: as fast as possible)",
                      .check = {.min = 0.0}});
            args.Flag("--loop", &o->replay.loop, "Start again at the end");
            args.Flag("--paused", &o->replay.paused,
                      "Start paused: space or SIGUSR1 pauses and resumes, n or SIGUSR2 publishes the next sample");
            args.Add({.names = "--start-offset",
                      .target = &o->replay.start_offset_s,
                      .help = "Skip this many seconds of the beginning",
                      .check = {.min = 0.0}});
            args.Add({.names = "--topics", .target = &o->replay.topics, .help = "Only these topics"});
            args.Flag("--salvage", &o->salvage, "Replay what precedes a corrupt or truncated record");
          },
          [o] { return RunReplay(*o); }};
}

Command CaptureInfoCommand() {
  auto o = std::make_shared<CaptureInfoOptions>();
  return {"capture info", "Topics, types, sample counts and duration of a capture.",
          [o](Arguments& args) {
            args.Add({.names = "capture",
                      .target = &o->input,
                      .help = "Capture file",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Flag("--salvage", &o->salvage, "Report what precedes a corrupt or truncated record");
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunCaptureInfo(*o); }};
}

Command CaptureExportCommand() {
  auto o = std::make_shared<CaptureExportOptions>();
  return {"capture export",
          "A capture as an MCAP file (ros2 profile: ros2msg schemas, CDR messages) that Foxglove and rosbag2 open.",
          [o](Arguments& args) {
            args.Add({.names = "capture",
                      .target = &o->input,
                      .help = "Capture file (pilesafe record)",
                      .required = true,
                      .check = {.existing_file = true}});
            args.Add({.names = "-o,--output", .target = &o->output, .help = "MCAP file to write", .required = true});
            args.Flag("--mcap", &o->mcap, "Write MCAP (the only format; required)");
            args.Flag("--salvage", &o->salvage, "Export what precedes a corrupt or truncated record");
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunCaptureExport(*o); }};
}

}  // namespace pilesafe::cli
