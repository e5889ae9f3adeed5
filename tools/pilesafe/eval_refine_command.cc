// pilesafe eval refine: thesis §4.3 on generated noisy piles.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <optional>
#include <set>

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

// One refinement of one pile by one algorithm: a unit of the report, from which its rows and
// plots are made (so that shard reports merge into what one run reports).
struct PileRun {
  int objects = 0;
  std::uint64_t seed = 0;
  std::string algorithm;
  double overlaps = 0.0;      // initial overlapping pairs
  std::optional<double> per;  // none when the detection had no translation error
  double time_ms = 0.0, nodes = 0.0;
  bool success = false;
};

nlohmann::ordered_json ToJson(const PileRun& r) {
  return {{"objects", r.objects},
          {"seed", r.seed},
          {"algorithm", r.algorithm},
          {"initial_overlaps", r.overlaps},
          {"per", r.per ? nlohmann::ordered_json(*r.per) : nlohmann::ordered_json(nullptr)},
          {"time_ms", r.time_ms},
          {"nodes", r.nodes},
          {"success", r.success}};
}

PileRun PileRunFromJson(const nlohmann::ordered_json& j) {
  PileRun r{.objects = j.at("objects").get<int>(),
            .seed = j.at("seed").get<std::uint64_t>(),
            .algorithm = j.at("algorithm").get<std::string>(),
            .overlaps = j.at("initial_overlaps").get<double>(),
            .time_ms = j.at("time_ms").get<double>(),
            .nodes = j.at("nodes").get<double>(),
            .success = j.at("success").get<bool>()};
  if (!j.at("per").is_null()) r.per = j["per"].get<double>();
  return r;
}

// One row per size and algorithm (DLS before A*), sizes ascending. The piles are taken in the order
// of their seeds, so that the means do not depend on the order in which shards are merged.
nlohmann::ordered_json RowsOf(std::vector<PileRun> runs) {
  std::stable_sort(runs.begin(), runs.end(), [](const PileRun& a, const PileRun& b) { return a.seed < b.seed; });
  std::set<int> sizes;
  for (const auto& r : runs) sizes.insert(r.objects);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int n : sizes) {
    for (const char* algo : {"dls", "astar"}) {
      std::vector<double> times, nodes, per, overlaps;
      int successes = 0;
      for (const auto& r : runs) {
        if (r.objects != n || r.algorithm != algo) continue;
        successes += r.success;
        times.push_back(r.time_ms);
        nodes.push_back(r.nodes);
        overlaps.push_back(r.overlaps);
        if (r.per) per.push_back(*r.per);
      }
      rows.push_back({{"objects", n},
                      {"algorithm", algo},
                      {"piles", times.size()},
                      {"success_rate", times.empty() ? 0.0 : static_cast<double>(successes) / times.size()},
                      {"mean_ms", metrics::Mean(times)},
                      {"median_ms", metrics::Median(times)},
                      {"median_nodes", metrics::Median(nodes)},
                      {"mean_per", metrics::Mean(per)},
                      {"mean_initial_overlaps", metrics::Mean(overlaps)}});
    }
  }
  return rows;
}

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
          data << fmt::format("{} {} {} {} {}\n", r.objects, r.overlaps, r.per.value_or(0.0), r.time_ms,
                              r.success ? 1 : 0);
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

