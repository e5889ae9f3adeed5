// Full support analysis of a complete scene — contacts, ACT, direct SUPP, cascades of every
// movable object and the CSO ranking (DecideCso) — with pilesafe's cascade (joint
// equilibrium, friction margin) and, as the reference in the same run, the thesis' statics
// (each object alone with its neighbours held).
//
// Scenes: generated barrel piles of 10, 25, 50 and 100 (Bullet, seed 1), and
// tests/data/barrel_stack_100.json, 100 standing barrels (two layers of 10 × 5, turned by
// half a segment so that neighbours touch bulge to bulge and each top barrel stands end to
// end on the one below): the 100-barrel target on a regular pile as well as on a
// chaotic one.
//
//   build/release/tests/bench/support_bench [--benchmark_repetitions=3]
#include <filesystem>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "core/decide/cso_decision.h"
#include "core/io/scene_io.h"
#include "core/sim/pile_generator.h"
#include "core/support/support_analyzer.h"

namespace pilesafe {
namespace {

// A generated pile of `objects` barrels, or the stack for objects = 0.
const Scene& CachedScene(int objects) {
  static std::map<int, Scene> scenes;
  auto [it, added] = scenes.try_emplace(objects);
  if (added) {
    if (objects == 0) {
      it->second = ReadScene(std::filesystem::path(PILESAFE_TEST_DATA_DIR) / "barrel_stack_100.json");
    } else {
      PileOptions options;
      options.kind = "barrel";
      options.objects = objects;
      it->second = GeneratePile(options).scene;
    }
  }
  return it->second;
}

void FullAnalysis(benchmark::State& state, bool thesis) {
  const Scene& scene = CachedScene(static_cast<int>(state.range(0)));
  std::vector<std::string> ids;
  for (const auto& o : scene.objects) ids.push_back(o.id);
  const Bodies bodies = BuildBodies(scene.objects, scene.name);
  const auto masses = ObjectMasses(scene.objects, bodies.polyhedra());
  const SupportOptions options =
      thesis ? SupportOptions::Thesis(scene.contact_tolerance, scene.friction_max)
             : SupportOptions{.contact_tolerance = scene.contact_tolerance, .friction_max = scene.friction_max};
  size_t contacts = 0, supp = 0, unsafe = 0;
  for (auto _ : state) {
    const SupportAnalyzer analyzer(bodies, options, masses);
    benchmark::DoNotOptimize(analyzer.Act());
    supp = analyzer.DirectSupport().size();
    const Decision decision = DecideCso(analyzer, ids);
    contacts = analyzer.contacts().size();
    unsafe = 0;
    for (const auto& ranked : decision.ranking) unsafe += ranked.would_move.empty() ? 0 : 1;
  }
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["supp"] = static_cast<double>(supp);
  state.counters["unsafe"] = static_cast<double>(unsafe);
}

void BM_FullAnalysis(benchmark::State& state) { FullAnalysis(state, false); }
void BM_FullAnalysisThesisStatics(benchmark::State& state) { FullAnalysis(state, true); }

// Argument: the generated pile's barrels, 0 for the stack.
BENCHMARK(BM_FullAnalysis)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullAnalysisThesisStatics)->Arg(10)->Arg(25)->Arg(50)->Arg(100)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pilesafe

BENCHMARK_MAIN();
