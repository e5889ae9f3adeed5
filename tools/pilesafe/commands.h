#pragma once

#include <string>

// One function per `pilesafe` subcommand. Each returns the process exit code and throws
// InputError for bad input (main maps it to exit code 2).
namespace pilesafe::cli {

struct OverlapsOptions {
  std::string scene_path;
  double tolerance = 1e-9;  // metres
  bool json = false;
};
int RunOverlaps(const OverlapsOptions& options);

}  // namespace pilesafe::cli
