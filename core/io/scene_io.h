#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/scene/scene.h"
#include "core/scene/scene_file.h"

namespace pilesafe {

/// Largest scene file read: 64 MiB (Scene::kMaxObjects objects take about 10 MB).
inline constexpr std::uintmax_t kMaxSceneFileBytes = 64ull << 20;

/// Parses a scene in the JSON form of docs/design.md (Protobuf JSON mapping of
/// idl/proto/scene.proto) and validates it (ValidateSceneFile). Text that is not JSON, nested
/// deeper than kMaxJsonDepth or with a key twice in one object is refused first
/// (CheckJsonStructure). A nearly-unit quaternion
/// (|‖q‖ − 1| ≤ 1e-3) is normalised; others are rejected.
/// @param source names the input in error messages (usually the file path).
/// @throws InputError naming `source`, the object and the field: unknown field, missing
///         shape or pose, wrong vector length, NaN or Inf, bad shape, duplicate id, ...
SceneFile ParseSceneFileJson(std::string_view json, std::string_view source);

/// ParseSceneFileJson's scene alone: the point-cloud path, truth and generator are dropped.
Scene ParseSceneJson(std::string_view json, std::string_view source);

/// Reads and parses a scene file. @throws InputError when it cannot be read, is larger than
/// kMaxSceneFileBytes, or cannot be parsed.
SceneFile ReadSceneFile(const std::filesystem::path& path);

/// ReadSceneFile's scene alone.
Scene ReadScene(const std::filesystem::path& path);

/// The file as pretty-printed JSON that ParseSceneFileJson reads back to an equal SceneFile.
std::string SceneToJson(const SceneFile& file);

/// A scene with nothing beside it, as SceneToJson(SceneFile{.scene = scene}).
std::string SceneToJson(const Scene& scene);

/// Writes SceneToJson(file) to `path`. @throws std::runtime_error when it cannot write.
void WriteSceneFile(const SceneFile& file, const std::filesystem::path& path);
void WriteSceneFile(const Scene& scene, const std::filesystem::path& path);

/// A detector's catalogue file: a JSON list of shapes as scene files write them, e.g.
/// [{"box": {"size": [0.59, 0.57, 0.55]}}, {"cylinder": {"radius": 0.316, "height": 0.205}}].
/// Boxes and cylinders only, each checked as a scene object's shape.
/// @throws InputError naming the file and the entry that is wrong.
std::vector<Shape> ReadCatalogueFile(const std::filesystem::path& path);

}  // namespace pilesafe
