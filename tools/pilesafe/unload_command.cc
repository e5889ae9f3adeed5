#include <chrono>
#include <iostream>

#include "core/io/scene_io.h"
#include "core/learn/icso_decider.h"
#include "core/learn/support_dataset.h"
#include "core/pipeline/pipeline.h"
#include "tools/pilesafe/commands.h"
#include "tools/pilesafe/unload_loop.h"

namespace pilesafe::cli {
namespace {

ScanDecision ToScanDecision(const CandidateRanking& ranking, const std::vector<std::string>& ids) {
  ScanDecision out;
  out.status = std::string(StageStatusName(ranking.status));
  out.reason = ranking.reason;
  out.mode = ranking.mode;
  for (const auto& r : ranking.ranking) {
    ScanDecision::Candidate c{ids[r.object], r.expected_cost, {}};
    for (int w : r.would_move) c.would_move.push_back(ids[w]);
    out.ranking.push_back(std::move(c));
  }
  return out;
}

std::optional<ScanDecision> DecideDirectly(const Scene& detection, std::uint64_t scan_id, const RefineOptions& refine,
                                           const IcsoInputs& icso, const CsoSettings& cso) {
  const auto start = std::chrono::steady_clock::now();
  const std::string scan = "scan " + std::to_string(scan_id);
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

}  // namespace

int RunUnload(const UnloadCommandOptions& options) {
  SimulatedCell cell(ReadSceneFile(options.scene_path), options.cell);
  UnloadOptions loop = options.loop;
  loop.print = !options.json;
  const RefineOptions refine;
  // Incomplete detections (--detect, --miss-rate) are decided by ICSO from the cell's scan.
  std::optional<SupportClassifier> classifier;
  if (options.cell.detect_visible > 0 || options.cell.miss_rate > 0.0 || !options.model.empty()) {
    classifier = LoadClassifierOrDefault(options.model);
  }
  const auto decide = [&](const Scene& detection, std::uint64_t scan) {
    std::vector<Eigen::Vector3f> cloud_W;
    if (cell.last_scan() != nullptr) cloud_W = ScanPointsInWorld(cell.last_scan()->points_S, DefaultSensorPose());
    return DecideDirectly(detection, scan, refine, {classifier ? &*classifier : nullptr, &cloud_W},
                          {options.wall_friction});
  };
  const auto result = RunUnloadLoop(cell, decide, loop);
  if (options.json) std::cout << result.dump(2) << "\n";
  return 0;
}

}  // namespace pilesafe::cli
