#include "tools/pilesafe/unload_loop.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <random>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/io/scene_io.h"
#include "core/sim/removal_oracle.h"

namespace pilesafe::cli {

namespace {

void SaveScan(const SceneFile& detection, const std::string& folder, std::uint64_t scan) {
  const std::string path = (std::filesystem::path(folder) / fmt::format("scan_{}.json", scan)).string();
  try {
    WriteSceneFile(detection, path);
  } catch (const std::exception& e) {
    fmt::print(stderr, "scan {} not saved: {}\n", scan, e.what());
  }
}

}  // namespace

nlohmann::ordered_json OracleCandidates(const Scene& pile, const ScanDecision& decision) {
  std::vector<int> removals;
  std::vector<const ScanDecision::Candidate*> tried;
  for (const auto& candidate : decision.ranking) {
    const auto index = pile.FindObject(candidate.id);
    if (!index || pile.objects[*index].is_static) continue;  // a detection of no object in the pile
    removals.push_back(*index);
    tried.push_back(&candidate);
  }
  const auto outcomes = RunRemovalOracle(pile.objects, removals, OracleOptions{});
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (size_t k = 0; k < outcomes.size(); ++k) {
    const auto& candidate = *tried[k];
    candidates.push_back({{"id", candidate.id},
                          {"p_safe", candidate.p_safe},
                          {"expected_cost", candidate.expected_cost},
                          {"z", pile.objects[removals[k]].pose.p_WB.z()},
                          {"moved", outcomes[k].moved.size()}});
  }
  return candidates;
}

nlohmann::ordered_json RunUnloadLoop(SimulatedCell& cell, const Decider& decide, const UnloadOptions& options,
                                     const std::function<void(const std::string&, std::uint64_t)>& on_removed) {
  std::mt19937_64 rng(options.seed);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  const int initial = cell.remaining();
  int disturbing_steps = 0, disturbed = 0, unsettled = 0, rescans = 0, missed = 0, missed_in_a_row = 0, fell_out = 0;
  int mujoco_judged = 0, mujoco_disturbing_steps = 0, judges_disagree = 0;  // the second judge, when on
  std::vector<double> latencies;
  std::string stopped;
  std::uint64_t scan = 0;
  if (options.print) fmt::print("unloading {} objects, policy {}\n", initial, options.policy);
  for (int step = 1; cell.remaining() > 0; ++step) {
    if (step > options.max_steps) {
      stopped = fmt::format("stopped after {} steps", options.max_steps);
      break;
    }
    // The baselines do not need pilesafe's ranking to choose; they take what pilesafe said
    // (for the expected cost) whatever its status.
    const bool needs_ranking = options.policy == "pilesafe";
    std::optional<ScanDecision> decision;
    int detected = 0;
    SceneFile detection;
    for (int attempt = 0; attempt <= options.max_rescans; ++attempt) {
      detection = cell.Detect();
      ++scan;
      if (!options.scans_folder.empty()) SaveScan(detection, options.scans_folder, scan);
      detected = static_cast<int>(std::count_if(detection.scene.objects.begin(), detection.scene.objects.end(),
                                                [](const SceneObject& o) { return !o.is_static; }));
      decision = decide(detection.scene, scan);
      if (!needs_ranking) {
        if (!decision) decision = ScanDecision{"NO ANSWER", "", "cso", {}, {}, 0.0};
        break;
      }
      const bool ranked = decision && (decision->status == "OK" || decision->status == "NO_SAFE_OBJECT");
      if (ranked && !decision->ranking.empty()) break;
      if (options.print) {
        fmt::print("  scan {}: {} {}; rescanning\n", scan, decision ? decision->status : "NO ANSWER",
                   ranked     ? "no object detected"
                   : decision ? decision->reason
                              : "");
      }
      ++rescans;
      decision.reset();
    }
    if (!decision) {
      stopped = fmt::format("no ranking after {} scans in a row", options.max_rescans + 1);
      if (!options.stop_scene_path.empty()) {
        // A file that cannot be written must not cost the loop's report.
        try {
          WriteSceneFile(detection, options.stop_scene_path);
          stopped += "; the last detection is in " + options.stop_scene_path;
        } catch (const std::exception& e) {
          stopped += fmt::format("; the last detection was not saved ({})", e.what());
        }
      }
      break;
    }
    latencies.push_back(decision->latency_ms);

    std::string choice;
    if (options.policy == "pilesafe") {
      choice = decision->ranking.front().id;
    } else if (options.policy == "topmost") {
      // Of what the detection says, as a cell would know it.
      const auto topmost = TopmostObject(detection.scene);
      if (!topmost) {
        stopped = "the detection holds no object";
        break;
      }
      choice = *topmost;
    } else {
      std::vector<std::string> movable;
      for (const auto& o : cell.scene().objects) {
        if (!o.is_static) movable.push_back(o.id);
      }
      choice = movable[std::uniform_int_distribution<size_t>(0, movable.size() - 1)(rng)];
    }
    const auto ranked =
        std::find_if(decision->ranking.begin(), decision->ranking.end(), [&](const auto& c) { return c.id == choice; });
    if (!cell.Has(choice)) {
      // A detection with no object where it says: the arm finds nothing to take.
      ++missed;
      if (++missed_in_a_row > options.max_rescans) {
        stopped = fmt::format("{} picks in a row found nothing", missed_in_a_row);
        break;
      }
      steps.push_back({{"step", step},
                       {"scan", scan},
                       {"status", decision->status},
                       {"mode", decision->mode},
                       {"detected", detected},
                       {"missed", choice},
                       {"latency_ms", decision->latency_ms}});
      if (options.print) fmt::print("  step {:3}  scan {:3}  nothing at detection {}: missed\n", step, scan, choice);
      continue;
    }
    missed_in_a_row = 0;
    nlohmann::ordered_json annotation;
    if (options.annotate) annotation = options.annotate(cell.scene(), *decision);
    const CellRemoval removal = cell.Remove(choice);
    if (on_removed) on_removed(choice, scan);
    disturbing_steps += removal.moved.empty() ? 0 : 1;
    if (removal.mujoco_moved) {
      ++mujoco_judged;
      mujoco_disturbing_steps += removal.mujoco_moved->empty() ? 0 : 1;
      judges_disagree += removal.mujoco_moved->empty() != removal.moved.empty() ? 1 : 0;
    }
    disturbed += static_cast<int>(removal.moved.size());
    unsettled += removal.settled ? 0 : 1;
    fell_out += static_cast<int>(removal.fell_out.size());

    nlohmann::ordered_json line = {{"step", step},           {"scan", scan},         {"status", decision->status},
                                   {"mode", decision->mode}, {"detected", detected}, {"removed", choice}};
    line["expected_cost"] = ranked != decision->ranking.end() ? nlohmann::ordered_json(ranked->expected_cost)
                                                              : nlohmann::ordered_json(nullptr);
    line["expected_to_move"] = ranked != decision->ranking.end() ? ranked->would_move : std::vector<std::string>{};
    line["p_safe"] =
        ranked != decision->ranking.end() ? nlohmann::ordered_json(ranked->p_safe) : nlohmann::ordered_json(nullptr);
    line["samples"] = ranked != decision->ranking.end() ? ranked->samples : 0;
    line["unexplained"] = decision->unexplained;
    line["moved"] = removal.moved;
    if (removal.mujoco_moved) line["mujoco_moved"] = *removal.mujoco_moved;
    line["settled"] = removal.settled;
    if (!removal.fell_out.empty()) line["fell_out"] = removal.fell_out;
    line["latency_ms"] = decision->latency_ms;
    if (!annotation.is_null()) line["annotation"] = std::move(annotation);
    steps.push_back(line);
    if (options.print) {
      std::string physics =
          removal.moved.empty() ? "nothing moved" : fmt::format("moved [{}]", fmt::join(removal.moved, ", "));
      if (!removal.fell_out.empty())
        physics += fmt::format(", out of the pile [{}]", fmt::join(removal.fell_out, ", "));
      fmt::print("  step {:3}  scan {:3}  remove {:<6} expected cost {:<4} physics: {}  latency {:.1f} ms\n", step,
                 scan, choice, ranked != decision->ranking.end() ? fmt::format("{:g}", ranked->expected_cost) : "-",
                 physics, decision->latency_ms);
    }
  }
  const int removed = initial - cell.remaining() - fell_out;
  std::sort(latencies.begin(), latencies.end());
  const auto percentile = [&](double p) {
    return latencies.empty() ? 0.0
                             : latencies[std::min(latencies.size() - 1, static_cast<size_t>(p * latencies.size()))];
  };
  nlohmann::ordered_json totals = {
      {"policy", options.policy},
      {"objects", initial},
      {"removed", removed},
      {"fell_out", fell_out},
      {"steps_that_moved_something", disturbing_steps},
      {"objects_disturbed", disturbed},
      {"unsettled_steps", unsettled},
      {"rescans", rescans},
      {"missed_picks", missed},
      {"latency_ms_p50", percentile(0.5)},
      {"latency_ms_p99", percentile(0.99)},
      {"latency_ms_max", latencies.empty() ? 0.0 : latencies.back()},
      {"stopped", stopped.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(stopped)}};
  if (mujoco_judged > 0) {
    // The second judge (MuJoCo): its count, and the removals on whose verdict the two differ.
    totals["steps_that_moved_something_mujoco"] = mujoco_disturbing_steps;
    totals["steps_judges_disagree"] = judges_disagree;
  }
  if (options.print) {
    fmt::print(
        "{}: removed {} of {} objects; {} removals moved something, {} objects disturbed in all; {}{}"
        "{} p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms{}\n",
        options.policy, removed, initial, disturbing_steps, disturbed,
        fell_out > 0 ? fmt::format("{} fell out of the pile; ", fell_out) : std::string(),
        missed > 0 ? fmt::format("{} picks found nothing; ", missed) : std::string(), options.latency_name,
        percentile(0.5), percentile(0.99), latencies.empty() ? 0.0 : latencies.back(),
        stopped.empty() ? std::string() : fmt::format("; {}", stopped));
  }
  return {{"steps", steps}, {"totals", totals}};
}

}  // namespace pilesafe::cli
