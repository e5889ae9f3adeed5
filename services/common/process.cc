#include "services/common/process.h"

#include "pilesafe_version.h"

#include <csignal>
#include <cstdio>
#include <string_view>

#include <spdlog/sinks/stdout_sinks.h>

namespace pilesafe::services {

const char* Version() { return kVersion; }

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level) {
  auto logger = spdlog::get(name);
  if (!logger) logger = spdlog::stderr_logger_mt(name);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [%n] %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);  // what code without a logger of its own writes to
  return logger;
}

namespace {
sigset_t ShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
}  // namespace

void BlockShutdownSignals() {
  const sigset_t set = ShutdownSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int WaitForShutdownSignal() {
  const sigset_t set = ShutdownSignals();
  int signal = 0;
  sigwait(&set, &signal);
  return signal;
}

int WaitForShutdownSignal(double timeout_s) {
  const sigset_t set = ShutdownSignals();
  const timespec timeout{static_cast<time_t>(timeout_s),
                         static_cast<long>((timeout_s - static_cast<double>(static_cast<time_t>(timeout_s))) * 1e9)};
  const int signal = sigtimedwait(&set, nullptr, &timeout);
  return signal > 0 ? signal : 0;
}

std::string ParseCommandLine(int argc, char** argv, const std::string& name, const std::string& description,
                             int* exit_code) {
  const auto usage = [&](std::FILE* out) {
    std::fprintf(out,
                 "%s\n\nUsage: %s --config FILE\n\n"
                 "  --config FILE  JSON service config (keys: idl/proto/config.proto; example:\n"
                 "                 /etc/pilesafe/pilesafed.json); unknown keys are an error\n"
                 "  --help         this text\n"
                 "  --version      the version\n\n"
                 "Logs go to stderr. Stops cleanly on SIGINT or SIGTERM.\n"
                 "Exit codes: 0 stopped by a signal, 1 runtime failure (DDS), 2 bad command line or config.\n",
                 description.c_str(), name.c_str());
  };
  std::string config;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(stdout);
      *exit_code = kExitOk;
      return {};
    }
    if (arg == "--version") {
      std::printf("%s %s\n", name.c_str(), kVersion);
      *exit_code = kExitOk;
      return {};
    }
    if (arg == "--config" && i + 1 < argc) {
      config = argv[++i];
    } else if (arg.starts_with("--config=")) {
      config = arg.substr(9);
    } else {
      std::fprintf(stderr, "%s: unexpected argument \"%s\"\n\n", name.c_str(), argv[i]);
      usage(stderr);
      *exit_code = kExitBadConfig;
      return {};
    }
  }
  if (config.empty()) {
    std::fprintf(stderr, "%s: --config FILE is required\n\n", name.c_str());
    usage(stderr);
    *exit_code = kExitBadConfig;
  }
  return config;
}

}  // namespace pilesafe::services
