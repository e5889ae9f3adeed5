// SAT (pilesafe) against FCL's penetration query on the same seeded overlapping pairs,
// for box–box, cylinder–cylinder and barrel–barrel (36 segments). Objects are built once;
// each iteration answers one pair. The closing table gives each SAT time as a ratio to
// FCL's libccd GJK/EPA measured in the same run.
//
//   build/release/tests/bench/sat_bench [--benchmark_min_time=0.5]
#include <map>
#include <memory>
#include <random>
#include <string>

#include <benchmark/benchmark.h>
#include <fcl/fcl.h>
#include <fmt/format.h>

#include "core/collision/sat.h"
#include "tests/common/fcl_shapes.h"

namespace pilesafe {
namespace {

constexpr std::uint64_t kSeed = 424242;
constexpr int kPairs = 512;

enum Kind { kBox, kCylinder, kBarrel };
const char* kKindNames[] = {"box-box", "cylinder-cylinder", "barrel-barrel"};

Shape RandomShape(Kind kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  switch (kind) {
    case kBox: return Box{{0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng)}};
    case kCylinder: return Cylinder{0.1 + 0.3 * u(rng), 0.2 + 0.8 * u(rng), 36};
    case kBarrel: {
      const double end = 0.1 + 0.25 * u(rng);
      return Barrel{end, end * (1.05 + 0.2 * u(rng)), 0.2 + 0.8 * u(rng), 36};
    }
  }
  return {};
}

using test::ToFcl;

struct PairSet {
  std::vector<std::pair<ConvexPolyhedron, ConvexPolyhedron>> polyhedra;
  std::vector<std::pair<fcl::CollisionObjectd, fcl::CollisionObjectd>> fcl;
};

// Overlapping pairs: B at the origin, A at a random offset, both randomly rotated.
const PairSet& Pairs(Kind kind) {
  static std::map<Kind, PairSet> cache;
  auto [it, inserted] = cache.try_emplace(kind);
  if (!inserted) return it->second;
  std::mt19937_64 rng(kSeed + kind);
  std::normal_distribution<double> g;
  while (static_cast<int>(it->second.polyhedra.size()) < kPairs) {
    const Shape sa = RandomShape(kind, rng), sb = RandomShape(kind, rng);
    const Pose pa{0.25 * Eigen::Vector3d(g(rng), g(rng), g(rng)),
                  Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized()};
    const Pose pb{Eigen::Vector3d::Zero(), Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized()};
    auto a = ConvexPolyhedron::FromShape(sa, pa);
    auto b = ConvexPolyhedron::FromShape(sb, pb);
    if (!CalcPenetration(a, b, 1e-6)) continue;
    it->second.polyhedra.emplace_back(std::move(a), std::move(b));
    it->second.fcl.emplace_back(fcl::CollisionObjectd(ToFcl(sa), pa.ToIsometry()),
                                fcl::CollisionObjectd(ToFcl(sb), pb.ToIsometry()));
  }
  return it->second;
}

void BM_Sat(benchmark::State& state) {
  const auto& pairs = Pairs(static_cast<Kind>(state.range(0))).polyhedra;
  size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(CalcPenetration(a, b));
  }
  state.SetLabel(kKindNames[state.range(0)]);
}

void BM_Fcl(benchmark::State& state, fcl::GJKSolverType solver) {
  const auto& pairs = Pairs(static_cast<Kind>(state.range(0))).fcl;
  fcl::CollisionRequestd request(1, true);
  request.gjk_solver_type = solver;
  size_t i = 0;
  for (auto _ : state) {
    const auto& [a, b] = pairs[i++ % pairs.size()];
    fcl::CollisionResultd result;
    fcl::collide(&a, &b, request, result);
    benchmark::DoNotOptimize(result);
  }
  state.SetLabel(kKindNames[state.range(0)]);
}

BENCHMARK(BM_Sat)->DenseRange(kBox, kBarrel);
BENCHMARK_CAPTURE(BM_Fcl, libccd, fcl::GST_LIBCCD)->DenseRange(kBox, kBarrel);
BENCHMARK_CAPTURE(BM_Fcl, indep, fcl::GST_INDEP)->DenseRange(kBox, kBarrel);

// Console output plus a closing table of ratios to FCL (libccd) from the same run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& run : runs) {
      if (run.run_type == Run::RT_Iteration) ns_[run.benchmark_name()] = run.GetAdjustedRealTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    fmt::print("\n{:<20} {:>10} {:>14} {:>14} {:>12}\n", "pair", "SAT ns", "FCL libccd ns", "FCL indep ns",
               "SAT / libccd");
    for (int k = kBox; k <= kBarrel; ++k) {
      const double sat = ns_[fmt::format("BM_Sat/{}", k)];
      const double ccd = ns_[fmt::format("BM_Fcl/libccd/{}", k)];
      const double indep = ns_[fmt::format("BM_Fcl/indep/{}", k)];
      fmt::print("{:<20} {:>10.0f} {:>14.0f} {:>14.0f} {:>12.2f}\n", kKindNames[k], sat, ccd, indep, sat / ccd);
    }
  }

 private:
  std::map<std::string, double> ns_;
};

}  // namespace
}  // namespace pilesafe

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  pilesafe::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
