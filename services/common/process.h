#pragma once

#include <memory>
#include <string>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/common/input_error.h"
#include "services/common/dds_node.h"
#include "services/common/service_config.h"
#include "services/common/systemd_notify.h"

/// What every service process shares: its command line, logging and signal handling.
namespace pilesafe::services {

/// Exit codes a supervisor can act on (systemd: RestartPreventExitStatus=2).
inline constexpr int kExitOk = 0;         ///< stopped by SIGINT or SIGTERM
inline constexpr int kExitFailure = 1;    ///< DDS or another runtime failure: restarting may help
inline constexpr int kExitBadConfig = 2;  ///< bad command line or config: restarting will not help

/// The version of this build ("0.1.0 (g1234abc)"): what --version prints and Health carries.
const char* Version();

/// A logger writing one line per event to stderr: time, level, service, message.
std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level);

/// Blocks SIGINT and SIGTERM in this thread and every thread it starts afterwards: call it
/// first in main, then WaitForShutdownSignal once the services run.
void BlockShutdownSignals();
/// Waits for SIGINT or SIGTERM; returns its number.
int WaitForShutdownSignal();
/// The same, giving up after `timeout_s` seconds: returns 0 then.
int WaitForShutdownSignal(double timeout_s);

/// Parses the command line; on --help prints usage, on --version the version, and returns
/// kExitOk through `exit_code`.
/// Returns the config path, or empty with `exit_code` set.
std::string ParseCommandLine(int argc, char** argv, const std::string& name, const std::string& description,
                             int* exit_code);

/// The common `main` of a pilesafe process: parses `--config FILE` and `--help` (with
/// `description` as the first line), loads the config with `load(path)` (any type with `dds`
/// and `log_level`), sets up logging and signals, calls `run(config, logger)`, which starts the
/// work and returns an object that stops it when destroyed, waits for SIGINT or SIGTERM and
/// stops. A config that does not load, or an InputError from `run`, exits kExitBadConfig;
/// any other failure kExitFailure.
template <class Load, class Run>
int ProcessMain(int argc, char** argv, const std::string& name, const std::string& description, Load load, Run run) {
  BlockShutdownSignals();
  int exit_code = kExitOk;
  const std::string path = ParseCommandLine(argc, argv, name, description, &exit_code);
  if (path.empty()) return exit_code;
  auto logger = MakeLogger(name, "info");
  decltype(load(path)) config;
  try {
    config = load(path);
  } catch (const std::exception& e) {
    logger->error("{}", e.what());
    return kExitBadConfig;
  }
  logger->set_level(spdlog::level::from_str(config.log_level));
  try {
    auto running = run(config, logger);
    const std::string secured =
        config.dds.security ? fmt::format(", secured as {}", config.dds.security->identity) : std::string();
    logger->info("{} {} running on DDS domain {} with profile {} ({}){}", name, Version(), config.dds.domain_id,
                 config.dds.participant_profile, config.dds.qos_file, secured);
    NotifyReady(fmt::format("running on DDS domain {}{}", config.dds.domain_id, secured));
    const int signal = [&] {
      Watchdog watchdog(logger);
      return WaitForShutdownSignal();
    }();
    NotifyStopping();
    logger->info("signal {} received, stopping", signal);
  } catch (const InputError& e) {
    logger->error("{}", e.what());
    return kExitBadConfig;
  } catch (const std::exception& e) {
    logger->critical("{}", e.what());
    return kExitFailure;
  }
  logger->info("stopped");
  return kExitOk;
}

/// ProcessMain for the services' config (idl/proto/config.proto ServiceConfig).
template <class Run>
int ServiceMain(int argc, char** argv, const std::string& name, const std::string& description, Run run) {
  return ProcessMain(argc, argv, name, description, LoadServiceConfig, run);
}

/// The `main` of a process that runs one service class (constructed from the node, the
/// config and the logger) on a participant of its own.
template <class Service>
int SingleServiceMain(int argc, char** argv, const std::string& name, const std::string& description) {
  struct Running {
    std::unique_ptr<DdsNode> node;
    std::unique_ptr<Service> service;  // destroyed before the node
  };
  return ServiceMain(argc, argv, name, description,
                     [&](const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger) {
                       auto running = std::make_unique<Running>();
                       running->node = std::make_unique<DdsNode>(config.dds, name);
                       running->service = std::make_unique<Service>(*running->node, config, logger);
                       return running;
                     });
}

}  // namespace pilesafe::services
