#pragma once

#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "services/common/service_config.h"

/// What every service process shares: its command line, logging and signal handling.
namespace pilesafe::services {

/// Exit codes a supervisor can act on (systemd: RestartPreventExitStatus=2).
inline constexpr int kExitOk = 0;        ///< stopped by SIGINT or SIGTERM
inline constexpr int kExitFailure = 1;   ///< DDS or another runtime failure: restarting may help
inline constexpr int kExitBadConfig = 2; ///< bad command line or config: restarting will not help

/// A logger writing one line per event to stderr: time, level, service, message.
std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level);

/// Blocks SIGINT and SIGTERM in this thread and every thread it starts afterwards: call it
/// first in main, then WaitForShutdownSignal once the services run.
void BlockShutdownSignals();
/// Waits for SIGINT or SIGTERM; returns its number.
int WaitForShutdownSignal();

/// The common `main` of a service process: parses `--config FILE` and `--help`, loads and
/// validates the config, sets up logging and signals, calls `run(config, logger)` (which
/// starts the services and returns an object that stops them when destroyed), waits for a
/// signal and stops. `description` is the first line of --help.
template <class Run>
int ServiceMain(int argc, char** argv, const std::string& name, const std::string& description, Run run);

/// Parses the command line; on --help prints usage and returns kExitOk through `exit_code`.
/// Returns the config path, or empty with `exit_code` set.
std::string ParseCommandLine(int argc, char** argv, const std::string& name, const std::string& description,
                             int* exit_code);

template <class Run>
int ServiceMain(int argc, char** argv, const std::string& name, const std::string& description, Run run) {
  BlockShutdownSignals();
  int exit_code = kExitOk;
  const std::string path = ParseCommandLine(argc, argv, name, description, &exit_code);
  if (path.empty()) return exit_code;
  auto logger = MakeLogger(name, "info");
  ServiceConfig config;
  try {
    config = LoadServiceConfig(path);
  } catch (const std::exception& e) {
    logger->error("{}", e.what());
    return kExitBadConfig;
  }
  logger->set_level(spdlog::level::from_str(config.log_level));
  try {
    auto running = run(config, logger);
    logger->info("running on DDS domain {} with profile {} ({})", config.dds.domain_id,
                 config.dds.participant_profile, config.dds.qos_file);
    const int signal = WaitForShutdownSignal();
    logger->info("signal {} received, stopping", signal);
  } catch (const std::exception& e) {
    logger->critical("{}", e.what());
    return kExitFailure;
  }
  logger->info("stopped");
  return kExitOk;
}

}  // namespace pilesafe::services
