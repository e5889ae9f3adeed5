#include <chrono>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/loaded_scene.h"

namespace pilesafe::cli {
namespace {

nlohmann::ordered_json Point(const Eigen::Vector3d& p) { return {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0}; }

}  // namespace

int RunSupport(const SceneOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const LoadedScene loaded = LoadScene(options.scene_path);
  const SupportAnalyzer analyzer = AnalyseConsistentScene(loaded);
  const auto act = analyzer.Act();
  const auto supp = analyzer.DirectSupport();
  const double time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto& ids = loaded.ids;

  if (options.json) {
    nlohmann::ordered_json out = {{"scene", loaded.path},
                                  {"contacts", nlohmann::ordered_json::array()},
                                  {"act", nlohmann::ordered_json::array()},
                                  {"supp", nlohmann::ordered_json::array()}};
    for (const auto& c : analyzer.contacts()) {
      nlohmann::ordered_json points = nlohmann::ordered_json::array();
      for (const auto& p : c.points_W) points.push_back(Point(p));
      out["contacts"].push_back({{"a", ids[c.a]},
                                 {"b", ids[c.b]},
                                 {"type", ContactTypeName(c.type)},
                                 {"points", points},
                                 {"normal", Point(c.n_W)}});
    }
    for (const auto& [upper, lower] : act) out["act"].push_back({ids[upper], ids[lower]});
    for (const auto& [z, x] : supp) out["supp"].push_back({ids[z], ids[x]});
    out["time_ms"] = time_ms;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  fmt::print("{}: {} objects, {} contacts, {} ACT and {} direct SUPP relations ({:.1f} ms)\n", loaded.path, ids.size(),
             analyzer.contacts().size(), act.size(), supp.size(), time_ms);
  for (const auto& c : analyzer.contacts()) {
    fmt::print("  contact {} / {}: {} of {} point{}\n", ids[c.a], ids[c.b], ContactTypeName(c.type), c.points_W.size(),
               c.points_W.size() == 1 ? "" : "s");
  }
  for (const auto& [upper, lower] : act)
    fmt::print("  ACT({}, {}): {} presses on {}\n", ids[upper], ids[lower], ids[upper], ids[lower]);
  for (const auto& [z, x] : supp)
    fmt::print("  SUPP({}, {}): without {}, {} cannot rest\n", ids[z], ids[x], ids[z], ids[x]);
  return 0;
}

Command SupportCommand() {
  auto o = std::make_shared<SceneOptions>();
  return {"support", "Contacts, ACT and direct SUPPORT relations of a complete scene (thesis 5.2).",
          [o](Arguments& args) { DeclareSceneOptions(args, o.get(), "Scene file (JSON)"); },
          [o] { return RunSupport(*o); }};
}

void DeclareSceneOptions(Arguments& args, SceneOptions* options, const std::string& scene_help) {
  args.Add({.names = "scene", .target = &options->scene_path, .help = scene_help, .required = true});
  args.Flag("--json", &options->json, kJsonHelp);
}

}  // namespace pilesafe::cli
