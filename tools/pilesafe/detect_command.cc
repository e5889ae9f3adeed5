// pilesafe detect: objects from a PCD cloud; pilesafe eval detect: the detector against the
// truth on generated piles scanned by the four simulated sensors (thesis chapter 3).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/detect/detector.h"
#include "core/detect/fpfh_ndt.h"
#include "core/detect/sensor_noise.h"
#include "core/io/pcd_io.h"
#include "core/io/scene_io.h"
#include "core/metrics/metrics.h"
#include "core/scene/container.h"
#include "core/sim/pile_generator.h"
#include "core/sim/range_sensor.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/parallel_jobs.h"

namespace pilesafe::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<Shape> ReadCatalogue(const std::string& path) {
  return path.empty() ? DefaultCatalogue() : ReadCatalogueFile(path);
}

std::vector<SceneObject> ReadContainer(const std::string& path) {
  if (path.empty()) return Container::Walls();
  std::vector<SceneObject> statics;
  for (auto& object : ReadScene(path).objects) {
    if (object.is_static) statics.push_back(std::move(object));
  }
  if (statics.empty()) throw InputError(fmt::format("{}: no static objects to take as the container", path));
  return statics;
}

// One scan through the chosen method, with the sensor's noise model and the catalogue.
DetectionResult Detect(const std::string& method, const WorldCloud& cloud, const std::vector<SceneObject>& container,
                       const std::vector<Shape>& catalogue, const RangeSensor& sensor, std::uint64_t seed) {
  if (method == "fpfh-ndt") {
    FpfhNdtSettings settings{.catalogue = catalogue, .seed = seed};
    UseSensorNoise(sensor, settings);
    return DetectByFpfhNdt(cloud, container, settings);
  }
  DetectorSettings settings{.catalogue = catalogue};
  UseSensorNoise(sensor, settings);
  return DetectObjects(cloud, container, settings);
}

int RunDetect(const DetectOptions& options) {
  const PcdCloud pcd = ReadPcdFile(options.cloud_path);
  const std::vector<Shape> catalogue = ReadCatalogue(options.catalogue_path);
  const std::vector<SceneObject> container = ReadContainer(options.container_path);
  const auto start = std::chrono::steady_clock::now();
  const WorldCloud cloud =
      CloudToWorld(pcd.points, static_cast<int>(pcd.width), static_cast<int>(pcd.height), pcd.viewpoint);
  const DetectionResult result = Detect(options.method, cloud, container, catalogue, SensorByName(options.sensor), 1);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  SceneFile file{.points = options.cloud_path};
  Scene& scene = file.scene;
  scene.name = fmt::format("detected in {}", std::filesystem::path(options.cloud_path).filename().string());
  scene.complete = false;  // only what is seen is detected
  scene.objects = container;
  nlohmann::ordered_json objects = nlohmann::ordered_json::array();
  for (size_t i = 0; i < result.objects.size(); ++i) {
    const DetectedObject& d = result.objects[i];
    SceneObject o = ToSceneObject(d, fmt::format("D{}", i));
    o.surface = std::holds_alternative<Box>(d.shape) ? "carton" : "";
    scene.objects.push_back(o);
    objects.push_back({{"id", o.id},
                       {"shape", ShapeKindName(d.shape)},
                       {"confidence", d.confidence},
                       {"points", d.points},
                       {"faces", d.faces},
                       {"from_catalogue", d.from_catalogue}});
  }
  WriteSceneFile(file, options.output);
  nlohmann::ordered_json surfaces = nlohmann::ordered_json::array();
  for (const auto& f : result.found_surfaces) {
    const auto v = [](const Eigen::Vector3d& x) { return std::vector<double>{x.x(), x.y(), x.z()}; };
    surfaces.push_back({{"centroid", v(f.centroid_W)},
                        {"normal", v(f.normal_W)},
                        {"points", f.points},
                        {"curved", f.curved},
                        {"object", f.object >= 0 ? nlohmann::ordered_json(fmt::format("D{}", f.object)) : nullptr}});
  }
  if (options.json) {
    std::cout << nlohmann::ordered_json{{"file", options.output},
                                        {"method", options.method},
                                        {"objects", objects},
                                        {"returns", result.returns},
                                        {"kept", result.kept},
                                        {"surfaces", surfaces},
                                        {"unexplained_points", result.unexplained},
                                        {"time_ms", ms}}
                     .dump(2)
              << "\n";
    return 0;
  }
  fmt::print("{}: {} objects from {} returns ({} inside the container, {} explained) in {:.0f} ms → {}\n",
             options.cloud_path, result.objects.size(), result.returns, result.kept, result.kept - result.unexplained,
             ms, options.output);
  return 0;
}

