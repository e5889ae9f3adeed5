#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/detect/detector.h"
#include "core/io/scene_io.h"
#include "core/learn/icso_decider.h"
#include "core/learn/support_dataset.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/container.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/unload_loop.h"

namespace pilesafe::cli {
namespace {

ScanDecision ToScanDecision(const CandidateRanking& ranking, const std::vector<std::string>& ids) {
  ScanDecision out;
  out.status = std::string(StageStatusName(ranking.status));
  out.reason = ranking.reason;
  out.mode = std::string(AnalysisModeName(ranking.mode));
  for (const auto& r : ranking.ranking) {
    ScanDecision::Candidate c{ids[r.object], r.expected_cost, {}, r.p_safe, r.samples};
    for (int w : r.would_move) c.would_move.push_back(ids[w]);
    out.ranking.push_back(std::move(c));
  }
  for (int u : ranking.unexplained) out.unexplained.push_back(ids[u]);
  return out;
}

}  // namespace

std::optional<ScanDecision> DecideDirectly(const Scene& detection, std::uint64_t scan_id,
                                           const RefineStageOptions& refine, const IcsoInputs& icso, CsoSettings cso) {
  const auto start = std::chrono::steady_clock::now();
  const std::string scan = "scan " + std::to_string(scan_id);
  cso.seed = scan_id;
  const RefineStageResult refined = RunRefineStage(detection, refine, scan);
  SupportGraph graph;
  if (refined.status == StageStatus::kOk) {
    graph = RunSupportStage(refined.scene, scan, icso, cso);
  } else {
    graph.status = refined.status;
    graph.reason = refined.reason;
  }
  ScanDecision decision = ToScanDecision(RunDecisionStage(graph), graph.ids);
  decision.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return decision;
}

std::function<std::vector<CloudDetection>(const RangeScan&, const Pose&)> CloudDetector() {
  return [](const RangeScan& scan, const Pose& X_WS) {
    const DetectionResult result = DetectObjects(CloudToWorld(scan.points_S, scan.width, scan.height, X_WS),
                                                 Container::Walls(), DetectorSettings{.catalogue = DefaultCatalogue()});
    std::vector<CloudDetection> objects;
    for (size_t i = 0; i < result.objects.size(); ++i) {
      CloudDetection d;
      d.object = ToSceneObject(result.objects[i], "D" + std::to_string(i));
      d.rays = result.objects[i].cloud_index;
      objects.push_back(std::move(d));
    }
    return objects;
  };
}

int RunUnload(const UnloadCommandOptions& options) {
  SimulatedCell cell(ReadScene(options.scene_path), options.cell);
  UnloadOptions loop = options.loop;
  loop.print = !options.json;
  if (!loop.scans_folder.empty()) {
    std::error_code error;
    std::filesystem::create_directories(loop.scans_folder, error);
    if (error) throw InputError(fmt::format("--save-scans {}: {}", loop.scans_folder, error.message()));
  }
  CsoSettings cso = options.cso;
  const RefineStageOptions refine =
      options.refine == "translations" ? RefineStageOptions{.settle = std::nullopt} : RefineStageOptions{};
  if (options.refine == "translations") cso.refine.settle.reset();
  // Incomplete detections (--detect, --miss-rate) are decided by ICSO from the cell's scan.
  std::optional<SupportClassifier> classifier;
  if (options.cell.detect_visible > 0 || options.cell.miss_rate > 0.0 || options.cell.detector ||
      !options.model.empty()) {
    classifier = LoadClassifierOrDefault(options.model);
  }
  const auto decide = [&](const Scene& detection, std::uint64_t scan) {
    std::vector<Eigen::Vector3f> cloud_W;
    if (cell.last_scan() != nullptr) cloud_W = ScanPointsInWorld(cell.last_scan()->points_S, cell.last_sensor_pose());
    return DecideDirectly(detection, scan, refine, {classifier ? &*classifier : nullptr, &cloud_W}, cso);
  };
  if (options.oracle) {
    loop.annotate = [](const Scene& pile, const ScanDecision& decision) {
      return nlohmann::ordered_json{{"candidates", OracleCandidates(pile, decision)}};
    };
  }
  const auto result = RunUnloadLoop(cell, decide, loop);
  if (options.json) std::cout << result.dump(2) << "\n";
  return 0;
}

void DeclareUnloadOptions(Arguments& args, UnloadCommandOptions* o) {
  args.Add({.names = "scene",
            .target = &o->scene_path,
            .help = "Scene file of a resting pile (pilesafe generate)",
            .required = true});
  args.Add({.names = "--policy",
            .target = &o->loop.policy,
            .help = "pilesafe (best ranked), topmost (the highest centroid the detection shows) or random",
            .check = {.choices = {"pilesafe", "topmost", "random"}}});
  args.Add({.names = "--detections",
            .target = &o->detections,
            .help = "Where each scan's objects come from: truth (the pile's true poses), noisy (true poses with "
                    "Gaussian noise of --noise-t and --noise-r-deg, the σ² in each pose_covariance) or clouds "
                    "(pilesafe's detector on a simulated Kinect scan: incomplete, decided by ICSO)",
            .check = {.choices = {"truth", "noisy", "clouds"}}});
  args.Add({.names = "--noise-t",
            .target = &o->cell.noise_t,
            .help = "--detections noisy: σ of each position component, metres",
            .check = {.min = 0.0}});
  args.Add({.names = "--noise-r-deg",
            .target = &o->cell.noise_r_deg,
            .help = "--detections noisy: σ of each roll-pitch-yaw angle, degrees",
            .check = {.min = 0.0}});
  args.Add({.names = "--miss-rate",
            .target = &o->cell.miss_rate,
            .help = "Probability that a detection misses an object (incomplete: decided by ICSO)",
            .check = {.min = 0.0, .max = 0.99}});
  args.Add({.names = "--detect",
            .target = &o->cell.detect_visible,
            .help = "Each detection keeps M objects of what the Kinect sees (the thesis' incomplete detection, "
                    "decided by ICSO)",
            .check = {.min = 1, .max = 100}});
  args.Add({.names = "--seed", .target = &o->cell.seed, .help = "Seed of the detections' noise and the random policy"});
  args.Add({.names = "--max-steps", .target = &o->loop.max_steps, .help = "Stop after this many removals"});
  args.Add({.names = "--save-stop",
            .target = &o->loop.stop_scene_path,
            .help = "When the loop stops for want of a ranking, write the last detection to this scene file"});
  args.Add({.names = "--save-scans",
            .target = &o->loop.scans_folder,
            .help = "Write every scan's detection, with the pile's true objects, to this folder as scan_N.json (N the "
                    "scan id; the folder is made)"});
  args.Flag("--json", &o->json, kJsonHelp);
}

void ResolveDetections(UnloadCommandOptions& o) {
  const bool noise = o.cell.noise_t > 0.0 || o.cell.noise_r_deg > 0.0;
  if (o.detections == "clouds") {
    if (noise) throw InputError("--noise-t and --noise-r-deg apply to --detections noisy, not clouds");
    if (o.cell.detect_visible > 0 || o.cell.miss_rate > 0.0) {
      throw InputError("--detect and --miss-rate simulate a detector; --detections clouds runs the real one");
    }
    o.cell.detector = CloudDetector();
  }
  if (o.detections == "truth" && noise) {
    throw InputError("--noise-t and --noise-r-deg apply to --detections noisy, not truth");
  }
  if (o.detections == "noisy" && !noise) {
    throw InputError("--detections noisy needs --noise-t or --noise-r-deg above 0");
  }
  o.loop.seed = o.cell.seed;
}

Command UnloadCommand() {
  auto o = std::make_shared<UnloadCommandOptions>();
  return {"unload",
          "Offline closed loop without DDS: decide, remove in Bullet, settle, rescan, until the pile is empty.",
          [o](Arguments& args) {
            DeclareUnloadOptions(args, o.get());
            args.Add({.names = "--model",
                      .target = &o->model,
                      .help = "Support classifier for incomplete detections (default: the shipped one)",
                      .check = {.existing_file = true}});
            args.Add({.names = "--refine",
                      .target = &o->refine,
                      .help = "settle (the penetration search, then a settle under gravity with each object within "
                              "3 σ of its detected pose) or translations (the thesis' search alone)",
                      .check = {.choices = {"settle", "translations"}}});
            args.Add({.names = "--samples-min",
                      .target = &o->cso.samples_min,
                      .help = "Fewest pose samples behind each p_safe when the detections carry a covariance; 0: "
                              "the detected poses alone",
                      .check = {.min = 0, .max = 100000}});
            args.Add({.names = "--sample-budget",
                      .target = &o->sample_budget_s,
                      .help = "Seconds the sampling may take per scan beyond --samples-min",
                      .check = {.min = 0.0, .max = 3600.0}});
            args.Flag("--oracle", &o->oracle,
                      "At every scan, let Bullet remove each candidate in turn from the true pile and keep what "
                      "each moved in the step's annotation, for tools/ranking_regret.py (slow)");
            args.Flag("--no-wall-friction", &o->no_wall_friction,
                      "The complete-set analysis without friction on the container walls' vertical planes (the "
                      "design's statics: normal force only there)");
          },
          [o] {
            ResolveDetections(*o);
            o->cso.wall_friction = !o->no_wall_friction;
            o->cso.time_budget = std::chrono::duration<double>(o->sample_budget_s);
            return RunUnload(*o);
          }};
}

}  // namespace pilesafe::cli
