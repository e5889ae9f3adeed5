#include <algorithm>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/pipeline/pipeline.h"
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
  refine.max_seconds = options.max_seconds;
  refine.max_state_bytes = static_cast<std::size_t>(options.max_memory_mb) << 20;
  refine.actions = *ParseRefineActions(options.actions);  // checked by the command line
  refine.heuristic_weight = options.heuristic_weight;
  RefineStageOptions stage{.search = refine};
  if (options.translations) stage.settle.reset();
  const RefineStageResult refined = RunRefineStage(loaded.file.scene, stage, loaded.path);
  if (refined.status != StageStatus::kOk) throw InputError(refined.reason);
  const RefineResult& result = refined.result;
  const std::string method = refined.method == "settle" ? std::string("settle") : options.algorithm;
  if (!options.output.empty()) {
    SceneFile out = loaded.file;  // the cloud, truth and generator stay beside the refined poses
    out.scene = refined.scene;
    WriteSceneFile(out, options.output);
  }
  if (options.json) {
    nlohmann::ordered_json out = {{"success", result.success},
                                  {"algorithm", method},
                                  {"nodes", result.nodes},
                                  {"depth", result.depth},
                                  {"time_ms", result.time_ms},
                                  {"initial_total_dop", result.initial_total_dop},
                                  {"final_total_dop", result.final_total_dop},
                                  {"objects", nlohmann::ordered_json::array()}};
    if (!result.success) out["why"] = RefineLimitText(result.stopped_by);
    for (size_t i = 0; i < loaded.ids.size(); ++i) {
      const Eigen::Vector3d& t = result.translations_W[i];
      out["objects"].push_back({{"id", loaded.ids[i]},
                                {"translation", {t.x() + 0.0, t.y() + 0.0, t.z() + 0.0}},
                                {"moved_m", refined.moves[i].translation_m},
                                {"rotated_deg", refined.moves[i].rotation_deg},
                                {"within_bound", refined.moves[i].within_bound}});
    }
    out["left_bound"] = refined.left_bound;
    std::cout << out.dump(2) << "\n";
  } else {
    fmt::print("{}: {} with {} ({} nodes, depth {}, {:.1f} ms); total depth of penetration {:.6f} -> {:.6f} m\n",
               loaded.path,
               result.success ? "resolved" : "NOT resolved: " + std::string(RefineLimitText(result.stopped_by)), method,
               result.nodes, result.depth, result.time_ms, result.initial_total_dop, result.final_total_dop);
    for (size_t i = 0; i < loaded.ids.size(); ++i) {
      const Eigen::Vector3d& t = result.translations_W[i];
      const ObjectMove& move = refined.moves[i];
      if (t.norm() > 0 || move.rotation_deg > 0) {
        fmt::print("  {} moved by [{:.6f}, {:.6f}, {:.6f}] m, turned {:.2f}°{}\n", loaded.ids[i], t.x(), t.y(), t.z(),
                   move.rotation_deg, move.within_bound ? "" : " — BEYOND its bound");
      }
    }
    if (!options.output.empty()) fmt::print("  written to {}\n", options.output);
  }
  // A search that hit its limits is an answer, not a crash: exit 0, with success false.
  return 0;
}

void DeclareSearchOptions(Arguments& args, std::string* actions, double* heuristic_weight) {
  args.Add({.names = "--actions",
            .target = actions,
            .help = "escape: the deepest penetrating pair's moves, and a wedged object's move out of all its "
                    "penetrations at once; deepest: the deepest pair's moves only; every: every pair's (the thesis)",
            .check = {.choices = {"every", "deepest", "escape"}}});
  args.Add({.names = "--heuristic-weight",
            .target = heuristic_weight,
            .help = "A*: f = g + w·h (the thesis: 1)",
            .check = {.positive = true}});
}

Command RefineCommand() {
  auto o = std::make_shared<RefineCommandOptions>();
  return {"refine",
          "Refine detected poses: a settle under gravity within each object's covariance bound, or minimum "
          "translations that resolve inter-penetrations (thesis ch. 4) for exact poses.",
          [o](Arguments& args) {
            args.Add({.names = "scene", .target = &o->scene_path, .help = "Scene file (JSON)", .required = true});
            args.Flag("--translations", &o->translations,
                      "The thesis' translation search even when the objects carry a covariance (default: a settle "
                      "under gravity within 3 σ of each detected pose)");
            args.Add({.names = "--algo",
                      .target = &o->algorithm,
                      .help = "astar (default) or dls (depth-limited search)",
                      .check = {.choices = {"dls", "astar"}}});
            args.Add({.names = "--max-nodes",
                      .target = &o->max_nodes,
                      .help = "Expanded-node limit",
                      .check = {.min = 1, .max = 10'000'000}});
            args.Add({.names = "--max-depth",
                      .target = &o->max_depth,
                      .help = "Depth limit (dls)",
                      .check = {.min = 1, .max = 1'000'000}});
            args.Add({.names = "--max-seconds",
                      .target = &o->max_seconds,
                      .help = "Wall-time limit of the search, seconds (0: none; the services' default is 5)",
                      .check = {.min = 0.0}});
            args.Add({.names = "--max-memory-mb",
                      .target = &o->max_memory_mb,
                      .help = "A*: memory limit of the search's states, MiB (0: none; the services' default is 512)",
                      .check = {.min = 0, .max = 65536}});
            DeclareSearchOptions(args, &o->actions, &o->heuristic_weight);
            args.Add({.names = "-o,--output", .target = &o->output, .help = "Write the refined scene here"});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunRefine(*o); }};
}

}  // namespace pilesafe::cli
