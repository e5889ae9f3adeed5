#include "core/scene/scene_file.h"

namespace pilesafe {

void ValidateSceneFile(const SceneFile& file, std::string_view source) {
  ValidateScene(file.scene, source);
  ValidateObjects(file.truth, source, "truth.objects");
}

}  // namespace pilesafe
