// pilesafe eval refine: thesis §4.3 on generated noisy piles.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/collision/overlapping_pairs.h"
#include "core/metrics/metrics.h"
#include "core/refine/refiner.h"
#include "core/sim/pile_generator.h"
#include "core/sim/pose_noise.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/parallel_jobs.h"

namespace pilesafe::cli {
namespace {

// One refinement of one pile, for the plots against initial overlaps.
struct PileRun {
  int objects;
  std::string algorithm;
  double overlaps, per, time_ms;
  bool success;
};

// Thesis Figs. 4.6–4.7: PER and time against N (means per row) and against the initial
// overlaps (one point per pile), for both algorithms.
void WritePlots(const std::filesystem::path& dir, const nlohmann::ordered_json& rows,
                const std::vector<PileRun>& runs) {
  std::filesystem::create_directories(dir);
  // One block per algorithm (gnuplot's `index` 0: DLS, 1: A*).
  const char* algorithms[] = {"dls", "astar"};
  {
    std::ofstream data(dir / "eval_refine_rows.dat");
    data << "# objects success_rate mean_ms median_ms mean_per mean_initial_overlaps; blocks: dls, astar\n";
    for (const char* algo : algorithms) {
      for (const auto& r : rows) {
        if (r["algorithm"] != algo) continue;
        data << fmt::format("{} {} {} {} {} {}\n", r["objects"].get<int>(), r["success_rate"].get<double>(),
                            r["mean_ms"].get<double>(), r["median_ms"].get<double>(), r["mean_per"].get<double>(),
                            r["mean_initial_overlaps"].get<double>());
      }
      data << "\n\n";
    }
  }
  {
    std::ofstream data(dir / "eval_refine_piles.dat");
    data << "# objects initial_overlaps per time_ms success; blocks: dls, astar\n";
    for (const char* algo : algorithms) {
      for (const auto& r : runs) {
        if (r.algorithm == algo) {
          data << fmt::format("{} {} {} {} {}\n", r.objects, r.overlaps, r.per, r.time_ms, r.success ? 1 : 0);
        }
      }
      data << "\n\n";
    }
  }
  std::string panels = "set multiplot layout 2,2\nset grid\nset key top left\n";
  struct Panel {
    const char* file;
    int x, y;
    const char* xlabel;
    bool time;  // else PER
  };
  for (const Panel& p :
       {Panel{"eval_refine_rows.dat", 1, 5, "objects N", false}, Panel{"eval_refine_rows.dat", 1, 3, "objects N", true},
        Panel{"eval_refine_piles.dat", 2, 3, "initial overlapping pairs", false},
        Panel{"eval_refine_piles.dat", 2, 4, "initial overlapping pairs", true}}) {
    const bool per_row = std::string(p.file) == "eval_refine_rows.dat";
    const char* style = per_row ? "linespoints" : "points";
    panels += fmt::format("set xlabel '{}'\nset ylabel '{}{}'\n{}\n", p.xlabel, per_row ? "mean " : "",
                          p.time ? "time (ms)" : "PER", p.time ? "set logscale y" : "unset logscale y");
    panels += fmt::format(
        "plot '{0}' index 0 using {1}:{2} with {3} title 'DLS', "
        "'{0}' index 1 using {1}:{2} with {3} title 'A*'\n",
        p.file, p.x, p.y, style);
  }
  panels += "unset multiplot\n";
  std::ofstream script(dir / "eval_refine.gp");
  script << "# gnuplot eval_refine.gp → eval_refine.png and eval_refine.svg (thesis Figs. 4.6–4.7)\n"
         << "set terminal pngcairo size 1400,900\nset output 'eval_refine.png'\n"
         << panels << "set terminal svg size 1400,900\nset output 'eval_refine.svg'\n"
         << panels;
}

// Removes the container's static objects but the floor and the ground, from objects and truth.
void DropWallsAndCeiling(SceneFile* file) {
  std::vector<SceneObject>& objects = file->scene.objects;
  for (size_t i = objects.size(); i-- > 0;) {
    const SceneObject& o = objects[i];
    if (!o.is_static || o.id == "floor" || o.id == "ground") continue;
    objects.erase(objects.begin() + static_cast<std::ptrdiff_t>(i));
    file->truth.erase(file->truth.begin() + static_cast<std::ptrdiff_t>(i));
  }
}

}  // namespace

int RunEvalRefine(const EvalRefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::vector<PileRun> runs;
  if (!options.json) {
    fmt::print("{:>4} {:<6} {:>5} {:>8} {:>10} {:>10} {:>8} {:>8} {:>9}\n", "N", "algo", "piles", "success", "mean ms",
               "median ms", "nodes", "PER", "overlaps");
  }
  for (int n : options.sizes) {
    // The same noisy piles for both algorithms, generated on both cores.
    std::vector<std::optional<SceneFile>> generated(static_cast<size_t>(options.piles));
    const auto failures = RunParallel(
        options.piles, 2, [&](int p) { return fmt::format("pile {} of {} objects", p + 1, n); },
        [&](int p) {
          PileOptions pile;
          pile.kind = options.kind;
          pile.objects = n;
          pile.seed = options.seed + 1000 * static_cast<std::uint64_t>(p);
          SceneFile scene = GeneratePile(pile);
          ApplyPoseNoise(&scene, options.noise_t, options.noise_r_deg, pile.seed);
          if (options.floor_only) DropWallsAndCeiling(&scene);
          generated[p] = std::move(scene);
        });
    for (const auto& failure : failures) fmt::print(stderr, "eval refine: skipped {}\n", failure);
    // What both algorithms start from: each pile's polyhedra and initial overlaps.
    struct Pile {
      SceneFile file;
      Bodies bodies;
      double overlaps;
    };
    std::vector<Pile> piles;
    for (auto& scene : generated) {
      if (!scene) continue;
      Pile pile{std::move(*scene), {}, 0.0};
      pile.bodies = BuildBodies(pile.file.scene.objects, pile.file.scene.name);
      pile.overlaps = static_cast<double>(FindOverlappingPairs(pile.bodies, 1e-6).size());
      piles.push_back(std::move(pile));
    }
    std::vector<double> overlaps;
    for (const Pile& pile : piles) overlaps.push_back(pile.overlaps);
    for (const char* algo : {"dls", "astar"}) {
      std::vector<double> times, nodes, per;
      int successes = 0;
      for (const Pile& pile : piles) {
        const Scene& scene = pile.file.scene;
        RefineOptions refine;
        refine.algorithm =
            std::string(algo) == "astar" ? RefineOptions::Algorithm::kAStar : RefineOptions::Algorithm::kDepthLimited;
        refine.actions = *ParseRefineActions(options.actions);  // checked by the command line
        refine.heuristic_weight = options.heuristic_weight;
        const RefineResult r = Refine(pile.bodies, refine);
        successes += r.success;
        times.push_back(r.time_ms);
        nodes.push_back(r.nodes);
        // Pose error reduction against truth (thesis Eqs. 4.3–4.5).
        std::vector<Eigen::Vector3d> detected, refined, truth;
        for (size_t i = 0; i < scene.objects.size(); ++i) {
          if (pile.bodies.is_static()[i]) continue;
          detected.push_back(scene.objects[i].pose.p_WB);
          refined.push_back(scene.objects[i].pose.p_WB + r.translations_W[i]);
          truth.push_back(pile.file.truth[i].pose.p_WB);
        }
        const std::optional<double> reduction = metrics::PoseErrorReduction(detected, refined, truth);
        if (reduction) per.push_back(*reduction);
        runs.push_back({n, algo, pile.overlaps, reduction.value_or(0.0), r.time_ms, r.success});
      }
      const double rate = piles.empty() ? 0.0 : static_cast<double>(successes) / piles.size();
      rows.push_back({{"objects", n},
                      {"algorithm", algo},
                      {"piles", piles.size()},
                      {"success_rate", rate},
                      {"mean_ms", metrics::Mean(times)},
                      {"median_ms", metrics::Median(times)},
                      {"median_nodes", metrics::Median(nodes)},
                      {"mean_per", metrics::Mean(per)},
                      {"mean_initial_overlaps", metrics::Mean(overlaps)}});
      if (!options.json) {
        fmt::print("{:>4} {:<6} {:>5} {:>7.1f}% {:>10.1f} {:>10.1f} {:>8.0f} {:>8.3f} {:>9.1f}\n", n, algo,
                   piles.size(), 100 * rate, metrics::Mean(times), metrics::Median(times), metrics::Median(nodes),
                   metrics::Mean(per), metrics::Mean(overlaps));
        std::fflush(stdout);
      }
    }
  }
  if (!options.plots.empty()) WritePlots(options.plots, rows, runs);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"rows", rows}, {"seconds", seconds}}.dump(2) << "\n";
  } else {
    fmt::print("PER: (initial − refined translation error) / initial, against truth; {:.0f} s\n", seconds);
  }
  return 0;
}

