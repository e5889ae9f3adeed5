#pragma once

// DDS samples for the fuzz targets: the input as a sample's serialized payload.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "services/common/dds_node.h"
#include "tests/fuzz/fuzz_input.h"

namespace pilesafe::fuzz {

/// The bytes as a DDS sample's serialized payload (encapsulation header first), deserialized
/// as the services deserialize it (internal::GuardedPubSubType): false for a sample they drop.
template <class PubSubType>
bool Deserialize(Bytes bytes, typename PubSubType::type* message) {
  services::internal::GuardedPubSubType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, message);
}

/// A message serialized as a writer would (what a service publishes must always serialize).
template <class PubSubType>
void MustSerialize(typename PubSubType::type& message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) {
    std::fprintf(stderr, "a message built from an accepted input does not serialize\n");
    std::abort();
  }
}

}  // namespace pilesafe::fuzz
