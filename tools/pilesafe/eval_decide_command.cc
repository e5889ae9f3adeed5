// pilesafe eval decide: the decision under incomplete detection (thesis §5.5.4).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/learn/icso_decider.h"
#include "core/learn/support_dataset.h"
#include "core/metrics/metrics.h"
#include "core/scene/container.h"
#include "core/sim/detection.h"
#include "core/sim/range_sensor.h"
#include "core/sim/removal_oracle.h"
#include "core/support/support_analyzer.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/learning_data.h"
#include "tools/pilesafe/parallel_jobs.h"

namespace pilesafe::cli {
namespace {

// What one decision maker did over the test piles of one kind.
struct MakerScore {
  int decisions = 0;
  double squared_error = 0.0;              // Σ (cost(chosen) − min cost)², costs over the detected objects
  int optimal = 0;                         // chose a minimum-cost object
  int oracle_moved = 0, oracle_asked = 0;  // Bullet: the chosen object's removal moved something
  BinaryScore pairs;                       // classifiers only: SUPP between the detected objects
  double entropy = 0.0;                    // Σ over pairs of the prediction's entropy (bits)
  double mse() const { return decisions ? squared_error / decisions : 0.0; }
  double average_entropy() const { return pairs.total() ? entropy / pairs.total() : 0.0; }
};

// One test pile's ground truth and everyone's choice.
struct PileOutcome {
  bool ok = false;
  std::vector<int> cost;    // per detected object: detected objects in its cascade
  std::vector<int> chosen;  // per maker
  std::vector<BinaryScore> pairs;
  std::vector<double> entropy;
  std::vector<int> moved;  // per maker: 1 when Bullet moved something, −1 not asked
};

nlohmann::ordered_json ToJson(const PileOutcome& out) {
  nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
  for (const auto& p : out.pairs) pairs.push_back({p.tp, p.fp, p.tn, p.fn});
  return {{"cost", out.cost}, {"chosen", out.chosen}, {"pairs", pairs}, {"entropy", out.entropy}, {"moved", out.moved}};
}

PileOutcome PileOutcomeFromJson(const nlohmann::ordered_json& j) {
  PileOutcome out;
  out.ok = true;
  out.cost = j.at("cost").get<std::vector<int>>();
  out.chosen = j.at("chosen").get<std::vector<int>>();
  for (const auto& p : j.at("pairs")) {
    out.pairs.push_back(
        {.tp = p.at(0).get<long>(), .fp = p.at(1).get<long>(), .tn = p.at(2).get<long>(), .fn = p.at(3).get<long>()});
  }
  out.entropy = j.at("entropy").get<std::vector<double>>();
  out.moved = j.at("moved").get<std::vector<int>>();
  return out;
}

void WritePlots(const std::filesystem::path& dir, const nlohmann::ordered_json& rows) {
  std::filesystem::create_directories(dir);
  std::ofstream data(dir / "eval_decide.dat");
  data << "# kind maker mse average_entropy ber success\n";
  for (const auto& r : rows) {
    if (!r.contains("ber")) continue;
    data << fmt::format("{} {} {} {} {} {}\n", r["kind"].get<std::string>(), r["maker"].get<std::string>(),
                        r["mse"].get<double>(), r["average_entropy"].get<double>(), r["ber"].get<double>(),
                        r["success"].get<double>());
  }
  // Thesis Figs. 5.17–5.19: MSE(cost) against average entropy, BER and success rate.
  std::ofstream script(dir / "eval_decide.gp");
  script << "set terminal pngcairo size 1500,450\nset output 'eval_decide.png'\nset multiplot layout 1,3\n"
            "set ylabel 'MSE of the chosen cost'\nset grid\nset key off\n";
  const char* axes[3][2] = {{"4", "average entropy (bits)"}, {"5", "balanced error rate"}, {"6", "success rate"}};
  for (const auto& [column, label] : axes) {
    script << fmt::format(
        "set xlabel '{}'\nplot 'eval_decide.dat' using {}:3:(stringcolumn(1).' '.stringcolumn(2)) "
        "with labels point pt 7 offset char 0,1\n",
        label, column);
  }
  script << "unset multiplot\n";
}

// One test pile of `kind` from `seed`: the cost of each detected object and every maker's choice.
PileOutcome RunPile(const EvalDecideOptions& options, const std::vector<SupportClassifier>& classifiers,
                    std::mutex& predict_mutex, const std::string& kind, std::uint64_t seed) {
  const int learned = static_cast<int>(classifiers.size());
  const int count = learned + 2;
  const Pose X_WS = DefaultSensorPose();
  const auto [pile, scan] = GenerateScannedPile(kind, options.objects, seed);
  const Scene detection = SelectDetection(SceneFile{.scene = pile}, scan, options.detected, seed).scene;
  Bodies bodies = BuildBodies(pile.objects, pile.name);
  std::vector<double> masses = ObjectMasses(pile.objects, bodies.polyhedra());
  const SupportAnalyzer analyzer(std::move(bodies),
                                 {.contact_tolerance = pile.contact_tolerance, .friction_max = pile.friction_max},
                                 std::move(masses));
  if (const auto bad = analyzer.FindInconsistency()) {
    throw InputError(fmt::format("inconsistent pile at {}: {}", pile.objects[bad->object].id, bad->reason));
  }
  std::vector<int> seen;  // pile indices of the detected movable objects
  for (const auto& o : detection.objects) {
    if (!o.is_static) seen.push_back(*pile.FindObject(o.id));
  }
  const int m = static_cast<int>(seen.size());
  PileOutcome out;
  std::vector<std::vector<bool>> supports(m, std::vector<bool>(m, false));
  for (int a = 0; a < m; ++a) {
    const std::vector<int> moves = analyzer.WouldMove(seen[a]);
    for (int b = 0; b < m; ++b) supports[a][b] = std::binary_search(moves.begin(), moves.end(), seen[b]);
    out.cost.push_back(static_cast<int>(std::count(supports[a].begin(), supports[a].end(), true)));
  }
  // The detection as a decider sees it: detected objects only, the whole scan.
  const std::vector<Eigen::Vector3f> cloud_W = ScanPointsInWorld(scan.points_S, X_WS);
  const double floor_z = FloorHeight(pile);
  Bodies seen_bodies;
  std::vector<std::string> seen_ids;
  for (int s : seen) {
    seen_bodies.Add(analyzer.polyhedra()[s], false);
    seen_ids.push_back(pile.objects[s].id);
  }
  for (int c = 0; c < learned; ++c) {
    IcsoDecision decision;
    {
      std::lock_guard lock(predict_mutex);
      decision = DecideIcso(classifiers[c], seen_bodies, seen_ids, cloud_W, floor_z);
    }
    out.chosen.push_back(decision.ranking.front().object);
    BinaryScore score;
    double entropy = 0.0;
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        if (a != b) {
          score.Add(decision.probabilities(a, b), supports[a][b]);
          entropy += metrics::BinaryEntropy(decision.probabilities(a, b));
        }
    out.pairs.push_back(score);
    out.entropy.push_back(entropy);
  }
  std::mt19937_64 rng(seed);
  out.chosen.push_back(std::uniform_int_distribution<int>(0, m - 1)(rng));
  int highest = 0;
  const auto& seen_polyhedra = seen_bodies.polyhedra();
  for (int a = 1; a < m; ++a) {
    if (seen_polyhedra[a].centroid().z() > seen_polyhedra[highest].centroid().z()) highest = a;
  }
  out.chosen.push_back(highest);
  out.moved.assign(count, -1);
  if (options.oracle) {
    std::vector<int> removals;
    for (int c : out.chosen) removals.push_back(seen[c]);
    std::sort(removals.begin(), removals.end());
    removals.erase(std::unique(removals.begin(), removals.end()), removals.end());
    const auto results = RunRemovalOracle(pile.objects, removals, OracleOptions{});
    std::map<int, bool> moved;
    for (const auto& r : results) moved[r.removed] = !r.moved.empty();
    for (int d = 0; d < count; ++d) out.moved[d] = moved.at(seen[out.chosen[d]]) ? 1 : 0;
  }
  out.ok = true;
  return out;
}

}  // namespace

int RunEvalDecide(const EvalDecideOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json report;
  std::vector<SupportClassifier> classifiers;
  if (!options.merge.empty()) {
    report = MergeShardReports(options.merge, "piles", "eval decide");
    report["shard"] = "0/1";
  } else {
    if (options.models.empty()) throw InputError("eval decide: name at least one model (--models)");
    std::vector<std::string> makers;
    for (const auto& m : options.models) {
      classifiers.push_back(SupportClassifier::Load(m));
      makers.push_back(std::filesystem::path(m).stem().string());
    }
    makers.push_back("random");
    makers.push_back("highest");
    report = {{"protocol",
               {{"makers", makers},
                {"kinds", options.kinds},
                {"piles", options.piles},
                {"objects", options.objects},
                {"detected", options.detected},
                {"seed", options.seed},
                {"oracle", options.oracle}}},
              {"shard", options.shard},
              {"piles", nlohmann::ordered_json::array()}};
  }
  const nlohmann::ordered_json& protocol = report["protocol"];
  const auto makers = protocol.at("makers").get<std::vector<std::string>>();
  const int count = static_cast<int>(makers.size());
  const int learned = count - 2;  // the classifiers, then random and highest
  const Shard shard = ParseShard(options.shard, "eval decide --shard");
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::mutex predict_mutex;  // classifiers are used by one thread at a time
  int unit = 0;              // the units: each test pile of each kind, in this order
  for (const auto& kind : protocol.at("kinds").get<std::vector<std::string>>()) {
    if (options.merge.empty()) {
      std::vector<std::uint64_t> seeds;
      for (int k = 0; k < options.piles; ++k) {
        if (shard.Has(unit++)) seeds.push_back(options.seed + static_cast<std::uint64_t>(k));
      }
      std::vector<PileOutcome> outcomes(seeds.size());
      RunParallel(  // a failed pile is reported on stderr and kept as failed
          static_cast<int>(seeds.size()), options.jobs,
          [&](int k) { return fmt::format("{} test pile seed {}", kind, seeds[k]); },
          [&](int k) { outcomes[k] = RunPile(options, classifiers, predict_mutex, kind, seeds[k]); });
      for (size_t k = 0; k < seeds.size(); ++k) {
        nlohmann::ordered_json u = {{"kind", kind}, {"seed", seeds[k]}};
        if (outcomes[k].ok) {
          u.update(ToJson(outcomes[k]));
        } else {
          u["failed"] = true;
        }
        report["piles"].push_back(std::move(u));
      }
    }
    // In the order of their seeds, so that the sums do not depend on the order of merged shards.
    std::vector<std::pair<std::uint64_t, PileOutcome>> by_seed;
    int skipped = 0;
    for (const auto& u : report["piles"]) {
      if (u.at("kind") != kind) continue;
      if (u.contains("failed")) {
        ++skipped;
      } else {
        by_seed.emplace_back(u.at("seed").get<std::uint64_t>(), PileOutcomeFromJson(u));
      }
    }
    std::sort(by_seed.begin(), by_seed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<PileOutcome> outcomes;
    for (auto& [seed, outcome] : by_seed) outcomes.push_back(std::move(outcome));
    std::vector<MakerScore> scores(count);
    int min_cost_zero = 0, piles = 0;
    for (const auto& out : outcomes) {
      ++piles;
      const int best = *std::min_element(out.cost.begin(), out.cost.end());
      min_cost_zero += best == 0 ? 1 : 0;
      for (int d = 0; d < count; ++d) {
        MakerScore& s = scores[d];
        const int cost = out.cost[out.chosen[d]];
        ++s.decisions;
        s.squared_error += std::pow(cost - best, 2);
        s.optimal += cost == best ? 1 : 0;
        if (out.moved[d] >= 0) {
          ++s.oracle_asked;
          s.oracle_moved += out.moved[d];
        }
        if (d < learned) {
          s.pairs.Add(out.pairs[d]);
          s.entropy += out.entropy[d];
        }
      }
    }
    if (!options.json) {
      fmt::print(
          "{}: {} test piles of {} objects, {} detected each ({} skipped); a safe detected object exists in {}\n", kind,
          piles, protocol.at("objects").get<int>(), protocol.at("detected").get<int>(), skipped, min_cost_zero);
      fmt::print("  {:<28} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>10}\n", "decision maker", "MSE", "optimal", "success",
                 "BER", "TPR", "entropy", "moved(Bu)");
    }
    for (int d = 0; d < count; ++d) {
      const MakerScore& s = scores[d];
      nlohmann::ordered_json row = {{"kind", kind},
                                    {"maker", makers[d]},
                                    {"piles", s.decisions},
                                    {"mse", s.mse()},
                                    {"optimal", s.decisions ? double(s.optimal) / s.decisions : 0.0}};
      if (d < learned) {
        row["success"] = s.pairs.success();
        row["ber"] = s.pairs.ber();
        row["tpr"] = s.pairs.tpr();
        row["fpr"] = s.pairs.fpr();
        row["average_entropy"] = s.average_entropy();
      }
      if (s.oracle_asked) row["oracle_moved_rate"] = double(s.oracle_moved) / s.oracle_asked;
      if (!options.json) {
        const auto field = [&](const char* key) {
          return row.contains(key) ? fmt::format("{:.3f}", row[key].get<double>()) : std::string("-");
        };
        fmt::print("  {:<28} {:>9.4f} {:>8.3f} {:>8} {:>8} {:>8} {:>8} {:>10}\n", makers[d], s.mse(),
                   row["optimal"].get<double>(), field("success"), field("ber"), field("tpr"), field("average_entropy"),
                   field("oracle_moved_rate"));
      }
      rows.push_back(row);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!options.plots.empty()) WritePlots(options.plots, rows);
  if (options.json) {
    report["rows"] = rows;
    report["seconds"] = seconds;
    std::cout << report.dump(2) << "\n";
  } else {
    fmt::print(
        "MSE: mean squared difference between the chosen object's cost and the least cost among the detected "
        "objects (thesis Eq. 5.28); moved(Bu): share of choices whose removal moved something in Bullet; "
        "{:.0f} s\n",
        seconds);
  }
  return 0;
}

Command EvalDecideCommand() {
  auto o = std::make_shared<EvalDecideOptions>();
  o->jobs = DefaultJobs();
  return {
      "eval decide",
      "Thesis 5.5.4: the ICSO decision of each classifier against random and highest-centroid choices on "
      "held-apart test piles: MSE of the chosen cost, classifier success and BER, Bullet's verdict on each "
      "choice.",
      [o](Arguments& args) {
        args.Add({.names = "--models",
                  .target = &o->models,
                  .help = "Model files to compare (required unless --merge)",
                  .check = {.existing_file = true}});
        args.Add({.names = "--kinds", .target = &o->kinds, .help = "Kinds of pile", .check = {.choices = kPileKinds}});
        args.Add({.names = "--piles", .target = &o->piles, .help = "Test piles per kind", .check = {.positive = true}});
        args.Add(
            {.names = "--objects", .target = &o->objects, .help = "Objects per pile", .check = {.min = 2, .max = 100}});
        args.Add({.names = "--detect",
                  .target = &o->detected,
                  .help = "Objects detected per pile (m)",
                  .check = {.min = 2, .max = 10}});
        args.Add({.names = "--seed",
                  .target = &o->seed,
                  .help = "First test pile seed (keep apart from the training seeds)"});
        args.Add({.names = "--jobs", .target = &o->jobs, .help = "Threads", .check = {.min = 1, .max = 64}});
        args.Flag("!--no-oracle", &o->oracle, "Skip the Bullet check of each choice");
        args.Add(
            {.names = "--plots", .target = &o->plots, .help = "Folder for gnuplot data and script (Figs. 5.17-5.19)"});
        DeclareShardOptions(args, &o->shard, &o->merge, "one test pile of one kind each", "--json");
        args.Flag("--json", &o->json, kJsonHelp);
      },
      [o] { return RunEvalDecide(*o); }};
}

}  // namespace pilesafe::cli
