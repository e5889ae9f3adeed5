#include <cstdio>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/collision/overlapping_pairs.h"
#include "core/common/input_error.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/loaded_scene.h"

namespace pilesafe::cli {

int RunOverlaps(const OverlapsOptions& options) {
  if (!(options.tolerance >= 0.0)) {
    throw InputError(fmt::format("--tolerance {} must be a non-negative number of metres", options.tolerance));
  }
  const LoadedScene loaded = LoadScene(options.scene_path);
  const Scene& scene = loaded.file.scene;
  const auto pairs = FindOverlappingPairs(loaded.bodies, options.tolerance);

  if (options.json) {
    nlohmann::ordered_json out = {
        {"scene", options.scene_path}, {"tolerance", options.tolerance}, {"pairs", nlohmann::ordered_json::array()}};
    for (const auto& pair : pairs) {
      const Eigen::Vector3d& mtv = pair.penetration.mtv_W;
      out["pairs"].push_back({{"a", scene.objects[pair.a].id},
                              {"b", scene.objects[pair.b].id},
                              {"depth", pair.penetration.depth},
                              {"mtv", {mtv.x() + 0.0, mtv.y() + 0.0, mtv.z() + 0.0}}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} objects, {} overlapping pair{} (tolerance {} m)\n", options.scene_path, scene.objects.size(),
             pairs.size(), pairs.size() == 1 ? "" : "s", options.tolerance);
  for (const auto& pair : pairs) {
    // Say which movable object to move: a, or b by the opposite translation.
    const bool move_b = scene.objects[pair.a].is_static;
    const Eigen::Vector3d t = move_b ? Eigen::Vector3d(-pair.penetration.mtv_W) : pair.penetration.mtv_W;
    fmt::print("  {} / {}: depth {:.6f} m; moving {} by [{:.6f}, {:.6f}, {:.6f}] m separates them\n",
               scene.objects[pair.a].id, scene.objects[pair.b].id, pair.penetration.depth,
               scene.objects[move_b ? pair.b : pair.a].id, t.x() + 0.0, t.y() + 0.0, t.z() + 0.0);
  }
  return 0;
}

Command OverlapsCommand() {
  auto o = std::make_shared<OverlapsOptions>();
  return {"overlaps", "List every pair of objects that inter-penetrate (exact separating-axis test).",
          [o](Arguments& args) {
            args.Add({.names = "scene", .target = &o->scene_path, .help = "Scene file (JSON)", .required = true});
            args.Add({.names = "--tolerance",
                      .target = &o->tolerance,
                      .help = "Report pairs penetrating deeper than this, metres",
                      .check = {.min = 0.0}});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunOverlaps(*o); }};
}

}  // namespace pilesafe::cli
