#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene/scene.h"

namespace pilesafe {

/// How a generated scene was made.
struct GeneratorInfo {
  std::uint64_t seed = 0;
  int tries = 0;
  double max_penetration = 0.0;  ///< metres
  std::string kind;
  int objects = 0;
  double noise_t = 0.0;      ///< metres
  double noise_r_deg = 0.0;  ///< degrees
  int detect = 0;            ///< objects detected of an incomplete detection; 0: all of them
  bool operator==(const GeneratorInfo&) const = default;
};

/// A scene as a scene file holds it (docs/scene-format.md): the scene the services analyse,
/// and what the simulator and the evaluations keep beside it. Only `scene` reaches the
/// pipeline; the rest never travels over DDS.
struct SceneFile {
  Scene scene;
  std::string points;              ///< path of the scan's point cloud, relative to the file; or empty
  std::vector<SceneObject> truth;  ///< the true objects behind a noisy or incomplete detection; or empty
  std::optional<GeneratorInfo> generator;
  bool operator==(const SceneFile&) const = default;

  /// The true objects: `truth` when given, else the scene's objects.
  const std::vector<SceneObject>& TrueObjects() const { return truth.empty() ? scene.objects : truth; }
};

/// ValidateScene, and the same checks of `truth`.
/// @throws InputError on the first problem found.
void ValidateSceneFile(const SceneFile& file, std::string_view source);

}  // namespace pilesafe