Command EvalRefineCommand() {
  auto o = std::make_shared<EvalRefineOptions>();
  return {"eval refine", "Both refinement searches on generated noisy piles: success, time, nodes, PER (thesis 4.3).",
          [o](Arguments& args) {
            args.Add(
                {.names = "--sizes", .target = &o->sizes, .help = "Objects per pile", .check = {.min = 1, .max = 100}});
            args.Add({.names = "--piles", .target = &o->piles, .help = "Piles per size", .check = {.positive = true}});
            args.Add({.names = "--kind", .target = &o->kind, .help = "Kind of pile", .check = {.choices = kPileKinds}});
            args.Add(
                {.names = "--noise-t", .target = &o->noise_t, .help = "σ of positions, metres", .check = {.min = 0.0}});
            args.Add({.names = "--noise-r-deg",
                      .target = &o->noise_r_deg,
                      .help = "σ of angles, degrees",
                      .check = {.min = 0.0}});
            args.Add({.names = "--seed", .target = &o->seed, .help = "First seed"});
            DeclareSearchOptions(args, &o->actions, &o->heuristic_weight);
            args.Flag("--floor-only", &o->floor_only,
                      "Refine without the container's walls and ceiling (the floor stays): the same piles, nothing "
                      "at their sides");
            args.Add({.names = "--plots",
                      .target = &o->plots,
                      .help = "Folder for gnuplot data and script: PER and time against N and initial overlaps "
                              "(Figs. 4.6-4.7)"});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunEvalRefine(*o); }};
}

}  // namespace pilesafe::cli
