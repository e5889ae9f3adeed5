#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

/// How a `pilesafe` subcommand declares itself: each command's file returns a Command, and
/// main.cc lists them in one table and parses the command line with CLI11 through Arguments
/// (CLI11 is slow to compile, so only main.cc includes it).
namespace pilesafe::cli {

/// What an option's value must satisfy; checked while parsing (exit code 2 otherwise).
struct Check {
  std::vector<std::string> choices;  ///< non-empty: the value is one of these
  std::optional<double> min;         ///< inclusive bound
  std::optional<double> max;         ///< inclusive bound
  bool positive = false;             ///< > 0
  bool existing_file = false;
};

/// A positional argument ("scene") or an option ("--tolerance", "-o,--output") whose value is
/// parsed into `target`. The target's value before parsing is the default shown by --help.
struct Option {
  using Target = std::variant<std::string*, double*, int*, std::uint64_t*, std::vector<std::string>*, std::vector<int>*,
                              std::vector<double>*>;
  std::string names;
  Target target;
  std::string help;
  bool required = false;
  Check check = {};
  int expected = 0;  ///< list options: exactly this many values (0: any number)
};

/// The parser a command declares its arguments to. Pointers handed to it must outlive parsing
/// and the command's run.
class Arguments {
 public:
  virtual ~Arguments() = default;
  virtual void Add(const Option& option) = 0;
  /// A flag: "--json"; "!--no-cloud" clears `target`; "--x,!--no-x" sets or clears it.
  virtual void Flag(const std::string& names, bool* target, const std::string& help) = 0;
};

/// One subcommand: `path` is its words ("overlaps", "eval support"); a path of one word with
/// no `run` is a group of subcommands ("eval", "capture").
struct Command {
  std::string path;
  std::string description;
  std::function<void(Arguments&)> declare;  ///< empty for a group
  std::function<int()> run;                 ///< the exit code; throws InputError for bad input
};

}  // namespace pilesafe::cli
