#include "core/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <set>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/decide/icso_decision.h"
#include "core/learn/icso_decider.h"
#include "core/learn/support_dataset.h"
#include "core/support/support_analyzer.h"

namespace pilesafe {

std::string_view StageStatusName(StageStatus status) {
  switch (status) {
    case StageStatus::kOk: return "OK";
    case StageStatus::kNoSafeObject: return "NO_SAFE_OBJECT";
    case StageStatus::kStale: return "STALE_INPUT";
    case StageStatus::kInconsistent: return "INCONSISTENT_INPUT";
    case StageStatus::kInvalid: return "INVALID_INPUT";
    case StageStatus::kInternal: return "INTERNAL_ERROR";
  }
  return "UNKNOWN";
}

namespace {

// The scene's polyhedra when it keeps the scene rules; otherwise kInvalid and the reason.
std::optional<std::vector<ConvexPolyhedron>> ValidPolyhedra(const Scene& scene, std::string_view source,
                                                            StageStatus* status, std::string* reason) {
  try {
    ValidateScene(scene, source);
    return BuildPolyhedra(scene.objects, source);
  } catch (const InputError& e) {
    *status = StageStatus::kInvalid;
    *reason = e.what();
    return std::nullopt;
  }
}

}  // namespace

RefineStageResult RunRefineStage(const Scene& detected, const RefineOptions& options, std::string_view source) {
  RefineStageResult out;
  out.scene = detected;
  const auto polyhedra = ValidPolyhedra(detected, source, &out.status, &out.reason);
  if (!polyhedra) return out;
  std::vector<bool> is_static;
  for (const auto& object : detected.objects) is_static.push_back(object.is_static);
  out.result = Refine(*polyhedra, is_static, options);
  for (size_t i = 0; i < out.scene.objects.size(); ++i) {
    out.scene.objects[i].pose.p_WB += out.result.translations_W[i];
  }
  return out;
}

SupportGraph RunSupportStage(const Scene& scene, std::string_view source, const IcsoInputs& icso,
                             const CsoSettings& cso) {
  const auto start = std::chrono::steady_clock::now();
  SupportGraph graph;
  auto polyhedra = ValidPolyhedra(scene, source, &graph.status, &graph.reason);
  if (!polyhedra) return graph;
  graph.objects = scene.objects;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    graph.ids.push_back(scene.objects[i].id);
    graph.is_static.push_back(scene.objects[i].is_static);
    graph.centroids_W.push_back((*polyhedra)[i].centroid());
  }
  if (!scene.complete) {
    graph.mode = "icso";
    if (icso.classifier == nullptr || icso.cloud_W == nullptr || icso.cloud_W->empty()) {
      graph.status = StageStatus::kInvalid;
      graph.reason =
          fmt::format("{}: the detection is incomplete and the incomplete-set analysis (ICSO) needs {}", source,
                      icso.classifier == nullptr ? "a support classifier (model), none is configured"
                                                 : "the scan's point cloud, none has arrived");
      return graph;
    }
    const MovableSupport support =
        PredictMovableSupport(*icso.classifier, *polyhedra, graph.is_static, *icso.cloud_W, FloorHeight(scene));
    const auto& movable = support.objects;
    for (size_t i = 0; i < movable.size(); ++i)
      for (size_t j = 0; j < movable.size(); ++j)
        if (i != j) graph.supp.push_back({movable[i], movable[j], support.probabilities(i, j), false});
    graph.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return graph;
  }
  std::vector<double> masses = ObjectMasses(scene.objects, *polyhedra);
  SupportOptions options{scene.contact_tolerance, scene.friction_max};
  options.wall_friction = cso.wall_friction;
  SupportAnalyzer analyzer(std::move(*polyhedra), graph.is_static, options, std::move(masses));
  graph.contacts = analyzer.contacts();
  if (const auto problem = analyzer.FindInconsistency()) {
    graph.status = StageStatus::kInconsistent;
    const std::string other = problem->other >= 0 ? fmt::format(" (\"{}\")", graph.ids[problem->other]) : std::string();
    graph.reason = fmt::format("{}: object \"{}\" {}{}", source, graph.ids[problem->object], problem->reason, other);
    return graph;
  }
  graph.act = analyzer.Act();
  const auto direct_pairs = analyzer.DirectSupport();
  const std::set<std::pair<int, int>> direct(direct_pairs.begin(), direct_pairs.end());
  const auto would_move = analyzer.WouldMoveAll();
  for (int z = 0; z < static_cast<int>(would_move.size()); ++z) {
    for (int x : would_move[z]) graph.supp.push_back({z, x, 1.0, direct.contains({z, x})});
  }
  graph.two_arm = FindTwoArmPairs(analyzer, would_move);
  graph.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return graph;
}

