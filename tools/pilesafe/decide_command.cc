#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/decide/cso_decision.h"
#include "core/learn/icso_decider.h"
#include "core/learn/support_dataset.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/container.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/loaded_scene.h"

namespace pilesafe::cli {

namespace {

std::vector<std::string> Names(const std::vector<int>& objects, const std::vector<std::string>& ids) {
  std::vector<std::string> out;
  for (int o : objects) out.push_back(ids[o]);
  return out;
}

nlohmann::ordered_json RankingJson(const std::vector<RankedObject>& ranking, const std::vector<std::string>& ids) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& r : ranking) {
    out.push_back({{"id", ids[r.object]},
                   {"expected_cost", r.expected_cost},
                   {"p_safe", r.p_safe},
                   {"samples", r.samples},
                   {"would_move", Names(r.would_move, ids)}});
  }
  return out;
}

// The one definition of safe (docs/design.md): p_safe at least the threshold.
bool AnySafe(const std::vector<RankedObject>& ranking, double p_safe_min) {
  return std::any_of(ranking.begin(), ranking.end(), [&](const RankedObject& r) { return r.p_safe >= p_safe_min; });
}

// ICSO (thesis §5.4): the classifier's probabilities between the detected objects, the
// consistent worlds, the expected costs.
int RunIcsoDecision(const LoadedScene& loaded, const DecideOptions& options,
                    std::chrono::steady_clock::time_point start) {
  const SupportClassifier classifier = LoadClassifierOrDefault(options.model);
  const IcsoDecision decision =
      DecideIcso(classifier, loaded.bodies, loaded.ids, LoadSceneCloud(loaded), FloorHeight(loaded.file.scene));
  const double time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto& ids = loaded.ids;
  if (options.json) {
    nlohmann::ordered_json out = {{"scene", loaded.path},
                                  {"mode", "icso"},
                                  {"classifier", classifier.description()},
                                  {"worlds", decision.worlds.worlds},
                                  {"exact", decision.worlds.exact},
                                  {"safe", AnySafe(decision.ranking, options.p_safe_min)},
                                  {"p_safe_min", options.p_safe_min},
                                  {"ranking", RankingJson(decision.ranking, ids)},
                                  {"unexplained", nlohmann::ordered_json::array()},
                                  {"probabilities", nlohmann::ordered_json::array()}};
    const int n = static_cast<int>(decision.objects.size());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j) {
          out["probabilities"].push_back({{"supporter", ids[decision.objects[i]]},
                                          {"supported", ids[decision.objects[j]]},
                                          {"p", decision.probabilities(i, j)}});
        }
    out["time_ms"] = time_ms;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} detected movable objects, incomplete set (ICSO), {} {} worlds, {:.1f} ms\n", loaded.path,
             decision.ranking.size(), decision.worlds.exact ? "exact over" : "estimated from", decision.worlds.worlds,
             time_ms);
  fmt::print("  classifier: {}\n", classifier.description());
  if (!AnySafe(decision.ranking, options.p_safe_min)) {
    fmt::print("  NO object is safe (p_safe at least {:.2f})\n", options.p_safe_min);
  }
  for (size_t i = 0; i < decision.ranking.size(); ++i) {
    const auto& r = decision.ranking[i];
    fmt::print("  {:>3}. {}: expected cost {:.3f}, p_safe {:.3f}, likely supports [{}]\n", i + 1, ids[r.object],
               r.expected_cost, r.p_safe, fmt::join(Names(r.would_move, ids), ", "));
  }
  return 0;
}

}  // namespace

