#pragma once

#include <string>
#include <vector>

#include "core/geometry/convex_polyhedron.h"
#include "core/scene/scene.h"
#include "core/support/support_analyzer.h"

namespace pilesafe::cli {

/// A scene file read, validated and turned into polyhedra, as every command needs it.
struct LoadedScene {
  std::string path;
  Scene scene;
  std::vector<ConvexPolyhedron> polyhedra;
  std::vector<bool> is_static;
  std::vector<std::string> ids;
};

/// @throws InputError naming the file and the problem.
LoadedScene LoadScene(const std::string& path);

/// The support analyzer of a loaded scene, with its tolerance and friction.
/// @throws InputError when the scene is inconsistent (names the object and why).
SupportAnalyzer AnalyseConsistentScene(const LoadedScene& loaded);

}  // namespace pilesafe::cli
