#include <chrono>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/io/scene_io.h"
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
  WriteSceneFile(scene, options.output);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const GeneratorInfo& g = *scene.generator;
  if (options.json) {
    nlohmann::ordered_json out = {{"objects", g.objects}, {"tries", g.tries}, {"max_penetration", g.max_penetration},
                                  {"file", options.output}, {"seconds", seconds}};
    std::cout << out.dump(2) << "\n";
  } else {
    fmt::print("{}: {} {} objects settled in {} tr{} ({:.1f} s), largest penetration {:.2e} m\n", options.output,
               g.objects, g.kind, g.tries, g.tries == 1 ? "y" : "ies", seconds, g.max_penetration);
  }
  return 0;
}

}  // namespace pilesafe::cli
