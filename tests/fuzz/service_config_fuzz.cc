// Service configs (idl/proto/config.proto): any text is read or refused with InputError.
#include "core/common/data_dir.h"
#include "core/common/input_error.h"
#include "services/common/service_config.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  // Relative paths resolve as in a folder beside the QoS profiles (deploy/config's "../dds/...").
  static const std::string base_dir = (DataDir() / "dds").string();
  try {
    services::ParseServiceConfig(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json", base_dir);
  } catch (const InputError&) {
  }
  return 0;
}