// ---- eval detect ----

// The thesis' protocol: the sensor at the container's middle height, `distance` in front of
// its open end, looking in and 15° down.
Pose EvalSensorPose(double distance) {
  Pose X_WS;
  X_WS.p_WB = Eigen::Vector3d(distance, 0.0, Container::kHeight / 2.0);
  X_WS.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ())) *
              Eigen::Quaterniond(Eigen::AngleAxisd(15.0 * kDeg, Eigen::Vector3d::UnitY()));
  return X_WS;
}

// One scan's score against the truth.
struct ScanScore {
  int visible = 0;    // movable objects at least half visible
  int found = 0;      // of them, matched by a detection of their kind within kFoundDistance
  int successes = 0;  // of them, matched within the success thresholds
  int detections = 0;
  int true_detections = 0;                    // matched to some movable object, seen or not
  std::vector<double> translation, rotation;  // of the matched visible objects
  double time_ms = 0.0;
};

constexpr double kFoundDistance = 0.15;  // metres between centres

// A scan's score as a unit of the report, with the cell it belongs to.
nlohmann::ordered_json ToJson(const ScanScore& s, const std::string& method, const std::string& sensor,
                              const std::string& kind, double distance, std::uint64_t seed) {
  return {{"method", method},
          {"sensor", sensor},
          {"kind", kind},
          {"distance_m", distance},
          {"seed", seed},
          {"visible", s.visible},
          {"found", s.found},
          {"successes", s.successes},
          {"detections", s.detections},
          {"true_detections", s.true_detections},
          {"translation_m", s.translation},
          {"rotation_rad", s.rotation},
          {"time_ms", s.time_ms}};
}

ScanScore ScanScoreFromJson(const nlohmann::ordered_json& j) {
  return {.visible = j.at("visible").get<int>(),
          .found = j.at("found").get<int>(),
          .successes = j.at("successes").get<int>(),
          .detections = j.at("detections").get<int>(),
          .true_detections = j.at("true_detections").get<int>(),
          .translation = j.at("translation_m").get<std::vector<double>>(),
          .rotation = j.at("rotation_rad").get<std::vector<double>>(),
          .time_ms = j.at("time_ms").get<double>()};
}

