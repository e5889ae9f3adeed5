#pragma once

#include <string_view>

namespace pilesafe {

/// Deepest nesting of arrays and objects accepted in a scene or config file: a scene needs 7
/// (scene, objects, object, shape, convex, vertices, vertex).
inline constexpr int kMaxJsonDepth = 16;

/// Checks what Protobuf's JSON parser lets through or reports without naming anything: text
/// that is not JSON (with the byte where it breaks), nesting deeper than `max_depth`, and a
/// key given twice in one object (Protobuf would concatenate two "objects" lists or keep the
/// last "name"). Reads the text once, without building it in memory.
/// @throws InputError starting with `source`.
void CheckJsonStructure(std::string_view json, std::string_view source, int max_depth = kMaxJsonDepth);

}  // namespace pilesafe
