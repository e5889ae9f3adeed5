#include "tools/pilesafe/loaded_scene.h"

#include <filesystem>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/io/pcd_io.h"
#include "core/io/scene_io.h"
#include "core/learn/support_dataset.h"

namespace pilesafe::cli {

LoadedScene LoadScene(const std::string& path) {
  LoadedScene loaded;
  loaded.path = path;
  loaded.file = ReadSceneFile(path);
  loaded.bodies = BuildBodies(loaded.file.scene.objects, path);
  for (const auto& object : loaded.file.scene.objects) loaded.ids.push_back(object.id);
  return loaded;
}

std::vector<Eigen::Vector3f> LoadSceneCloud(const LoadedScene& loaded) {
  if (loaded.file.points.empty()) {
    throw InputError(
        fmt::format("{}: the scene names no point cloud (points); deciding over possible worlds needs the "
                    "scan the detection came from",
                    loaded.path));
  }
  const std::filesystem::path cloud = std::filesystem::path(loaded.path).parent_path() / loaded.file.points;
  const PcdCloud pcd = ReadPcdFile(cloud);
  return ScanPointsInWorld(pcd.points, pcd.viewpoint);
}

SupportAnalyzer AnalyseConsistentScene(const LoadedScene& loaded) {
  const Scene& scene = loaded.file.scene;
  SupportAnalyzer analyzer(loaded.bodies,
                           {.contact_tolerance = scene.contact_tolerance, .friction_max = scene.friction_max},
                           ObjectMasses(scene.objects, loaded.bodies.polyhedra()));
  if (const auto problem = analyzer.FindInconsistency()) {
    const std::string other =
        problem->other >= 0 ? fmt::format(" (\"{}\")", loaded.ids[problem->other]) : std::string();
    throw InputError(fmt::format("{}: inconsistent scene: object \"{}\" {}{}", loaded.path, loaded.ids[problem->object],
                                 problem->reason, other));
  }
  return analyzer;
}

}  // namespace pilesafe::cli