ScanScore Score(const Scene& pile, const RangeScan& scan, const DetectionResult& result, const EvalDetectOptions& o) {
  ScanScore score;
  score.detections = static_cast<int>(result.objects.size());
  // Greedy one-to-one matching by centre distance.
  struct Pair {
    double distance;
    int truth, detection;
    PoseError error;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < pile.objects.size(); ++t) {
    if (pile.objects[t].is_static) continue;
    for (size_t d = 0; d < result.objects.size(); ++d) {
      const auto error = DetectionError(pile.objects[t], result.objects[d].shape, result.objects[d].pose);
      if (error && error->translation < kFoundDistance) {
        pairs.push_back({error->translation, static_cast<int>(t), static_cast<int>(d), *error});
      }
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  std::vector<char> truth_used(pile.objects.size(), 0);
  std::vector<char> detection_used(result.objects.size(), 0);
  std::vector<std::optional<PoseError>> matched(pile.objects.size());
  for (const auto& p : pairs) {
    if (truth_used[static_cast<size_t>(p.truth)] || detection_used[static_cast<size_t>(p.detection)]) continue;
    truth_used[static_cast<size_t>(p.truth)] = detection_used[static_cast<size_t>(p.detection)] = 1;
    matched[static_cast<size_t>(p.truth)] = p.error;
    ++score.true_detections;
  }
  for (size_t t = 0; t < pile.objects.size(); ++t) {
    if (pile.objects[t].is_static || scan.visible_fraction[t] < 0.5) continue;
    ++score.visible;
    if (!matched[t]) continue;
    ++score.found;
    score.translation.push_back(matched[t]->translation);
    score.rotation.push_back(matched[t]->rotation);
    if (matched[t]->translation <= o.max_translation && matched[t]->rotation <= o.max_rotation_deg * kDeg) {
      ++score.successes;
    }
  }
  return score;
}

// gnuplot data and script in `dir`, in the style of the thesis' Fig. 3.5: success against
// distance, a panel per kind (rows) and sensor (columns), a line per method.
void WritePlots(const std::filesystem::path& dir, const nlohmann::ordered_json& rows) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> kinds, sensors, methods;
  const auto add = [](std::vector<std::string>& list, const std::string& x) {
    if (std::find(list.begin(), list.end(), x) == list.end()) list.push_back(x);
  };
  for (const auto& row : rows) {
    add(kinds, row["kind"].get<std::string>());
    add(sensors, row["sensor"].get<std::string>());
    add(methods, row["method"].get<std::string>());
  }
  std::string panels =
      fmt::format("set multiplot layout {},{}\nset grid\nset key top right\nset yrange [0:1]\nset xrange [0.25:3.25]\n",
                  kinds.size(), sensors.size());
  std::ofstream data(dir / "eval_detect.dat");
  data << "# distance_m success_rate visible; one block per kind, sensor and method in the order of the script\n";
  int block = 0;
  for (const auto& kind : kinds) {
    for (const auto& sensor : sensors) {
      panels += fmt::format("set title '{} {}' noenhanced\nset xlabel 'distance m'\nset ylabel 'success rate'\nplot ",
                            sensor, kind);
      bool first = true;
      for (const auto& method : methods) {
        std::vector<std::pair<double, nlohmann::ordered_json>> points;
        for (const auto& row : rows) {
          if (row["kind"] == kind && row["sensor"] == sensor && row["method"] == method) {
            points.emplace_back(row["distance_m"].get<double>(), row);
          }
        }
        if (points.empty()) continue;
        std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (const auto& [distance, row] : points) {
          data << fmt::format("{} {} {}\n", distance,
                              row["success_rate"].is_number() ? row["success_rate"].get<double>() : std::nan(""),
                              row["visible"].get<int>());
        }
        data << "\n\n";
        panels += fmt::format("{}'eval_detect.dat' index {} using 1:2 with linespoints title '{}'", first ? "" : ", ",
                              block++, method);
        first = false;
      }
      panels += first ? "NaN notitle\n" : "\n";
    }
  }
  panels += "unset multiplot\n";
  const std::string size = fmt::format("{},{}", 360 * sensors.size(), 300 * kinds.size());
  std::ofstream(dir / "eval_detect.gp") << "# gnuplot eval_detect.gp → eval_detect.png and eval_detect.svg\n"
                                        << "set terminal pngcairo size " << size << "\nset output 'eval_detect.png'\n"
                                        << panels << "set terminal svg size " << size
                                        << "\nset output 'eval_detect.svg'\n"
                                        << panels;
}

// Whether every movable object of the pile has a catalogue shape: a template method can only
// find those.
bool AllInCatalogue(const Scene& pile, const std::vector<Shape>& catalogue) {
  return std::all_of(pile.objects.begin(), pile.objects.end(), [&](const SceneObject& o) {
    return o.is_static || std::any_of(catalogue.begin(), catalogue.end(), [&](const Shape& entry) {
             const auto error = DetectionError(o, entry, o.pose);
             return error && error->size < 1e-3;
           });
  });
}

int RunEvalDetect(const EvalDetectOptions& o) {
  nlohmann::ordered_json report;
  if (!o.merge.empty()) {
    report = MergeShardReports(o.merge, "scans", "eval detect", {"errors"});
    report["shard"] = "0/1";
  } else {
    report = {{"protocol",
               {{"kinds", o.kinds},
                {"piles_per_kind", o.piles},
                {"objects", o.objects},
                {"seed", o.seed},
                {"sensors", o.sensors},
                {"distances_m", o.distances},
                {"catalogue", o.catalogue_path},
                {"methods", o.methods},
                {"sensor_height_m", Container::kHeight / 2.0},
                {"sensor_pitch_down_deg", 15.0},
                {"max_translation_m", o.max_translation},
                {"max_rotation_deg", o.max_rotation_deg},
                {"found_within_m", kFoundDistance},
                {"visible_fraction_min", 0.5}}},
              {"shard", o.shard},
              {"scans", nlohmann::ordered_json::array()},
              {"errors", nlohmann::ordered_json::array()}};
    const std::vector<Shape> catalogue = ReadCatalogue(o.catalogue_path);
    std::vector<RangeSensor> sensors;
    for (const auto& name : o.sensors) sensors.push_back(SensorByName(name));
    struct PileJob {
      std::string kind;
      std::uint64_t seed;
    };
    const Shard shard = ParseShard(o.shard, "eval detect --shard");
    std::vector<PileJob> jobs;
    int unit = 0;  // the units: each pile of each kind, in this order
    for (const auto& kind : o.kinds) {
      for (int k = 0; k < o.piles; ++k) {
        if (shard.Has(unit++)) jobs.push_back({kind, o.seed + static_cast<std::uint64_t>(k)});
      }
    }
    std::vector<nlohmann::ordered_json> scans(jobs.size(), nlohmann::ordered_json::array());
    const auto errors = RunParallel(
        static_cast<int>(jobs.size()), o.jobs,
        [&](int k) {
          return fmt::format("{} pile seed {}", jobs[static_cast<size_t>(k)].kind, jobs[static_cast<size_t>(k)].seed);
        },
        [&](int k) {
          const PileJob& job = jobs[static_cast<size_t>(k)];
          PileOptions pile_options;
          pile_options.kind = job.kind;
          pile_options.objects = o.objects;
          pile_options.seed = job.seed;
          const Scene pile = GeneratePile(pile_options).scene;
          const bool templated = AllInCatalogue(pile, catalogue);
          for (const auto& sensor : sensors) {
            for (const double distance : o.distances) {
              const Pose X_WS = EvalSensorPose(distance);
              const std::uint64_t scan_seed = job.seed * 1000 + static_cast<std::uint64_t>(distance * 10);
              const RangeScan scan = SimulateScan(pile, sensor, X_WS, scan_seed);
              for (const auto& method : o.methods) {
                if (method == "fpfh-ndt" && !templated) continue;
                const auto start = std::chrono::steady_clock::now();
                const DetectionResult result =
                    Detect(method, CloudToWorld(scan.points_S, scan.width, scan.height, X_WS), pile.objects, catalogue,
                           sensor, scan_seed);
                ScanScore score = Score(pile, scan, result, o);
                score.time_ms =
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
                scans[static_cast<size_t>(k)].push_back(
                    ToJson(score, method, sensor.name, job.kind, distance, job.seed));
              }
            }
          }
        });
    for (auto& pile : scans) {
      for (auto& scan : pile) report["scans"].push_back(std::move(scan));
    }
    report["errors"] = errors;
  }
  for (const auto& e : report["errors"]) {
    std::fprintf(stderr, "pilesafe eval detect: %s\n", e.get<std::string>().c_str());
  }
  // Cells: sensor × kind × distance × method.
  std::map<std::tuple<std::string, std::string, double, std::string>, std::vector<ScanScore>> cells;
  for (const auto& unit : report["scans"]) {
    cells[{unit.at("sensor").get<std::string>(), unit.at("kind").get<std::string>(),
           unit.at("distance_m").get<double>(), unit.value("method", "pilesafe")}]
        .push_back(ScanScoreFromJson(unit));
  }

  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  fmt::print("{:<12} {:<9} {:>5} {:<9} {:>7} {:>8} {:>7} {:>9} {:>8} {:>8} {:>8}\n", "sensor", "kind", "dist", "method",
             "visible", "success", "recall", "precision", "med_cm", "med_deg", "ms/frame");
  for (const auto& [key, scores] : cells) {
    const auto& [sensor, kind, distance, method] = key;
    int visible = 0, found = 0, successes = 0, detections = 0, true_detections = 0;
    std::vector<double> translation, rotation, times;
    for (const auto& s : scores) {
      visible += s.visible;
      found += s.found;
      successes += s.successes;
      detections += s.detections;
      true_detections += s.true_detections;
      translation.insert(translation.end(), s.translation.begin(), s.translation.end());
      rotation.insert(rotation.end(), s.rotation.begin(), s.rotation.end());
      times.push_back(s.time_ms);
    }
    const auto ratio = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : std::nan(""); };
    nlohmann::ordered_json row = {{"sensor", sensor},
                                  {"kind", kind},
                                  {"distance_m", distance},
                                  {"method", method},
                                  {"scans", scores.size()},
                                  {"visible", visible},
                                  {"found", found},
                                  {"successes", successes},
                                  {"detections", detections},
                                  {"true_detections", true_detections},
                                  {"success_rate", ratio(successes, visible)},
                                  {"recall", ratio(found, visible)},
                                  {"precision", ratio(true_detections, detections)},
                                  {"median_translation_m", metrics::Median(translation)},
                                  {"median_rotation_deg", metrics::Median(rotation) / kDeg},
                                  {"median_ms", metrics::Median(times)}};
    fmt::print("{:<12} {:<9} {:>5.1f} {:<9} {:>7} {:>8.2f} {:>7.2f} {:>9.2f} {:>8.2f} {:>8.2f} {:>8.0f}\n", sensor,
               kind, distance, method, visible, row["success_rate"].get<double>(), row["recall"].get<double>(),
               row["precision"].get<double>(), 100 * row["median_translation_m"].get<double>(),
               row["median_rotation_deg"].get<double>(), row["median_ms"].get<double>());
    rows.push_back(std::move(row));
  }
  report["rows"] = rows;
  // pilesafe against the thesis' method on the same scans, over all distances: successes and
  // visible objects per sensor × kind × method.
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<int, int>> totals;
  for (const auto& row : rows) {
    auto& [successes, visible] = totals[{row["sensor"], row["kind"], row["method"]}];
    successes += row["successes"].get<int>();
    visible += row["visible"].get<int>();
  }
  nlohmann::ordered_json comparison = nlohmann::ordered_json::array();
  for (const auto& [key, fpfh] : totals) {
    const auto& [sensor, kind, method] = key;
    const auto ours = totals.find({sensor, kind, "pilesafe"});
    if (method != "fpfh-ndt" || ours == totals.end() || fpfh.second == 0) continue;
    const double rate_fpfh = static_cast<double>(fpfh.first) / fpfh.second;
    const double rate_ours = static_cast<double>(ours->second.first) / std::max(1, ours->second.second);
    if (comparison.empty()) {
      fmt::print("\n{:<12} {:<9} {:>7} {:>16} {:>16}\n", "sensor", "kind", "visible", "success pilesafe",
                 "success fpfh-ndt");
    }
    fmt::print("{:<12} {:<9} {:>7} {:>16.2f} {:>16.2f}\n", sensor, kind, fpfh.second, rate_ours, rate_fpfh);
    comparison.push_back({{"sensor", sensor},
                          {"kind", kind},
                          {"visible", fpfh.second},
                          {"success_rate_pilesafe", rate_ours},
                          {"success_rate_fpfh_ndt", rate_fpfh}});
  }
  report["comparison"] = comparison;
  if (!o.plots.empty()) WritePlots(o.plots, rows);
  if (!o.output.empty()) std::ofstream(o.output) << report.dump(2) << "\n";
  return report["errors"].empty() ? 0 : 1;
}

}  // namespace

