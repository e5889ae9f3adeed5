// rt/pilesafe/support/graph as the decision service receives it: CDR bytes through
// deserialization, conversion and the decision stage, and the candidates it would publish.
#include <chrono>

#include "core/common/input_error.h"
#include "core/pipeline/pipeline.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "services/common/convert.h"
#include "tests/fuzz/fuzz_cdr.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  namespace msg = pilesafe_msgs::msg;
  msg::SupportGraph input;
  if (!fuzz::Deserialize<msg::SupportGraphPubSubType>({data, size}, &input)) return 0;
  const DecisionSettings settings{.time_budget = std::chrono::milliseconds(20)};
  SupportGraph graph;
  CandidateRanking ranking;
  try {
    graph = services::GraphFromMsg(input);
    ranking = RunDecisionStage(graph, settings);
  } catch (const InputError& e) {
    graph = {};
    ranking = CandidateRanking{.status = StageStatus::kInvalid, .reason = e.what()};
  }
  for (const auto& candidate : ranking.ranking) {
    fuzz::Require(candidate.p_safe >= 0.0 && candidate.p_safe <= 1.0, "a candidate's p_safe is a probability");
    fuzz::Require(candidate.object >= 0 && static_cast<std::size_t>(candidate.object) < graph.ids.size() &&
                      !graph.is_static[candidate.object],
                  "a candidate is one of the graph's movable objects");
  }
  auto output = services::ToCandidatesMsg(ranking, graph, input.header(), input.scan_id());
  fuzz::MustSerialize<msg::CandidatesPubSubType>(output);
  return 0;
}
