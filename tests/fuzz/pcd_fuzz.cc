// PCD files (core/io/pcd_io.h): any file is read or refused with InputError, and what is read
// holds the number of points its sizes say.
#include "core/common/input_error.h"
#include "core/io/pcd_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  const fuzz::MemoryFile file({data, size});
  try {
    const PcdCloud cloud = ReadPcdFile(file.path());
    const std::uint64_t n = std::uint64_t{cloud.width} * cloud.height;
    fuzz::Require(cloud.points.size() == n && cloud.intensity.size() == n && cloud.label.size() == n,
                  "a cloud read holds width x height points, intensities and labels");
  } catch (const InputError&) {
  }
  return 0;
}