int RunDecide(const DecideOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const LoadedScene loaded = LoadScene(options.scene_path);
  if (!loaded.file.scene.complete || !options.model.empty()) return RunIcsoDecision(loaded, options, start);
  // The services' support and decision stages: wall friction, unexplained objects, and pose
  // samples when the scene carries covariances (pilesafe refine first for a noisy detection).
  CsoSettings cso{.wall_friction = !options.no_wall_friction, .samples_min = options.samples_min};
  const SupportGraph graph = RunSupportStage(loaded.file.scene, loaded.path, {}, cso);
  if (graph.status == StageStatus::kInconsistent || graph.status == StageStatus::kInvalid) {
    throw InputError(fmt::format("inconsistent scene: {}", graph.reason));
  }
  const CandidateRanking decision = RunDecisionStage(graph, {.p_safe_min = options.p_safe_min});
  const bool safe = AnySafe(decision.ranking, options.p_safe_min);
  const double time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto& ids = graph.ids;
  if (options.json) {
    nlohmann::ordered_json out = {{"scene", loaded.path},
                                  {"mode", "cso"},
                                  {"safe", safe},
                                  {"p_safe_min", options.p_safe_min},
                                  {"samples", graph.samples},
                                  {"ranking", RankingJson(decision.ranking, ids)},
                                  {"unexplained", Names(decision.unexplained, ids)},
                                  {"two_arm", nlohmann::ordered_json::array()}};
    for (const auto& pair : decision.two_arm) {
      out["two_arm"].push_back({{"remove", ids[pair.remove]}, {"hold", ids[pair.hold]}});
    }
    out["time_ms"] = time_ms;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} movable objects, complete set (CSO), {} pose sample{}, {:.1f} ms\n", loaded.path,
             decision.ranking.size(), graph.samples, graph.samples == 1 ? "" : "s", time_ms);
  if (!decision.unexplained.empty()) {
    fmt::print("  unexplained (held by something unseen, never safe): {}\n",
               fmt::join(Names(decision.unexplained, ids), ", "));
  }
  if (decision.ranking.empty()) {
    fmt::print("  no movable objects: nothing to take\n");
  } else if (safe) {
    fmt::print("  safest: {} (p_safe {:.2f})\n", ids[decision.ranking.front().object], decision.ranking.front().p_safe);
  } else {
    fmt::print("  NO object is safe to remove (p_safe at least {})\n", options.p_safe_min);
    for (const auto& pair : decision.two_arm) {
      fmt::print("  two arms: remove {} while holding {}\n", ids[pair.remove], ids[pair.hold]);
    }
  }
  for (size_t i = 0; i < decision.ranking.size(); ++i) {
    const auto& r = decision.ranking[i];
    fmt::print("  {:>3}. {}: cost {:g}, p_safe {:.2f}, would move [{}]\n", i + 1, ids[r.object], r.expected_cost,
               r.p_safe, fmt::join(Names(r.would_move, ids), ", "));
  }
  return 0;
}

Command DecideCommand() {
  auto o = std::make_shared<DecideOptions>();
  return {
      "decide",
      "Rank the movable objects by the cost of removing them, safest first: CSO for a complete scene, ICSO "
      "(learned support probabilities over possible worlds) for an incomplete one or with --model.",
      [o](Arguments& args) {
        DeclareSceneOptions(args, o.get(), "Scene file (JSON)");
        args.Add({.names = "--model",
                  .target = &o->model,
                  .help = "Support classifier (pilesafe train); default for incomplete scenes: "
                          "the shipped model, share/pilesafe/models/support_random_forest.json",
                  .check = {.existing_file = true}});
        args.Add({.names = "--p-safe-min",
                  .target = &o->p_safe_min,
                  .help = "A candidate is safe when its p_safe is at least this (the services' decision.p_safe_min)",
                  .check = {.min = 0.0, .max = 1.0}});
        args.Add({.names = "--samples-min",
                  .target = &o->samples_min,
                  .help = "Pose samples behind each p_safe when the scene's objects carry a covariance; 0: the "
                          "poses as given alone",
                  .check = {.min = 0, .max = 100000}});
        args.Flag("--no-wall-friction", &o->no_wall_friction,
                  "Without friction on the container walls' vertical planes (the design's strict statics)");
      },
      [o] { return RunDecide(*o); }};
}

}  // namespace pilesafe::cli
