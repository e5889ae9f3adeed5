// pilesafe: the command-line tool over scene files (DDS only in `pilesafe cell`, `record`
// and `replay`). Each subcommand declares itself in its own file (commands.h); this file
// lists them and parses the command line with CLI11.
//
// Exit codes: 0 success, 2 bad usage or bad input (message names the file and the
// problem), 1 internal failure. Results go to stdout (text, or one JSON document with
// --json); logs and errors go to stderr.
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "core/common/input_error.h"
#include "pilesafe_version.h"
#include "tools/pilesafe/commands.h"

namespace {

using pilesafe::cli::Command;

constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

// The groups of two-word commands.
const std::map<std::string, std::string> kGroups = {
    {"capture", "Inspect capture files."},
    {"eval", "The thesis' evaluations on generated data."},
};

std::vector<Command> Commands() {
  using namespace pilesafe::cli;
  return {OverlapsCommand(),    SupportCommand(),    DecideCommand(),     OracleCommand(),      UnloadCommand(),
          CellCommand(),        ScanCommand(),       RefineCommand(),     GenerateCommand(),    DatasetCommand(),
          TrainCommand(),       RecordCommand(),     ReplayCommand(),     CaptureInfoCommand(), CaptureExportCommand(),
          EvalSupportCommand(), EvalDecideCommand(), EvalRefineCommand(), EvalNoiseCommand(),   DetectCommand(),
          EvalDetectCommand(),  SoakCommand(),       HealthCommand(),     WatchCommand(),       PublishCommand(),
          WebCommand()};
}

// Arguments over one CLI11 subcommand.
class Cli11Arguments final : public pilesafe::cli::Arguments {
 public:
  explicit Cli11Arguments(CLI::App* app) : app_(app) {}

  void Add(const pilesafe::cli::Option& o) override {
    CLI::Option* option =
        std::visit([&](auto* target) { return app_->add_option(o.names, *target, o.help); }, o.target);
    if (o.required) {
      option->required();
    } else {
      option->capture_default_str();
    }
    const auto& check = o.check;
    if (!check.choices.empty()) option->check(CLI::IsMember(check.choices));
    if (check.min && check.max) {
      option->check(CLI::Range(*check.min, *check.max));
    } else if (check.min == 0.0) {
      option->check(CLI::NonNegativeNumber);
    } else if (check.min || check.max) {
      option->check(CLI::Range(check.min.value_or(std::numeric_limits<double>::lowest()),
                               check.max.value_or(std::numeric_limits<double>::max())));
    }
    if (check.positive) option->check(CLI::PositiveNumber);
    if (check.existing_file) option->check(CLI::ExistingFile);
    if (o.expected > 0) option->expected(o.expected);
  }

  void Flag(const std::string& names, bool* target, const std::string& help) override {
    app_->add_flag(names, *target, help);
  }

 private:
  CLI::App* app_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pilesafe: which object can a robot take out of a pile without bringing the rest down.\n"
      "World frame: right-handed, z up; SI units (metres, kilograms, seconds, radians)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pilesafe ") + pilesafe::kVersion);

  const std::vector<Command> commands = Commands();
  std::map<std::string, CLI::App*> groups;
  std::vector<CLI::App*> parsers;
  for (const Command& command : commands) {
    CLI::App* parent = &app;
    std::string name = command.path;
    if (const auto space = name.find(' '); space != std::string::npos) {
      const std::string group = name.substr(0, space);
      auto [it, added] = groups.emplace(group, nullptr);
      if (added) {
        it->second = app.add_subcommand(group, kGroups.at(group));
        it->second->require_subcommand(1);
      }
      parent = it->second;
      name = name.substr(space + 1);
    }
    CLI::App* parser = parent->add_subcommand(name, command.description);
    Cli11Arguments arguments(parser);
    command.declare(arguments);
    parsers.push_back(parser);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    for (size_t i = 0; i < commands.size(); ++i) {
      if (parsers[i]->parsed()) return commands[i].run();
    }
  } catch (const pilesafe::InputError& e) {
    fmt::print(stderr, "pilesafe: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "pilesafe: internal error: {}\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
