// pilesafe eval noise: the closed loop to the end on generated piles under detection noise,
// pilesafe against the topmost and random policies (docs/evaluation/noise.md).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"
#include "core/metrics/metrics.h"
#include "core/sim/pile_generator.h"
#include "core/sim/removal_oracle.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/parallel_jobs.h"

namespace pilesafe::cli {
namespace {

struct EvalNoiseOptions {
  std::vector<int> sizes = {20};
  std::vector<std::string> kinds = kPileKinds;
  std::vector<double> noise_t = {0.0, 0.005, 0.01, 0.02};  ///< metres; paired with noise_r_deg
  std::vector<double> noise_r_deg = {0.0, 0.5, 1.0, 2.0};
  int piles = 10;
  std::uint64_t seed = 1;
  std::vector<std::string> policies = {"pilesafe", "topmost", "random"};
  int samples_min = 16;
  bool steps = false;         ///< keep every removal of every run in the report
  bool oracle = false;        ///< Bullet tries every candidate at every scan
  bool second_judge = false;  ///< MuJoCo judges every removal beside Bullet
  std::string shard = "0/1";
  std::vector<std::string> merge;  ///< shard reports to merge instead of running
  std::string output;
  std::string plots;  ///< folder for the gnuplot data and script
};

// One pile unloaded by one policy: the loop's totals and what the steps say.
nlohmann::ordered_json RunOne(const Scene& pile, const std::string& policy, double noise_t, double noise_r_deg,
                              std::uint64_t seed, int samples_min, bool keep_steps, bool oracle, bool second_judge) {
  CellOptions cell;
  cell.second_judge = second_judge;
  cell.noise_t = noise_t;
  cell.noise_r_deg = noise_r_deg;
  cell.seed = seed;
  SimulatedCell simulated(pile, cell);
  UnloadOptions loop;
  loop.policy = policy;
  loop.seed = seed;
  loop.print = false;
  const CsoSettings cso{.samples_min = samples_min};
  const Decider decide = [&](const Scene& detection, std::uint64_t scan) -> std::optional<ScanDecision> {
    if (policy != "pilesafe") return std::nullopt;  // the baselines choose without pilesafe
    return DecideDirectly(detection, scan, {}, {}, cso);
  };
  if (policy == "pilesafe") {
    loop.annotate = [oracle, first = true](const Scene& pile, const ScanDecision& decision) mutable {
      nlohmann::ordered_json annotation = nlohmann::ordered_json::object();
      if (first) {
        // The pile as generated, at rest by construction: the objects Bullet still moves with
        // nothing removed (marginal rest), and which of them pilesafe calls resting.
        first = false;
        std::vector<std::string> moves, called_resting;
        // Held in a variable: the loop over a member of a temporary would read freed memory.
        const auto at_rest = RunRemovalOracle(pile.objects, {-1}, OracleOptions{});
        for (int i : at_rest.front().moved) {
          moves.push_back(pile.objects[i].id);
          const auto& u = decision.unexplained;
          if (std::find(u.begin(), u.end(), moves.back()) == u.end()) called_resting.push_back(moves.back());
        }
        annotation["at_rest"] = {{"bullet_moves", moves}, {"called_resting", called_resting}};
      }
      // What each candidate's removal would really move, on the very pile the loop then takes
      // its choice from.
      if (oracle) annotation["candidates"] = OracleCandidates(pile, decision);
      return annotation;
    };
  }
  const auto result = RunUnloadLoop(simulated, decide, loop);
  nlohmann::ordered_json out = result["totals"];
  int safe_but_moved = 0, called_safe = 0, unexplained = 0, bullet_moves = 0, called_resting = 0;
  int safe_but_moved_mujoco = 0, called_safe_judges_agree = 0, safe_but_moved_both = 0;  // the second judge
  std::vector<int> samples;
  for (const auto& step : result["steps"]) {
    unexplained += static_cast<int>(step["unexplained"].size());
    if (step.contains("annotation") && step["annotation"].contains("at_rest")) {
      bullet_moves += static_cast<int>(step["annotation"]["at_rest"]["bullet_moves"].size());
      called_resting += static_cast<int>(step["annotation"]["at_rest"]["called_resting"].size());
    }
    const bool safe = step["p_safe"].is_number() && step["p_safe"].get<double>() >= DecisionSettings::kDefaultPSafeMin;
    called_safe += safe ? 1 : 0;
    if (safe && !step["moved"].empty()) ++safe_but_moved;
    if (safe && step.contains("mujoco_moved")) {
      const bool bullet = !step["moved"].empty(), mujoco = !step["mujoco_moved"].empty();
      safe_but_moved_mujoco += mujoco ? 1 : 0;
      called_safe_judges_agree += bullet == mujoco ? 1 : 0;
      safe_but_moved_both += bullet && mujoco ? 1 : 0;
    }
    if (step["samples"].get<int>() > 0) samples.push_back(step["samples"].get<int>());
  }
  out["removals_called_safe"] = called_safe;
  out["called_safe_that_moved"] = safe_but_moved;
  out["unexplained_objects"] = unexplained;  // summed over the scans
  if (second_judge) {
    // MuJoCo's verdicts on the removals called safe, and those on which the two judges agree.
    out["called_safe_that_moved_mujoco"] = safe_but_moved_mujoco;
    out["called_safe_judges_agree"] = called_safe_judges_agree;
    out["called_safe_that_moved_both"] = safe_but_moved_both;
  }
  out["first_scan_bullet_moves"] = bullet_moves;
  out["first_scan_moved_called_resting"] = called_resting;
  out["latencies_ms"] = nlohmann::ordered_json::array();
  for (const auto& step : result["steps"]) out["latencies_ms"].push_back(step["latency_ms"]);
  out["samples_min_reached"] = samples.empty() ? 0 : *std::min_element(samples.begin(), samples.end());
  if (keep_steps) out["steps"] = result["steps"];
  return out;
}

// Per (objects, kind, σ, policy): the counts over its piles.
nlohmann::ordered_json Summarise(const nlohmann::ordered_json& runs) {
  std::map<std::string, std::vector<nlohmann::ordered_json>> cells;
  for (const auto& run : runs) {
    cells[fmt::format("{}|{}|{}|{}|{}", run["objects"].get<int>(), run["kind"].get<std::string>(),
                      run["noise_t"].get<double>(), run["noise_r_deg"].get<double>(), run["policy"].get<std::string>())]
        .push_back(run);
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& [key, members] : cells) {
    const auto& first = members.front();
    int complete = 0, disturbing = 0, disturbed = 0, safe_moved = 0, called_safe = 0, rescans = 0, k_min = 0;
    int unexplained = 0, bullet_moves = 0, called_resting = 0;
    std::vector<double> latencies;
    for (const auto& run : members) {
      const auto& t = run["totals"];
      // An object that fell out of the cell has left the pile as surely as one taken.
      const int gone = t["removed"].get<int>() + t.value("fell_out", 0);
      complete += t["stopped"].is_null() && gone == t["objects"].get<int>() ? 1 : 0;
      disturbing += t["steps_that_moved_something"].get<int>();
      disturbed += t["objects_disturbed"].get<int>();
      safe_moved += t["called_safe_that_moved"].get<int>();
      called_safe += t["removals_called_safe"].get<int>();
      rescans += t["rescans"].get<int>();
      unexplained += t["unexplained_objects"].get<int>();
      bullet_moves += t["first_scan_bullet_moves"].get<int>();
      called_resting += t["first_scan_moved_called_resting"].get<int>();
      const int k = t["samples_min_reached"].get<int>();
      if (k > 0) k_min = k_min == 0 ? k : std::min(k_min, k);
      for (const auto& l : t["latencies_ms"]) latencies.push_back(l.get<double>());
    }
    nlohmann::ordered_json row = {{"objects", first["objects"]},
                                  {"kind", first["kind"]},
                                  {"noise_t", first["noise_t"]},
                                  {"noise_r_deg", first["noise_r_deg"]},
                                  {"policy", first["policy"]},
                                  {"piles", members.size()},
                                  {"unloaded_to_the_end", complete},
                                  {"removals_that_moved_something", disturbing},
                                  {"objects_disturbed", disturbed},
                                  {"removals_called_safe", called_safe},
                                  {"called_safe_that_moved", safe_moved},
                                  {"refused_scans", rescans},
                                  {"unexplained_objects", unexplained},
                                  {"first_scan_bullet_moves", bullet_moves},
                                  {"first_scan_moved_called_resting", called_resting},
                                  {"decision_ms_p50", metrics::Percentile(latencies, 0.5)},
                                  {"decision_ms_p99", metrics::Percentile(latencies, 0.99)},
                                  {"fewest_samples", k_min}};
    // The second judge's counts, where every run of the cell had it.
    const std::pair<const char*, const char*> judged[] = {
        {"steps_that_moved_something_mujoco", "removals_that_moved_something_mujoco"},
        {"steps_judges_disagree", "removals_judges_disagree"},
        {"called_safe_that_moved_mujoco", "called_safe_that_moved_mujoco"},
        {"called_safe_judges_agree", "called_safe_judges_agree"},
        {"called_safe_that_moved_both", "called_safe_that_moved_both"}};
    if (std::all_of(members.begin(), members.end(),
                    [](const auto& run) { return run["totals"].contains("steps_judges_disagree"); })) {
      for (const auto& [total, column] : judged) {
        int sum = 0;
        for (const auto& run : members) sum += run["totals"][total].get<int>();
        row[column] = sum;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// Disturbing removals against σ_t, one line per policy, one panel per pile size: the kinds'
// rows summed (gnuplot's `index` k: policy k of `policies`).
void WritePlots(const std::filesystem::path& dir, const nlohmann::ordered_json& rows,
                const std::vector<std::string>& policies) {
  std::filesystem::create_directories(dir);
  std::map<std::tuple<int, std::string, double>, std::pair<int, int>> sums;  // (N, policy, σ_t): (moved, piles)
  std::set<int> sizes;
  for (const auto& row : rows) {
    auto& sum = sums[{row["objects"].get<int>(), row["policy"].get<std::string>(), row["noise_t"].get<double>()}];
    sum.first += row["removals_that_moved_something"].get<int>();
    sum.second += row["piles"].get<int>();
    sizes.insert(row["objects"].get<int>());
  }
  {
    std::ofstream data(dir / "eval_noise.dat");
    data << "# objects sigma_t_cm removals_that_moved_something piles; one block per policy: "
         << fmt::format("{}\n", fmt::join(policies, ", "));
    for (const auto& policy : policies) {
      for (const auto& [key, sum] : sums) {
        const auto& [n, p, sigma] = key;
        if (p == policy) data << fmt::format("{} {} {} {}\n", n, 100.0 * sigma, sum.first, sum.second);
      }
      data << "\n\n";
    }
  }
  std::string panels = fmt::format(
      "set multiplot layout 1,{}\nset grid\nset key top left\nset yrange [0:*]\nset offsets 0.1, 0.1, 1, 0\n",
      sizes.size());
  for (int n : sizes) {
    panels += fmt::format(
        "set title 'N = {0}, all kinds'\nset xlabel 'detection noise σ (cm; σ_r in degrees the same)'\n"
        "set ylabel 'removals that moved something'\nplot ",
        n);
    for (size_t k = 0; k < policies.size(); ++k) {
      panels += fmt::format("{}'eval_noise.dat' index {} using ($1 == {} ? $2 : NaN):3 with linespoints title '{}'",
                            k == 0 ? "" : ", ", k, n, policies[k]);
    }
    panels += "\n";
  }
  panels += "unset multiplot\n";
  std::ofstream script(dir / "eval_noise.gp");
  script << "# gnuplot eval_noise.gp → eval_noise.png and eval_noise.svg\n"
         << fmt::format("set terminal pngcairo size {},450\nset output 'eval_noise.png'\n", 600 * sizes.size())
         << panels << fmt::format("set terminal svg size {},450\nset output 'eval_noise.svg'\n", 600 * sizes.size())
         << panels;
}

nlohmann::ordered_json Report(const nlohmann::ordered_json& runs) {
  return {{"rows", Summarise(runs)}, {"runs", runs}};
}

// `report` to `path`, written whole to a temporary file and renamed over it.
void WriteReport(const std::string& path, const nlohmann::ordered_json& report) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << report.dump(2) << "\n";
    if (!out) throw InputError(fmt::format("eval noise: cannot write {}", partial));
  }
  std::filesystem::rename(partial, path);
}

int RunEvalNoise(const EvalNoiseOptions& o) {
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  if (!o.merge.empty()) {
    for (const auto& file : o.merge) {
      std::ifstream in(file);
      if (!in) throw InputError(fmt::format("eval noise --merge: cannot read {}", file));
      const auto report = nlohmann::ordered_json::parse(in);  // kept: the loop reads into it
      for (const auto& run : report.at("runs")) runs.push_back(run);
    }
  } else {
    if (o.noise_t.size() != o.noise_r_deg.size()) {
      throw InputError(fmt::format("eval noise: {} --noise-t values but {} --noise-r-deg values: they are pairs",
                                   o.noise_t.size(), o.noise_r_deg.size()));
    }
    const Shard shard = ParseShard(o.shard, "eval noise --shard");
    int unit = 0;
    for (int n : o.sizes) {
      for (const auto& kind : o.kinds) {
        for (int p = 0; p < o.piles; ++p) {
          const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(p);
          std::optional<Scene> pile;
          for (size_t s = 0; s < o.noise_t.size(); ++s) {
            if (!shard.Has(unit++)) continue;
            if (!pile) pile = GeneratePile({.kind = kind, .objects = n, .seed = seed}).scene;
            for (const auto& policy : o.policies) {
              fmt::print(stderr, "eval noise: {} {} seed {} σ {} m / {}°: {}\n", n, kind, seed, o.noise_t[s],
                         o.noise_r_deg[s], policy);
              runs.push_back({{"objects", n},
                              {"kind", kind},
                              {"seed", seed},
                              {"noise_t", o.noise_t[s]},
                              {"noise_r_deg", o.noise_r_deg[s]},
                              {"policy", policy},
                              {"totals", RunOne(*pile, policy, o.noise_t[s], o.noise_r_deg[s], seed, o.samples_min,
                                                o.steps || o.oracle, o.oracle, o.second_judge)}});
              // Every finished run is kept on disk: a long protocol stopped half-way leaves a
              // report of what it did, to merge with the runs still to do.
              if (!o.output.empty()) WriteReport(o.output, Report(runs));
            }
          }
        }
      }
    }
  }
  const nlohmann::ordered_json report = Report(runs);
  if (o.output.empty()) {
    std::cout << report.dump(2) << "\n";
  } else {
    WriteReport(o.output, report);
  }
  if (!o.plots.empty()) {
    std::vector<std::string> policies;
    for (const auto& row : report["rows"]) {
      const auto policy = row["policy"].get<std::string>();
      if (std::find(policies.begin(), policies.end(), policy) == policies.end()) policies.push_back(policy);
    }
    WritePlots(o.plots, report["rows"], policies);
  }
  for (const auto& row : report["rows"]) {
    fmt::print(
        stderr,
        "{:>3} {:<8} σ {:>5} m/{:>3}° {:<8} unloaded {}/{}  moved-something {:>3}  disturbed {:>3}  "
        "safe-but-moved {:>2}/{:<3} refused {:>2}  unexplained {:>2}  at-rest-missed {}/{}  p50 {:.0f} ms  "
        "p99 {:.0f} ms  K≥{}\n",
        row["objects"].get<int>(), row["kind"].get<std::string>(), row["noise_t"].get<double>(),
        row["noise_r_deg"].get<double>(), row["policy"].get<std::string>(), row["unloaded_to_the_end"].get<int>(),
        row["piles"].get<int>(), row["removals_that_moved_something"].get<int>(), row["objects_disturbed"].get<int>(),
        row["called_safe_that_moved"].get<int>(), row["removals_called_safe"].get<int>(),
        row["refused_scans"].get<int>(), row["unexplained_objects"].get<int>(),
        row["first_scan_moved_called_resting"].get<int>(), row["first_scan_bullet_moves"].get<int>(),
        row["decision_ms_p50"].get<double>(), row["decision_ms_p99"].get<double>(), row["fewest_samples"].get<int>());
    if (row.contains("removals_judges_disagree")) {
      fmt::print(stderr,
                 "      MuJoCo: moved-something {:>3}  judges disagree {:>3}  safe-but-moved {:>2}/{:<3} (both "
                 "judges {:>2}; they agree on {} of the safe)\n",
                 row["removals_that_moved_something_mujoco"].get<int>(), row["removals_judges_disagree"].get<int>(),
                 row["called_safe_that_moved_mujoco"].get<int>(), row["removals_called_safe"].get<int>(),
                 row["called_safe_that_moved_both"].get<int>(), row["called_safe_judges_agree"].get<int>());
    }
  }
  return 0;
}

}  // namespace

Command EvalNoiseCommand() {
  auto o = std::make_shared<EvalNoiseOptions>();
  return {
      "eval noise",
      "The closed loop to the end on generated piles under detection noise: pilesafe against topmost and random, "
      "judged by Bullet.",
      [o](Arguments& args) {
        args.Add(
            {.names = "--sizes", .target = &o->sizes, .help = "Objects per pile", .check = {.min = 1, .max = 100}});
        args.Add({.names = "--kinds", .target = &o->kinds, .help = "Pile kinds", .check = {.choices = kPileKinds}});
        args.Add({.names = "--noise-t",
                  .target = &o->noise_t,
                  .help = "σ of each position component, metres (paired with --noise-r-deg)"});
        args.Add(
            {.names = "--noise-r-deg", .target = &o->noise_r_deg, .help = "σ of each roll-pitch-yaw angle, degrees"});
        args.Add({.names = "--piles",
                  .target = &o->piles,
                  .help = "Piles per kind and size (seeds SEED, SEED+1, ...)",
                  .check = {.min = 1, .max = 10000}});
        args.Add({.names = "--seed", .target = &o->seed, .help = "First pile seed; also the detections' noise seed"});
        args.Add({.names = "--policies",
                  .target = &o->policies,
                  .help = "Policies to run",
                  .check = {.choices = {"pilesafe", "topmost", "random"}}});
        args.Add({.names = "--samples-min",
                  .target = &o->samples_min,
                  .help = "Pose samples per scan (CsoSettings)",
                  .check = {.min = 0, .max = 100000}});
        args.Flag("--steps", &o->steps, "Keep every removal of every run in the report");
        args.Flag("--oracle", &o->oracle,
                  "At every scan, let Bullet remove each candidate in turn from the true pile and keep what each "
                  "moved in the step's annotation (slow; implies --steps)");
        args.Flag("--second-judge", &o->second_judge,
                  "Let MuJoCo judge every removal too, from the same state (the pile goes on as Bullet leaves it): "
                  "its counts, the removals on which the judges disagree, and the removals called safe that moved "
                  "by each judge and by both");
        args.Add({.names = "--shard",
                  .target = &o->shard,
                  .help = "Run only the work units I, I+N, ... of I/N (merge the reports with --merge)"});
        args.Add({.names = "--merge", .target = &o->merge, .help = "Merge these shard reports instead of running"});
        args.Add({.names = "--plots",
                  .target = &o->plots,
                  .help = "Folder for gnuplot data and script: removals that moved something against σ, per policy "
                          "(gnuplot eval_noise.gp there)"});
        args.Add(
            {.names = "-o,--output", .target = &o->output, .help = "Write the JSON report here (default: stdout)"});
      },
      [o] { return RunEvalNoise(*o); }};
}

}  // namespace pilesafe::cli