// The piles of the shard's units (size n, pile p: unit n_index · piles + p), each refined by both
// algorithms.
std::vector<PileRun> RunPiles(const EvalRefineOptions& options, const Shard& shard) {
  std::vector<PileRun> runs;
  int unit = 0;
  for (int n : options.sizes) {
    std::vector<int> mine;
    for (int p = 0; p < options.piles; ++p) {
      if (shard.Has(unit++)) mine.push_back(p);
    }
    const auto seed_of = [&](int p) { return options.seed + 1000 * static_cast<std::uint64_t>(p); };
    // The same noisy piles for both algorithms, generated on both cores.
    std::vector<std::optional<SceneFile>> generated(mine.size());
    const auto failures = RunParallel(
        static_cast<int>(mine.size()), 2, [&](int k) { return fmt::format("pile {} of {} objects", mine[k] + 1, n); },
        [&](int k) {
          const std::uint64_t seed = seed_of(mine[k]);
          SceneFile scene = GeneratePile({.kind = options.kind, .objects = n, .seed = seed});
          ApplyPoseNoise(&scene, options.noise_t, options.noise_r_deg, seed);
          if (options.floor_only) DropWallsAndCeiling(&scene);
          generated[k] = std::move(scene);
        });
    for (const auto& failure : failures) fmt::print(stderr, "eval refine: skipped {}\n", failure);
    for (size_t k = 0; k < generated.size(); ++k) {
      if (!generated[k]) continue;
      const SceneFile& file = *generated[k];
      const Scene& scene = file.scene;
      const Bodies bodies = BuildBodies(scene.objects, scene.name);
      const double overlaps = static_cast<double>(FindOverlappingPairs(bodies, 1e-6).size());
      for (const char* algo : {"dls", "astar"}) {
        RefineOptions refine;
        refine.algorithm =
            std::string(algo) == "astar" ? RefineOptions::Algorithm::kAStar : RefineOptions::Algorithm::kDepthLimited;
        refine.actions = *ParseRefineActions(options.actions);  // checked by the command line
        refine.heuristic_weight = options.heuristic_weight;
        const RefineResult r = Refine(bodies, refine);
        // Pose error reduction against truth (thesis Eqs. 4.3–4.5).
        std::vector<Eigen::Vector3d> detected, refined, truth;
        for (size_t i = 0; i < scene.objects.size(); ++i) {
          if (bodies.is_static()[i]) continue;
          detected.push_back(scene.objects[i].pose.p_WB);
          refined.push_back(scene.objects[i].pose.p_WB + r.translations_W[i]);
          truth.push_back(file.truth[i].pose.p_WB);
        }
        runs.push_back({.objects = n,
                        .seed = seed_of(mine[k]),
                        .algorithm = algo,
                        .overlaps = overlaps,
                        .per = metrics::PoseErrorReduction(detected, refined, truth),
                        .time_ms = r.time_ms,
                        .nodes = static_cast<double>(r.nodes),
                        .success = r.success});
      }
    }
  }
  return runs;
}

}  // namespace

int RunEvalRefine(const EvalRefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::ordered_json protocol = {{"sizes", options.sizes},
                                           {"piles", options.piles},
                                           {"kind", options.kind},
                                           {"noise_t", options.noise_t},
                                           {"noise_r_deg", options.noise_r_deg},
                                           {"seed", options.seed},
                                           {"actions", options.actions},
                                           {"heuristic_weight", options.heuristic_weight},
                                           {"floor_only", options.floor_only}};
  std::vector<PileRun> runs;
  nlohmann::ordered_json report;
  if (!options.merge.empty()) {
    report = MergeShardReports(options.merge, "piles", "eval refine");
    for (const auto& unit : report["piles"]) runs.push_back(PileRunFromJson(unit));
    report["shard"] = "0/1";
  } else {
    runs = RunPiles(options, ParseShard(options.shard, "eval refine --shard"));
    report = {{"protocol", protocol}, {"shard", options.shard}, {"piles", nlohmann::ordered_json::array()}};
    for (const auto& r : runs) report["piles"].push_back(ToJson(r));
  }
  const nlohmann::ordered_json rows = RowsOf(runs);
  if (!options.json) {
    fmt::print("{:>4} {:<6} {:>5} {:>8} {:>10} {:>10} {:>8} {:>8} {:>9}\n", "N", "algo", "piles", "success", "mean ms",
               "median ms", "nodes", "PER", "overlaps");
    for (const auto& r : rows) {
      fmt::print("{:>4} {:<6} {:>5} {:>7.1f}% {:>10.1f} {:>10.1f} {:>8.0f} {:>8.3f} {:>9.1f}\n",
                 r["objects"].get<int>(), r["algorithm"].get<std::string>(), r["piles"].get<int>(),
                 100 * r["success_rate"].get<double>(), r["mean_ms"].get<double>(), r["median_ms"].get<double>(),
                 r["median_nodes"].get<double>(), r["mean_per"].get<double>(),
                 r["mean_initial_overlaps"].get<double>());
    }
  }
  if (!options.plots.empty()) WritePlots(options.plots, rows, runs);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.json) {
    report["rows"] = rows;
    report["seconds"] = seconds;
    std::cout << report.dump(2) << "\n";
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
            DeclareShardOptions(args, &o->shard, &o->merge, "one pile of one size each", "--json");
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunEvalRefine(*o); }};
}

}  // namespace pilesafe::cli
