#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/bodies.h"
#include "core/scene/scene_file.h"
#include "core/support/support_analyzer.h"

namespace pilesafe::cli {

/// A scene file read, validated and turned into polyhedra, as every command needs it.
struct LoadedScene {
  std::string path;
  SceneFile file;
  Bodies bodies;
  std::vector<std::string> ids;
};

/// @throws InputError naming the file and the problem.
LoadedScene LoadScene(const std::string& path);

/// The scene's point cloud (`points`, a PCD file, relative to the scene file's folder) in the
/// world frame, placed by the cloud's viewpoint (the sensor pose).
/// @throws InputError when the scene names no cloud or it cannot be read.
std::vector<Eigen::Vector3f> LoadSceneCloud(const LoadedScene& loaded);

/// The support analyzer of a loaded scene, with its tolerance and friction.
/// @throws InputError when the scene is inconsistent (names the object and why).
SupportAnalyzer AnalyseConsistentScene(const LoadedScene& loaded);

}  // namespace pilesafe::cli