Command DetectCommand() {
  auto o = std::make_shared<DetectOptions>();
  return {"detect",
          "Boxes, cylinders and barrels from a PCD cloud with its VIEWPOINT as the sensor pose; writes a detection "
          "(complete: false) as a scene file.",
          [o](Arguments& args) {
            args.Add({.names = "cloud",
                      .target = &o->cloud_path,
                      .help = "PCD file (as pilesafe scan writes it)",
                      .required = true});
            args.Add({.names = "--container",
                      .target = &o->container_path,
                      .help = "Scene file whose static objects are the container (default: the generator's 20-foot "
                              "container)"});
            args.Add({.names = "--catalogue",
                      .target = &o->catalogue_path,
                      .help = "JSON list of the shapes to look for, as scene files write shapes (default: the "
                              "thesis' carton 0.59 × 0.57 × 0.55 m and P205/55R16 tire; other sizes from the cloud)"});
            args.Add({.names = "--sensor",
                      .target = &o->sensor,
                      .help = "The sensor that took the cloud, for its range noise: kinect, sr4000, fotonic or "
                              "sick_lms200",
                      .check = {.choices = {"kinect", "sr4000", "fotonic", "sick_lms200"}}});
            args.Add({.names = "--method",
                      .target = &o->method,
                      .help = "pilesafe (planes and creases; cylinders, barrels) or fpfh-ndt (the thesis' "
                              "FPFH-NDT-PE: catalogue templates, FPFH + SAC-IA, then 3D-NDT)",
                      .check = {.choices = {"pilesafe", "fpfh-ndt"}}});
            args.Add({.names = "-o,--output", .target = &o->output, .help = "Scene file to write", .required = true});
            args.Flag("--json", &o->json, kJsonHelp);
          },
          [o] { return RunDetect(*o); }};
}

