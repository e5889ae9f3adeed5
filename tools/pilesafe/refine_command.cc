#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/refine/refiner.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/loaded_scene.h"

namespace pilesafe::cli {

int RunRefine(const RefineCommandOptions& options) {
  if (options.max_nodes < 1 || options.max_depth < 1) {
    throw InputError(
        fmt::format("--max-nodes {} and --max-depth {} must be positive", options.max_nodes, options.max_depth));
  }
  const LoadedScene loaded = LoadScene(options.scene_path);
  RefineOptions refine;
  refine.algorithm =
      options.algorithm == "astar" ? RefineOptions::Algorithm::kAStar : RefineOptions::Algorithm::kDepthLimited;
  refine.max_nodes = options.max_nodes;
  refine.max_depth = options.max_depth;
  refine.actions = *ParseRefineActions(options.actions);  // checked by the command line
  refine.heuristic_weight = options.heuristic_weight;
  const RefineResult result = Refine(loaded.polyhedra, loaded.is_static, refine);

  if (!options.output.empty()) {
    Scene refined = loaded.scene;
    for (size_t i = 0; i < refined.objects.size(); ++i) refined.objects[i].pose.p_WB += result.translations_W[i];
    WriteSceneFile(refined, options.output);
  }
  if (options.json) {
    nlohmann::ordered_json out = {{"success", result.success},
                                  {"algorithm", options.algorithm},
                                  {"nodes", result.nodes},
                                  {"depth", result.depth},
                                  {"time_ms", result.time_ms},
                                  {"initial_total_dop", result.initial_total_dop},
                                  {"final_total_dop", result.final_total_dop},
                                  {"objects", nlohmann::ordered_json::array()}};
    if (!result.success) out["why"] = result.why;
    for (size_t i = 0; i < loaded.ids.size(); ++i) {
      const Eigen::Vector3d& t = result.translations_W[i];
      out["objects"].push_back({{"id", loaded.ids[i]}, {"translation", {t.x() + 0.0, t.y() + 0.0, t.z() + 0.0}}});
    }
    std::cout << out.dump(2) << "\n";
  } else {
    fmt::print("{}: {} with {} ({} nodes, depth {}, {:.1f} ms); total depth of penetration {:.6f} -> {:.6f} m\n",
               loaded.path, result.success ? "resolved" : "NOT resolved: " + result.why, options.algorithm,
               result.nodes, result.depth, result.time_ms, result.initial_total_dop, result.final_total_dop);
    for (size_t i = 0; i < loaded.ids.size(); ++i) {
      const Eigen::Vector3d& t = result.translations_W[i];
      if (t.norm() > 0) fmt::print("  {} moved by [{:.6f}, {:.6f}, {:.6f}] m\n", loaded.ids[i], t.x(), t.y(), t.z());
    }
    if (!options.output.empty()) fmt::print("  written to {}\n", options.output);
  }
  // A search that hit its limits is an answer, not a crash: exit 0, with success false.
  return 0;
}

}  // namespace pilesafe::cli
