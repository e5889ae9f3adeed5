// rt/pilesafe/objects/detected as the refiner receives it: the sample's CDR bytes through the
// services' deserialization, the conversion and the refinement stage, and the refined message
// it would publish. Only InputError may refuse it; the answer must serialize.
#include "core/common/input_error.h"
#include "core/pipeline/pipeline.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "services/common/convert.h"
#include "tests/fuzz/fuzz_cdr.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  namespace msg = pilesafe_msgs::msg;
  msg::DetectedObjects input;
  if (!fuzz::Deserialize<msg::DetectedObjectsPubSubType>({data, size}, &input)) return 0;
  RefineStageOptions options;      // the refiner's defaults (ServiceConfig::Refiner)
  options.search.max_nodes = 200;  // the same paths, a bounded time per input
  RefineStageResult result;
  try {
    result = RunRefineStage(services::SceneFromDetected(input), options, "fuzz");
  } catch (const InputError& e) {
    result.status = StageStatus::kInvalid;
    result.reason = e.what();
  }
  auto output = services::ToRefinedMsg(input, result, "astar");
  fuzz::MustSerialize<msg::RefinedObjectsPubSubType>(output);
  return 0;
}