namespace {

// The ICSO ranking of a graph whose relations carry the classifier's probabilities.
std::vector<RankedObject> RankIcso(const SupportGraph& graph, const std::vector<double>& heights,
                                   const Deadline& deadline) {
  std::vector<int> movable, index(graph.ids.size(), -1);
  for (size_t i = 0; i < graph.ids.size(); ++i) {
    if (graph.is_static[i]) continue;
    index[i] = static_cast<int>(movable.size());
    movable.push_back(static_cast<int>(i));
  }
  if (movable.empty()) return {};
  const int m = static_cast<int>(movable.size());
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(m, m);  // a pair without a relation: probability 0
  for (const auto& r : graph.supp) {
    if (index[r.a] >= 0 && index[r.b] >= 0) p(index[r.a], index[r.b]) = r.probability;
  }
  return RankByWorlds(SummariseWorlds(p, 100000, 1, deadline), movable, heights, graph.ids);
}

// The CSO ranking: would_move(a) = every b of a relation (a, b).
std::vector<RankedObject> RankCso(const SupportGraph& graph, const std::vector<double>& heights) {
  std::vector<std::vector<int>> would_move(graph.ids.size());
  for (const auto& relation : graph.supp) would_move[relation.a].push_back(relation.b);
  for (auto& w : would_move) {
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
  }
  return RankByWouldMove(would_move, heights, graph.is_static, graph.ids);
}

// Throws InputError when the graph's parts do not agree with each other.
void CheckGraph(const SupportGraph& graph) {
  const size_t n = graph.ids.size();
  if (graph.is_static.size() != n || graph.centroids_W.size() != n) {
    throw InputError(fmt::format("support graph: {} ids but {} static flags and {} centroids", n,
                                 graph.is_static.size(), graph.centroids_W.size()));
  }
  if (!graph.objects.empty() && graph.objects.size() != n) {
    throw InputError(fmt::format("support graph: {} ids but {} objects", n, graph.objects.size()));
  }
  const auto names = [n](int a, int b) {
    return a >= 0 && b >= 0 && static_cast<size_t>(a) < n && static_cast<size_t>(b) < n && a != b;
  };
  for (const auto& relation : graph.supp) {
    if (!names(relation.a, relation.b)) {
      throw InputError(
          fmt::format("support graph: relation ({}, {}) does not name two objects of {}", relation.a, relation.b, n));
    }
    if (!(relation.probability >= 0.0 && relation.probability <= 1.0)) {
      throw InputError(fmt::format("support graph: relation (\"{}\", \"{}\") has probability {}, not within [0, 1]",
                                   graph.ids[relation.a], graph.ids[relation.b], relation.probability));
    }
  }
  for (const auto& pair : graph.two_arm) {
    if (!names(pair.remove, pair.hold)) {
      throw InputError(fmt::format("support graph: two-arm pair ({}, {}) does not name two objects of {}", pair.remove,
                                   pair.hold, n));
    }
  }
  for (int u : graph.unexplained) {
    if (u < 0 || static_cast<size_t>(u) >= n) {
      throw InputError(fmt::format("support graph: unexplained object {} is not one of {}", u, n));
    }
  }
}

}  // namespace

CandidateRanking RunDecisionStage(const SupportGraph& graph, const DecisionSettings& settings) {
  if (!(settings.p_safe_min >= 0.0 && settings.p_safe_min <= 1.0)) {
    throw InputError(fmt::format("decision: p_safe_min {} is not within [0, 1]", settings.p_safe_min));
  }
  Deadline deadline;
  if (settings.time_budget.count() > 0.0) {
    deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(settings.time_budget);
  }
  CandidateRanking out;
  out.mode = graph.mode;
  if (graph.status != StageStatus::kOk) {
    out.status = graph.status;
    out.reason = graph.reason;
    return out;
  }
  CheckGraph(graph);
  std::vector<double> heights;
  for (const auto& c : graph.centroids_W) heights.push_back(c.z());
  out.ranking = graph.mode == "icso" ? RankIcso(graph, heights, deadline) : RankCso(graph, heights);
  out.unexplained = graph.unexplained;
  for (auto& ranked : out.ranking) {  // held by something unseen: never safe
    if (std::find(out.unexplained.begin(), out.unexplained.end(), ranked.object) != out.unexplained.end()) {
      ranked.p_safe = 0.0;
    }
  }
  if (out.ranking.empty()) {
    out.status = StageStatus::kNoSafeObject;
    out.reason = "no movable object in the scene";
    return out;
  }
  const auto safe = [&](const RankedObject& r) { return r.p_safe >= settings.p_safe_min; };
  if (std::none_of(out.ranking.begin(), out.ranking.end(), safe)) {
    const RankedObject& best = out.ranking.front();
    out.status = StageStatus::kNoSafeObject;
    out.reason = fmt::format(
        "no candidate is safe (p_safe at least {:.2f}); the best: \"{}\" with p_safe {:.2f}, expected to move {:.2f} "
        "objects",
        settings.p_safe_min, graph.ids[best.object], best.p_safe, best.expected_cost);
    out.two_arm = graph.two_arm;
  }
  return out;
}

ScanGate::Result ScanGate::Admit(std::uint64_t scan_id, Clock::time_point stamp, Clock::time_point now) {
  const std::chrono::duration<double> age = now - stamp;
  if (age > max_age_) {
    return {Verdict::kTooOld, fmt::format("scan {} is {:.3f} s old, more than the allowed {:.3f} s", scan_id,
                                          age.count(), max_age_.count())};
  }
  if (-age > max_future_) {
    return {Verdict::kFromTheFuture, fmt::format("scan {} is stamped {:.3f} s ahead of this clock, more than the "
                                                 "allowed {:.3f} s",
                                                 scan_id, -age.count(), max_future_.count())};
  }
  if (newest_ && std::pair(stamp, scan_id) <= *newest_) {
    return {Verdict::kSuperseded,
            fmt::format("scan {} is superseded: the later scan {} was already decided", scan_id, newest_->second)};
  }
  newest_ = std::pair(stamp, scan_id);
  return {};
}

}  // namespace pilesafe
