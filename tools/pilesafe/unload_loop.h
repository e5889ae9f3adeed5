#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scene/scene.h"
#include "core/sim/simulated_cell.h"

namespace pilesafe::cli {

/// pilesafe's answer for one scan, however it was obtained (direct call or over DDS).
struct ScanDecision {
  std::string status;  ///< "OK", "NO_SAFE_OBJECT", "STALE_INPUT", ...
  std::string reason;
  std::string mode = "cso";  ///< "cso" (complete detection) or "icso"
  struct Candidate {
    std::string id;
    double expected_cost = 0.0;
    std::vector<std::string> would_move;
    double p_safe = 0.0;
    int samples = 1;  ///< pose samples behind p_safe
  };
  std::vector<Candidate> ranking;        ///< best first
  std::vector<std::string> unexplained;  ///< objects pilesafe could not show at rest
  /// From the detection to the decision (`pilesafe cell --detections clouds`: from the cloud's
  /// publication to the candidates' arrival).
  double latency_ms = 0.0;
};

/// Decides one detection; std::nullopt when no answer came (the message says why).
using Decider = std::function<std::optional<ScanDecision>(const Scene& detection, std::uint64_t scan_id)>;

struct UnloadOptions {
  /// pilesafe (best ranked), topmost (the highest centroid of the pile, or of the detection
  /// when it is incomplete), random
  std::string policy = "pilesafe";
  int max_steps = 1000;
  int max_rescans =
      3;  ///< per step, when a scan gets no ranking (policy pilesafe only), and picks in a row that find nothing
  std::uint64_t seed = 1;                         ///< the random policy's choices
  bool print = true;                              ///< one line per step on stdout, and the totals
  std::string latency_name = "decision latency";  ///< what the totals line calls ScanDecision::latency_ms
  /// When the loop stops for want of a ranking, the last detection is written here (a scene
  /// file, to examine with pilesafe support); empty: not written.
  std::string stop_scene_path;
  /// When set, every scan's detection is written to this folder as scan_N.json (N the scan id),
  /// with the pile's true objects: each scan's input, to replay with pilesafe refine, decide
  /// and oracle. A file that cannot be written is said on stderr; the loop goes on.
  std::string scans_folder;
  /// When set, called with the pile as it stands (true poses) and each decision before the
  /// removal; what it returns is the step's "annotation" (an evaluation's extra judgement).
  std::function<nlohmann::ordered_json(const Scene& pile, const ScanDecision& decision)> annotate;
};

/// What Bullet moves when each of the decision's candidates alone is removed from the pile as
/// it stands (true poses), in ranking order: id, p_safe, expected cost, true centroid height z
/// and the number of objects moved. The ranking's regret against physics
/// (tools/ranking_regret.py); slow: one removal oracle per candidate.
nlohmann::ordered_json OracleCandidates(const Scene& pile, const ScanDecision& decision);

/// Unloads the cell's pile until it is empty: scan, decide, remove the policy's choice in
/// physics, report, repeat. `on_removed(id, scan_id)` runs after each removal (the DDS loop
/// publishes its cell event there). Returns the steps and totals as JSON.
nlohmann::ordered_json RunUnloadLoop(SimulatedCell& cell, const Decider& decide, const UnloadOptions& options,
                                     const std::function<void(const std::string&, std::uint64_t)>& on_removed = {});

}  // namespace pilesafe::cli
