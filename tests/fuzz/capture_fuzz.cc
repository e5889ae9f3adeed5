// Capture files (idl/proto/capture.proto): any file is read or refused with InputError, and a
// salvaging read never fails past the header and returns only records that name a topic.
#include "core/common/input_error.h"
#include "services/capture/capture.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  const fuzz::MemoryFile file({data, size});
  std::size_t strict_samples = 0;
  bool strict_complete = false;
  try {
    services::CaptureReader reader(file.path(), /*salvage=*/false);
    services::CapturedSample sample;
    while (reader.Next(&sample)) ++strict_samples;
    strict_complete = true;
  } catch (const InputError&) {
  }
  try {
    services::CaptureReader reader(file.path(), /*salvage=*/true);
    services::CapturedSample sample;
    std::size_t salvaged = 0;
    while (reader.Next(&sample)) {
      fuzz::Require(sample.topic >= 0 && static_cast<std::size_t>(sample.topic) < reader.topics().size(),
                    "a record names one of the capture's topics");
      ++salvaged;
    }
    fuzz::Require(salvaged >= strict_samples, "salvaging keeps every record a strict read returned");
    fuzz::Require(!strict_complete || (salvaged == strict_samples && reader.damage().empty()),
                  "a file read whole is salvaged whole, undamaged");
  } catch (const InputError&) {
    fuzz::Require(!strict_complete, "a salvaging read refuses only a header a strict read refused");
  }
  return 0;
}