Command EvalDetectCommand() {
  auto o = std::make_shared<EvalDetectOptions>();
  o->jobs = DefaultJobs();
  return {
      "eval detect",
      "The detector on generated piles scanned by the simulated sensors at several distances: success rate, "
      "recall, precision, median errors and time per sensor, kind and distance.",
      [o](Arguments& args) {
        args.Add({.names = "--kinds", .target = &o->kinds, .help = "Pile kinds", .check = {.choices = kAllPileKinds}});
        args.Add({.names = "--piles", .target = &o->piles, .help = "Piles per kind", .check = {.min = 1}});
        args.Add(
            {.names = "--objects", .target = &o->objects, .help = "Objects per pile", .check = {.min = 1, .max = 100}});
        args.Add({.names = "--seed", .target = &o->seed, .help = "Seed of the first pile (the next ones follow)"});
        args.Add({.names = "--sensors",
                  .target = &o->sensors,
                  .help = "Sensors",
                  .check = {.choices = {"kinect", "sr4000", "fotonic", "sick_lms200"}}});
        args.Add({.names = "--distances",
                  .target = &o->distances,
                  .help = "Sensor distances in front of the container's open end, metres"});
        args.Add({.names = "--catalogue", .target = &o->catalogue_path, .help = "Catalogue file (see detect)"});
        args.Add({.names = "--methods",
                  .target = &o->methods,
                  .help = "Detectors on the same scans (see detect --method); fpfh-ndt only on piles whose objects "
                          "all have a catalogue shape",
                  .check = {.choices = {"pilesafe", "fpfh-ndt"}}});
        args.Add({.names = "--max-translation",
                  .target = &o->max_translation,
                  .help = "Success: centre within this many metres",
                  .check = {.positive = true}});
        args.Add({.names = "--max-rotation-deg",
                  .target = &o->max_rotation_deg,
                  .help = "Success: rotation within this many degrees (under the shape's symmetries)",
                  .check = {.positive = true}});
        args.Add({.names = "--jobs", .target = &o->jobs, .help = "Piles in parallel", .check = {.min = 1, .max = 64}});
        args.Add({.names = "--plots",
                  .target = &o->plots,
                  .help = "Folder for gnuplot data and script: success against distance per sensor, kind and method, "
                          "as the thesis' Fig. 3.5 (gnuplot eval_detect.gp there)"});
        DeclareShardOptions(args, &o->shard, &o->merge, "one pile of one kind each", "-o");
        args.Add({.names = "-o,--output", .target = &o->output, .help = "JSON report to write"});
      },
      [o] { return RunEvalDetect(*o); }};
}

}  // namespace pilesafe::cli
