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

namespace pilesafe::cli {

int RunGenerate(const GenerateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PileOptions pile;
  pile.kind = options.kind;
  pile.objects = options.objects;
  pile.seed = options.seed;
  Scene scene = GeneratePile(pile);
  if (options.noise_t != 0.0 || options.noise_r_deg != 0.0) {  // ApplyPoseNoise rejects bad values
    ApplyPoseNoise(&scene, options.noise_t, options.noise_r_deg, options.seed);
  }
  std::string points;
  if (options.detect > 0) {
    // The thesis' incomplete detection: what a Kinect at the open end sees enough of.
    const RangeSensor kinect = SensorByName("kinect");
    const Pose X_WS = DefaultSensorPose();
    const RangeScan scan = SimulateScan(scene, kinect, X_WS, options.seed);
    scene = SelectDetection(scene, scan, options.detect, options.seed);
    const std::filesystem::path pcd = std::filesystem::path(options.output).replace_extension(".pcd");
    WritePcdFile({static_cast<std::uint32_t>(scan.width), static_cast<std::uint32_t>(scan.height), scan.points_S,
                  scan.intensity, {scan.object.begin(), scan.object.end()}, X_WS},
                 pcd);
    scene.points = pcd.filename().string();  // beside the scene file
    points = pcd.string();
  }
  WriteSceneFile(scene, options.output);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const GeneratorInfo& g = *scene.generator;
  if (options.json) {
    nlohmann::ordered_json out = {{"objects", g.objects}, {"tries", g.tries}, {"max_penetration", g.max_penetration},
                                  {"file", options.output}, {"seconds", seconds}};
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

}  // namespace pilesafe::cli
