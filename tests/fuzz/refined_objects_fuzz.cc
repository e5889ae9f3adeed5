// rt/pilesafe/objects/refined as the support service receives it (a complete detection: CSO,
// with its pose samples): CDR bytes through deserialization, conversion and the support stage,
// and the graph it would publish.
#include "core/common/input_error.h"
#include "core/pipeline/pipeline.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "services/common/convert.h"
#include "tests/fuzz/fuzz_cdr.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  namespace msg = pilesafe_msgs::msg;
  msg::RefinedObjects input;
  if (!fuzz::Deserialize<msg::RefinedObjectsPubSubType>({data, size}, &input)) return 0;
  CsoSettings cso;  // the support service's, with two pose samples (the same paths, bounded time)
  cso.samples_min = 2;
  cso.samples_max = 2;
  SupportGraph graph;
  try {
    if (input.status().code() != msg::Status_Constants::OK) {
      graph.status = services::FromStatus(input.status(), "fuzz");
      graph.reason = input.status().reason();
    } else {
      const Scene scene = services::SceneFromRefined(input);
      if (scene.complete) graph = RunSupportStage(scene, "fuzz", {}, cso);
    }
  } catch (const InputError& e) {
    graph = {.status = StageStatus::kInvalid, .reason = e.what()};
  }
  auto output = services::ToGraphMsg(graph, input.header(), input.scan_id());
  fuzz::MustSerialize<msg::SupportGraphPubSubType>(output);
  return 0;
}
