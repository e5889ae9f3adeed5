// Pose refinement of fixed seeded noisy piles (mixed kinds, σ = 5 cm and 5°, the thesis'
// noise), so that regressions show: pilesafe's search (A*, the deepest pair's actions,
// w = 10) against the thesis' (A* over every pair's actions, w = 1) and depth-limited search,
// same piles, same run. Counters: success (1/0), nodes, depth of the solution.
//
//   build/release/tests/bench/refine_bench
#include <map>

#include <benchmark/benchmark.h>

#include "core/refine/refiner.h"
#include "core/scene/scene.h"
#include "core/sim/pile_generator.h"
#include "core/sim/pose_noise.h"

namespace pilesafe {
namespace {

struct Pile {
  Bodies bodies;
};

const Pile& NoisyPile(int objects) {
  static std::map<int, Pile> piles;
  auto it = piles.find(objects);
  if (it != piles.end()) return it->second;
  PileOptions options;
  options.kind = "mix";
  options.objects = objects;
  options.seed = 101;
  Scene scene = GeneratePile(options).scene;
  ApplyPoseNoise(&scene, 0.05, 5.0, options.seed);
  Pile pile;
  pile.bodies = BuildBodies(scene.objects, "bench pile");
  return piles.emplace(objects, std::move(pile)).first->second;
}

// arg 0: objects; arg 1: 0 pilesafe's A*, 1 the thesis' A*, 2 depth-limited (deepest pair).
void BM_Refine(benchmark::State& state) {
  const Pile& pile = NoisyPile(static_cast<int>(state.range(0)));
  RefineOptions options;
  if (state.range(1) == 1) {
    options.actions = RefineOptions::Actions::kEveryPair;
    options.heuristic_weight = 1.0;
  }
  if (state.range(1) == 2) options.algorithm = RefineOptions::Algorithm::kDepthLimited;
  RefineResult result;
  for (auto _ : state) result = Refine(pile.bodies, options);
  state.counters["success"] = result.success;
  state.counters["nodes"] = result.nodes;
  state.counters["depth"] = result.depth;
}
BENCHMARK(BM_Refine)->ArgsProduct({{10, 30}, {0, 1, 2}})->Unit(benchmark::kMillisecond)->MinTime(0.5);

}  // namespace
}  // namespace pilesafe

BENCHMARK_MAIN();
