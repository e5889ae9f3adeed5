// The small messages: cell events (the decision service), sensor mountings (detector and
// support), candidates (the arm) and health (pilesafe status). The first byte picks the type;
// the rest is the sample's CDR bytes, read as the receivers read them.
#include "core/common/input_error.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "services/common/convert.h"
#include "tests/fuzz/fuzz_cdr.h"

namespace {

using namespace pilesafe;
namespace msg = pilesafe_msgs::msg;

void Text(const std::string& text) {
  fuzz::Require(services::EscapeForLog(text).size() <= 310, "escaped text is cut to its bound");
}

void CellEvent(fuzz::Bytes bytes) {
  msg::CellEvent event;
  if (!fuzz::Deserialize<msg::CellEventPubSubType>(bytes, &event)) return;
  services::FromTime(event.header().stamp());
  Text(event.object_id());
  services::ScanName(event.scan_id());
}

void Mounting(fuzz::Bytes bytes) {
  geometry_msgs::msg::PoseStamped pose;
  if (!fuzz::Deserialize<geometry_msgs::msg::PoseStampedPubSubType>(bytes, &pose)) return;
  try {
    const Pose X = services::FromPoseStamped(pose);
    fuzz::Require(X.p_WB.allFinite() && std::abs(X.q_WB.norm() - 1.0) < 1e-6, "an accepted mounting is a rigid pose");
  } catch (const InputError&) {
  }
}

void Candidates(fuzz::Bytes bytes) {
  msg::Candidates candidates;
  if (!fuzz::Deserialize<msg::CandidatesPubSubType>(bytes, &candidates)) return;
  services::FromTime(candidates.header().stamp());
  try {
    services::FromStatus(candidates.status(), "fuzz");
  } catch (const InputError&) {
  }
  for (const auto& c : candidates.ranking()) Text(c.id());
}

void Health(fuzz::Bytes bytes) {
  msg::Health health;
  if (!fuzz::Deserialize<msg::HealthPubSubType>(bytes, &health)) return;
  services::FromTime(health.header().stamp());
  Text(health.service());
  Text(health.detail());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const fuzz::Bytes sample(data + 1, size - 1);
  switch (data[0] % 4) {
    case 0: CellEvent(sample); break;
    case 1: Mounting(sample); break;
    case 2: Candidates(sample); break;
    default: Health(sample); break;
  }
  return 0;
}
