// pilesafe eval refine: thesis §4.3 on generated noisy piles.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/collision/overlapping_pairs.h"
#include "core/refine/refiner.h"
#include "core/sim/pile_generator.h"
#include "core/sim/pose_noise.h"
#include "tools/pilesafe/commands.h"

namespace pilesafe::cli {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

int RunEvalRefine(const EvalRefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  if (!options.json) {
    fmt::print("{:>4} {:<6} {:>5} {:>8} {:>10} {:>10} {:>8} {:>8} {:>9}\n", "N", "algo", "piles", "success",
               "mean ms", "median ms", "nodes", "PER", "overlaps");
  }
  for (int n : options.sizes) {
    // The same noisy piles for both algorithms.
    std::vector<Scene> piles;
    for (int p = 0; p < options.piles; ++p) {
      PileOptions pile;
      pile.kind = options.kind;
      pile.objects = n;
      pile.seed = options.seed + 1000 * static_cast<std::uint64_t>(p);
      try {
        Scene scene = GeneratePile(pile);
        ApplyPoseNoise(&scene, options.noise_t, options.noise_r_deg, pile.seed);
        piles.push_back(std::move(scene));
      } catch (const std::runtime_error& e) {
        fmt::print(stderr, "eval refine: skipped a pile: {}\n", e.what());
      }
    }
    for (const char* algo : {"dls", "astar"}) {
      std::vector<double> times, nodes, per, overlaps;
      int successes = 0;
      for (const Scene& scene : piles) {
        std::vector<bool> is_static;
        for (const auto& o : scene.objects) is_static.push_back(o.is_static);
        const auto polyhedra = BuildPolyhedra(scene.objects, scene.name);
        overlaps.push_back(static_cast<double>(FindOverlappingPairs(polyhedra, is_static, 1e-6).size()));
        RefineOptions refine;
        refine.algorithm = std::string(algo) == "astar" ? RefineOptions::Algorithm::kAStar
                                                        : RefineOptions::Algorithm::kDepthLimited;
        const RefineResult r = Refine(polyhedra, is_static, refine);
        successes += r.success;
        times.push_back(r.time_ms);
        nodes.push_back(r.nodes);
        // Pose error reduction, translations only (thesis Eqs. 4.3–4.5), against truth.
        double initial = 0.0, refined = 0.0;
        for (size_t i = 0; i < scene.objects.size(); ++i) {
          if (is_static[i]) continue;
          const Eigen::Vector3d& truth = scene.truth[i].pose.p_WB;
          initial += (scene.objects[i].pose.p_WB - truth).norm();
          refined += (scene.objects[i].pose.p_WB + r.translations_W[i] - truth).norm();
        }
        if (initial > 0) per.push_back((initial - refined) / initial);
      }
      const double rate = piles.empty() ? 0.0 : static_cast<double>(successes) / piles.size();
      rows.push_back({{"objects", n}, {"algorithm", algo}, {"piles", piles.size()}, {"success_rate", rate},
                      {"mean_ms", Mean(times)}, {"median_ms", Median(times)}, {"median_nodes", Median(nodes)},
                      {"mean_per", Mean(per)}, {"mean_initial_overlaps", Mean(overlaps)}});
      if (!options.json) {
        fmt::print("{:>4} {:<6} {:>5} {:>7.1f}% {:>10.1f} {:>10.1f} {:>8.0f} {:>8.3f} {:>9.1f}\n", n, algo,
                   piles.size(), 100 * rate, Mean(times), Median(times), Median(nodes), Mean(per), Mean(overlaps));
        std::fflush(stdout);
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"rows", rows}, {"seconds", seconds}}.dump(2) << "\n";
  } else {
    fmt::print("PER: (initial − refined translation error) / initial, against truth; {:.0f} s\n", seconds);
  }
  return 0;
}

}  // namespace pilesafe::cli
