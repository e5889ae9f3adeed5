#include "core/common/data_dir.h"

#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/common/input_error.h"

namespace pilesafe {

namespace {

namespace fs = std::filesystem;

bool HoldsData(const fs::path& dir) {
  std::error_code ignored;
  return fs::is_regular_file(dir / "dds" / "pilesafe_qos.xml", ignored);
}

fs::path FindDataDir() {
  if (const char* env = std::getenv("PILESAFE_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!HoldsData(env)) {
      throw InputError(fmt::format("PILESAFE_DATA_DIR={} holds no dds/pilesafe_qos.xml", env));
    }
    return env;
  }
  std::vector<std::string> looked;
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    for (fs::path dir = program.parent_path(); !dir.empty(); dir = dir.parent_path()) {
      const fs::path candidate = dir / "share" / "pilesafe";
      if (HoldsData(candidate)) return fs::canonical(candidate);
      looked.push_back(candidate.string());
      if (dir == dir.root_path()) break;
    }
  }
  throw InputError(fmt::format(
      "pilesafe's data (dds/pilesafe_qos.xml) is in none of: {}; set PILESAFE_DATA_DIR",
      looked.empty() ? std::string("(the program's path is unknown)") : fmt::format("{}", fmt::join(looked, ", "))));
}

}  // namespace

const fs::path& DataDir() {
  static const fs::path dir = FindDataDir();
  return dir;
}

}  // namespace pilesafe
