// Scene files (docs/scene-format.md): any text is parsed or refused with InputError, and a
// parsed scene written back reads back equal.
#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  SceneFile file;
  try {
    file = ParseSceneFileJson(text, "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  fuzz::Require(ParseSceneFileJson(SceneToJson(file), "written.json") == file, "a scene written reads back equal");
  return 0;
}
