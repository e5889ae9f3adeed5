#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/io/pcd_io.h"
#include "core/io/scene_io.h"
#include "core/sim/detection.h"
#include "core/sim/pile_generator.h"
#include "core/sim/pose_noise.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/parallel_jobs.h"

namespace pilesafe::cli {

namespace {

int GenerateOne(const GenerateOptions& options, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  PileOptions pile;
  pile.kind = options.kind;
  pile.objects = options.objects;
  pile.seed = options.seed;
  SceneFile file = GeneratePile(pile);
  if (options.noise_t != 0.0 || options.noise_r_deg != 0.0) {  // ApplyPoseNoise rejects bad values
    ApplyPoseNoise(&file, options.noise_t, options.noise_r_deg, options.seed);
  }
  std::string points;
  if (options.detect > 0) {
    // The thesis' incomplete detection: what a Kinect at the open end sees enough of.
    const RangeSensor kinect = SensorByName("kinect");
    const Pose X_WS = DefaultSensorPose();
    const RangeScan scan = SimulateScan(file.scene, kinect, X_WS, options.seed);
    file = SelectDetection(file, scan, options.detect, options.seed);
    const std::filesystem::path pcd = std::filesystem::path(options.output).replace_extension(".pcd");
    WritePcdFile({static_cast<std::uint32_t>(scan.width),
                  static_cast<std::uint32_t>(scan.height),
                  scan.points_S,
                  scan.intensity,
                  {scan.object.begin(), scan.object.end()},
                  X_WS},
                 pcd);
    file.points = pcd.filename().string();  // beside the scene file
    points = pcd.string();
  }
  WriteSceneFile(file, options.output);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const GeneratorInfo& g = *file.generator;
  if (quiet) return 0;
  if (options.json) {
    nlohmann::ordered_json out = {{"objects", g.objects},
                                  {"tries", g.tries},
                                  {"max_penetration", g.max_penetration},
                                  {"file", options.output},
                                  {"seconds", seconds}};
    if (options.detect > 0) {
      out["detected"] = options.detect;
      out["points"] = points;
    }
    std::cout << out.dump(2) << "\n";
  } else {
    fmt::print("{}: {} {} objects settled in {} tr{} ({:.1f} s), largest penetration {:.2e} m\n", options.output,
               g.objects, g.kind, g.tries, g.tries == 1 ? "y" : "ies", seconds, g.max_penetration);
    if (options.detect > 0) {
      fmt::print("  incomplete detection: {} objects kept of the visible layer; Kinect scan in {}\n", options.detect,
                 points);
    }
  }
  return 0;
}

// Many piles, seeds seed … seed + count − 1, on `jobs` threads (each Bullet world is its
// own), into the folder `output`, with progress on stderr.
int GenerateBatch(const GenerateOptions& options) {
  const std::filesystem::path dir = options.output;
  std::filesystem::create_directories(dir);
  const std::vector<int> piles = ParseShard(options.shard, "generate --shard").Of(options.count);  // k of seed + k
  const int count = static_cast<int>(piles.size());
  const int jobs = std::max(1, std::min(options.jobs, count));
  const auto one = [&](int i) {
    GenerateOptions pile = options;
    pile.seed = options.seed + static_cast<unsigned long long>(piles[static_cast<size_t>(i)]);
    pile.output = (dir / fmt::format("{}_{}_{}.json", options.kind, options.objects, pile.seed)).string();
    pile.json = false;
    return pile;
  };
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> failures = RunParallel(
      count, jobs, [&](int i) { return one(i).output; }, [&](int i) { GenerateOne(one(i), /*quiet=*/true); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"piles", count - static_cast<int>(failures.size())},
                                        {"failed", failures},
                                        {"folder", dir.string()},
                                        {"jobs", jobs},
                                        {"seconds", seconds}}
                     .dump(2)
              << "\n";
  } else {
    fmt::print("{}: {} piles of {} {} objects on {} threads in {:.1f} s, {} failed\n", dir.string(),
               count - failures.size(), options.objects, options.kind, jobs, seconds, failures.size());
    for (const auto& f : failures) fmt::print("  {}\n", f);
  }
  return failures.empty() ? 0 : 1;
}

}  // namespace

int RunGenerate(const GenerateOptions& options) {
  if (options.count > 1) return GenerateBatch(options);
  try {
    return GenerateOne(options, false);
  } catch (const NoSettledPile& e) {  // an outcome of the physics, not a bug: say why each try failed
    fmt::print(stderr, "pilesafe generate: {}\n", e.what());
    return 1;
  }
}

Command GenerateCommand() {
  auto o = std::make_shared<GenerateOptions>();
  o->jobs = DefaultJobs();
  return {"generate", "Drop objects into a 20-foot container with Bullet until they rest; write the scene.",
          [o](Arguments& args) {
            args.Add({.names = "--kind",
                      .target = &o->kind,
                      .help = "box, cylinder, barrel, carton (0.59 × 0.57 × 0.55 m), tire (P205/55R16) or mix (box, "
                              "cylinder, barrel)",
                      .check = {.choices = kAllPileKinds}});
            args.Add({.names = "--objects",
                      .target = &o->objects,
                      .help = "Number of objects, 1 to 100",
                      .check = {.min = 1, .max = 100}});
            args.Add({.names = "--seed", .target = &o->seed, .help = "Random seed"});
            args.Add({.names = "--noise-t",
                      .target = &o->noise_t,
                      .help = "Gaussian σ of each position component, metres (thesis: 0.05); truth keeps the rest "
                              "poses and each object's pose_covariance holds σ²",
                      .check = {.min = 0.0}});
            args.Add({.names = "--noise-r-deg",
                      .target = &o->noise_r_deg,
                      .help = "Gaussian σ of each roll-pitch-yaw angle, degrees (thesis: 5)",
                      .check = {.min = 0.0}});
            args.Add({.names = "--detect",
                      .target = &o->detect,
                      .help = "Keep only M objects drawn from what a Kinect at the open end sees (complete: "
                              "false); the scan goes beside the scene as FILE.pcd",
                      .check = {.positive = true}});
            args.Add({.names = "--count",
                      .target = &o->count,
                      .help = "Generate this many piles (seeds SEED, SEED+1, ...) into the folder given by -o, "
                              "named KIND_N_SEED.json, with progress on stderr",
                      .check = {.min = 1, .max = 100000}});
            args.Add({.names = "--jobs",
                      .target = &o->jobs,
                      .help = "Threads for --count (one Bullet world each)",
                      .check = {.min = 1, .max = 64}});
            args.Add({.names = "--shard",
                      .target = &o->shard,
                      .help = "With --count: only the piles k (seed SEED+k) with k mod N = I; shards may share the "
                              "folder"});
            args.Add({.names = "-o,--output",
                      .target = &o->output,
                      .help = "Scene file to write (a folder with --count)",
                      .required = true});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunGenerate(*o); }};
}

}  // namespace pilesafe::cli
