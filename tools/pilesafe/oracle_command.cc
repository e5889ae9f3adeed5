#include <iostream>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/sim/removal_oracle.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/loaded_scene.h"

namespace pilesafe::cli {

int RunOracle(const OracleCommandOptions& options) {
  const LoadedScene loaded = LoadScene(options.scene_path);
  // Ground truth when the scene has it (a generated, noisy or incomplete scene).
  const std::vector<SceneObject>& objects = loaded.file.TrueObjects();
  OracleOptions oracle;
  oracle.physics.friction = loaded.file.scene.friction_max;
  oracle.seconds = options.seconds;
  std::vector<int> removals = {-1};
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    if (!objects[i].is_static) removals.push_back(i);
  }
  const auto results = RunRemovalOracle(objects, removals, oracle);
  const auto names = [&](const std::vector<int>& indices) {
    std::vector<std::string> out;
    for (int i : indices) out.push_back(objects[i].id);
    return out;
  };
  if (options.json) {
    nlohmann::ordered_json out = {{"scene", loaded.path},
                                  {"seconds", oracle.seconds},
                                  {"unstable", names(results.front().moved)},
                                  {"removals", nlohmann::ordered_json::array()}};
    for (size_t k = 1; k < results.size(); ++k) {
      out["removals"].push_back({{"removed", objects[results[k].removed].id}, {"moved", names(results[k].moved)}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} removals, {} s of Bullet physics each (moved: > {} m or > {}°)\n", loaded.path, results.size() - 1,
             oracle.seconds, oracle.move_threshold, oracle.turn_threshold_deg);
  if (!results.front().moved.empty()) {
    fmt::print("  warning: with nothing removed these move already: [{}]\n",
               fmt::join(names(results.front().moved), ", "));
  }
  for (size_t k = 1; k < results.size(); ++k) {
    fmt::print("  remove {}: moves [{}]\n", objects[results[k].removed].id, fmt::join(names(results[k].moved), ", "));
  }
  return 0;
}

Command OracleCommand() {
  auto o = std::make_shared<OracleCommandOptions>();
  return {"oracle",
          "For each movable object: remove it in Bullet, simulate (2 s by default), list what moved (> 2 cm or > 5°); "
          "first, what moves with nothing removed.",
          [o](Arguments& args) {
            DeclareSceneOptions(args, o.get(), "Scene file (JSON); its truth is used when present");
            args.Add({.names = "--seconds",
                      .target = &o->seconds,
                      .help = "Simulated time after each removal, seconds",
                      .check = {.positive = true}});
          },
          [o] { return RunOracle(*o); }};
}

}  // namespace pilesafe::cli
