#pragma once

// What the fuzz targets of tests/fuzz share (docs/testing.md, "Fuzzing"): the input as a
// file, and the rule that only the documented rejection may
// escape a reader. Anything else (another exception, a crash, a sanitizer report, a hang, an
// allocation beyond the limit) is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>

namespace pilesafe::fuzz {

using Bytes = std::span<const std::uint8_t>;

/// The bytes as a file that readers taking a path can open: an anonymous memory file, so a
/// run writes nothing to disk.
class MemoryFile {
 public:
  explicit MemoryFile(Bytes bytes) : fd_(memfd_create("pilesafe-fuzz", 0)) {
    if (fd_ < 0 || (!bytes.empty() && write(fd_, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size()))) {
      std::perror("memfd");
      std::abort();
    }
  }
  ~MemoryFile() { close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

/// A property that must hold for every accepted input; its failure is a finding.
inline void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "property failed: %s\n", what);
    std::abort();
  }
}

}  // namespace pilesafe::fuzz
