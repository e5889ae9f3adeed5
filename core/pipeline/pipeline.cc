#include "core/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/common/parallel_for.h"
#include "core/decide/icso_decision.h"
#include "core/learn/icso_decider.h"
#include "core/scene/container.h"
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

std::string_view AnalysisModeName(AnalysisMode mode) { return mode == AnalysisMode::kIcso ? "icso" : "cso"; }

std::optional<AnalysisMode> ParseAnalysisMode(std::string_view name) {
  if (name == "cso") return AnalysisMode::kCso;
  if (name == "icso") return AnalysisMode::kIcso;
  return std::nullopt;
}

namespace {

// The scene's bodies when it keeps the scene rules; otherwise kInvalid and the reason.
std::optional<Bodies> ValidBodies(const Scene& scene, std::string_view source, StageStatus* status,
                                  std::string* reason) {
  try {
    ValidateScene(scene, source);
    return BuildBodies(scene.objects, source);
  } catch (const InputError& e) {
    *status = StageStatus::kInvalid;
    *reason = e.what();
    return std::nullopt;
  }
}

// Whether a movable object of the scene has a covariance (a valid, PSD one is zero off its
// diagonal where its diagonal is zero).
bool AnyUncertainPose(const Scene& scene) {
  return std::any_of(scene.objects.begin(), scene.objects.end(),
                     [](const SceneObject& o) { return !o.is_static && !BoundOf(o.pose_covariance, 1.0).exact(); });
}

}  // namespace

RefineStageResult RunRefineStage(const Scene& detected, const RefineStageOptions& options, std::string_view source) {
  RefineStageResult out;
  out.scene = detected;
  const auto bodies = ValidBodies(detected, source, &out.status, &out.reason);
  if (!bodies) return out;
  std::vector<Pose> anchors;
  for (const auto& object : detected.objects) anchors.push_back(object.pose);
  // A detection without any covariance is exact: the settle would hold every object, so the
  // thesis' search alone resolves its penetrations.
  const bool uncertain = AnyUncertainPose(detected);
  if (options.settle && uncertain) {
    const auto start = std::chrono::steady_clock::now();
    const SettleResult settle = SettleWithinBounds(detected.objects, anchors, *options.settle);
    for (size_t i = 0; i < out.scene.objects.size(); ++i) out.scene.objects[i].pose = settle.poses[i];
    // Bullet leaves its contacts a little inside each other, more under load; where that is
    // beyond ε, the exact search finishes the job from the settled poses (millimetres).
    out.result = Refine(BuildBodies(out.scene.objects, source), options.search);
    out.result.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    for (size_t i = 0; i < out.scene.objects.size(); ++i) {
      out.scene.objects[i].pose.p_WB += out.result.translations_W[i];
      out.result.translations_W[i] = out.scene.objects[i].pose.p_WB - anchors[i].p_WB;
    }
    out.settled = settle.settled;
    out.method = "settle";
    for (int i : settle.held_at_bound) out.left_bound.push_back(detected.objects[i].id);
  } else {
    out.result = Refine(*bodies, options.search);
    out.method = "translations";
    for (size_t i = 0; i < out.scene.objects.size(); ++i)
      out.scene.objects[i].pose.p_WB += out.result.translations_W[i];
  }
  const double bound_sigma = options.settle ? options.settle->bound_sigma : SettleOptions{}.bound_sigma;
  for (size_t i = 0; i < out.scene.objects.size(); ++i) {
    const SceneObject& object = out.scene.objects[i];
    const PoseOffset offset = OffsetOf(object.pose, anchors[i]);
    const PoseBound bound = BoundOf(object.pose_covariance, bound_sigma);
    const bool held = std::find(out.left_bound.begin(), out.left_bound.end(), object.id) != out.left_bound.end();
    const ObjectMove move{offset.translation.norm(), offset.rotation.norm() * 180.0 / M_PI,
                          !held && WithinBound(offset, bound, bound.exact() ? detected.contact_tolerance : 1e-6)};
    if (!move.within_bound && !held) out.left_bound.push_back(object.id);
    out.moves.push_back(move);
  }
  return out;
}

namespace {

SupportOptions CsoOptions(const Scene& scene, const CsoSettings& cso) {
  return {.contact_tolerance = scene.contact_tolerance,
          .friction_max = scene.friction_max,
          .wall_friction = cso.wall_friction};
}

// would_move of each object of a scene: the objects its removal moves.
using WouldMove = std::vector<std::vector<int>>;

// Draws the movable objects' poses from their covariances (draw k of `seed`), refines the
// draw and analyses it; none when the draw is inconsistent (no rest explains it).
std::optional<WouldMove> AnalyseSample(const Scene& scene, std::string_view source, const CsoSettings& cso,
                                       const SupportOptions& options, int k) {
  std::seed_seq seq{static_cast<std::uint32_t>(cso.seed), static_cast<std::uint32_t>(cso.seed >> 32),
                    static_cast<std::uint32_t>(k)};
  std::mt19937_64 rng(seq);
  Scene draw = scene;
  const double bound_sigma = cso.refine.settle ? cso.refine.settle->bound_sigma : SettleOptions{}.bound_sigma;
  for (auto& object : draw.objects) {
    if (object.is_static) continue;
    object.pose = SamplePose(object.pose, object.pose_covariance, BoundOf(object.pose_covariance, bound_sigma), rng);
  }
  const RefineStageResult refined = RunRefineStage(draw, cso.refine, source);
  if (refined.status != StageStatus::kOk) return std::nullopt;
  Bodies bodies = BuildBodies(refined.scene.objects, source);
  std::vector<double> masses = ObjectMasses(refined.scene.objects, bodies.polyhedra());
  const SupportAnalyzer analyzer(std::move(bodies), options, std::move(masses));
  if (analyzer.FindInconsistency()) return std::nullopt;
  return analyzer.WouldMoveAll();
}

// Sets the graph's relations to their frequencies over pose samples (CsoSettings); false,
// and the graph untouched, when no draw was consistent.
bool SampleSupport(const Scene& scene, std::string_view source, const CsoSettings& cso, const SupportOptions& options,
                   const std::set<std::pair<int, int>>& direct, SupportGraph* graph) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(scene.objects.size());
  Eigen::MatrixXi moved = Eigen::MatrixXi::Zero(n, n);  // (z, x): samples in which removing z moves x
  std::vector<int> safe(n, 0);
  int samples = 0;
  for (int attempts = 0; attempts < cso.samples_max;) {
    const int batch = std::min(std::max(cso.samples_min - samples, 4), cso.samples_max - attempts);
    std::vector<std::optional<WouldMove>> outcomes(batch);
    ParallelFor(batch,
                [&](unsigned, int k) { outcomes[k] = AnalyseSample(scene, source, cso, options, attempts + k); });
    attempts += batch;
    for (const auto& outcome : outcomes) {
      if (!outcome) continue;
      ++samples;
      // A draw counts against z only when removing z moves something in it, whether or not z
      // itself can rest in it (docs/design.md, "Support under pose uncertainty").
      for (int z = 0; z < n; ++z) {
        for (int x : (*outcome)[z]) ++moved(z, x);
        if (!scene.objects[z].is_static && (*outcome)[z].empty()) ++safe[z];
      }
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    const double per_attempt = elapsed.count() / attempts;
    if (samples >= cso.samples_min && elapsed.count() + 2 * per_attempt > cso.time_budget.count()) break;
  }
  if (samples == 0) return false;
  graph->samples = samples;
  graph->p_safe.assign(n, 0.0);
  for (int z = 0; z < n; ++z) {
    graph->p_safe[z] = static_cast<double>(safe[z]) / samples;
    for (int x = 0; x < n; ++x) {
      if (moved(z, x) > 0) {
        graph->supp.push_back({z, x, static_cast<double>(moved(z, x)) / samples, direct.contains({z, x})});
      }
    }
  }
  return true;
}

}  // namespace

SupportGraph RunSupportStage(const Scene& scene, std::string_view source, const IcsoInputs& icso,
                             const CsoSettings& cso) {
  const auto start = std::chrono::steady_clock::now();
  SupportGraph graph;
  auto bodies = ValidBodies(scene, source, &graph.status, &graph.reason);
  if (!bodies) return graph;
  graph.objects = scene.objects;
  graph.is_static = bodies->is_static();
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    graph.ids.push_back(scene.objects[i].id);
    graph.centroids_W.push_back(bodies->polyhedra()[i].centroid());
  }
  if (!scene.complete) {
    graph.mode = AnalysisMode::kIcso;
    if (icso.classifier == nullptr || icso.cloud_W == nullptr || icso.cloud_W->empty()) {
      graph.status = StageStatus::kInvalid;
      graph.reason =
          fmt::format("{}: the detection is incomplete and the incomplete-set analysis (ICSO) needs {}", source,
                      icso.classifier == nullptr ? "a support classifier (model), none is configured"
                                                 : "the scan's point cloud, none has arrived");
      return graph;
    }
    const MovableSupport support = PredictMovableSupport(*icso.classifier, *bodies, *icso.cloud_W, FloorHeight(scene));
    const auto& movable = support.objects;
    for (size_t i = 0; i < movable.size(); ++i)
      for (size_t j = 0; j < movable.size(); ++j)
        if (i != j) graph.supp.push_back({movable[i], movable[j], support.probabilities(i, j), false});
    graph.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return graph;
  }
  const SupportOptions options = CsoOptions(scene, cso);
  std::vector<double> masses = ObjectMasses(scene.objects, bodies->polyhedra());
  SupportAnalyzer analyzer(std::move(*bodies), options, std::move(masses));
  graph.contacts = analyzer.contacts();
  if (const auto problem = analyzer.FindInconsistency()) {
    graph.status = StageStatus::kInconsistent;
    const std::string other = problem->other >= 0 ? fmt::format(" (\"{}\")", graph.ids[problem->other]) : std::string();
    graph.reason = fmt::format("{}: object \"{}\" {}{}", source, graph.ids[problem->object], problem->reason, other);
    return graph;
  }
  graph.act = analyzer.Act();
  graph.unexplained = analyzer.Unexplained();
  const auto direct_pairs = analyzer.DirectSupport();
  const std::set<std::pair<int, int>> direct(direct_pairs.begin(), direct_pairs.end());
  const auto would_move = analyzer.WouldMoveAll();
  graph.two_arm = FindTwoArmPairs(analyzer, would_move);
  const bool uncertain = AnyUncertainPose(scene);
  // The poses as given when no draw was consistent.
  if (!(cso.samples_min > 0 && uncertain && SampleSupport(scene, source, cso, options, direct, &graph))) {
    for (int z = 0; z < static_cast<int>(would_move.size()); ++z) {
      for (int x : would_move[z]) graph.supp.push_back({z, x, 1.0, direct.contains({z, x})});
    }
  }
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

// The ranking over pose samples: expected cost Σ_b P(b moves when a is removed), p_safe the
// graph's (0 for an unexplained object), would_move every b that moved in some sample, most
// often first. Ordered by expected cost, then p_safe, then highest first (docs/decisions/0003).
std::vector<RankedObject> RankSampled(const SupportGraph& graph, const std::vector<double>& heights) {
  const size_t n = graph.ids.size();
  std::vector<std::vector<std::pair<double, int>>> moves(n);
  for (const auto& relation : graph.supp) moves[relation.a].push_back({relation.probability, relation.b});
  std::vector<RankedObject> ranking;
  for (size_t a = 0; a < n; ++a) {
    if (graph.is_static[a]) continue;
    const bool unexplained =
        std::find(graph.unexplained.begin(), graph.unexplained.end(), a) != graph.unexplained.end();
    RankedObject ranked{static_cast<int>(a), 0.0, unexplained ? 0.0 : graph.p_safe[a], {}, graph.samples};
    std::sort(moves[a].begin(), moves[a].end(), [](const auto& l, const auto& r) { return l.first > r.first; });
    for (const auto& [p, b] : moves[a]) {
      ranked.expected_cost += p;
      ranked.would_move.push_back(b);
    }
    ranking.push_back(std::move(ranked));
  }
  std::sort(ranking.begin(), ranking.end(), [&](const RankedObject& l, const RankedObject& r) {
    const double zl = heights[l.object], zr = heights[r.object];
    return std::tie(l.expected_cost, r.p_safe, zr, graph.ids[l.object]) <
           std::tie(r.expected_cost, l.p_safe, zl, graph.ids[r.object]);
  });
  return ranking;
}

// The CSO ranking: would_move(a) = every b of a relation (a, b).
std::vector<RankedObject> RankCso(const SupportGraph& graph, const std::vector<double>& heights) {
  if (!graph.p_safe.empty()) return RankSampled(graph, heights);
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
  if (graph.samples < 1 || (!graph.p_safe.empty() && graph.p_safe.size() != n)) {
    throw InputError(fmt::format("support graph: {} samples but {} p_safe values for {} objects", graph.samples,
                                 graph.p_safe.size(), n));
  }
  for (double p : graph.p_safe) {
    if (!(p >= 0.0 && p <= 1.0)) throw InputError(fmt::format("support graph: p_safe {} is not within [0, 1]", p));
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
  out.ranking = graph.mode == AnalysisMode::kIcso ? RankIcso(graph, heights, deadline) : RankCso(graph, heights);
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
  // The safe candidates first, each group in the order of expected cost. Under incomplete
  // detection the safe ones go highest first: among them the classifier's expected costs did
  // not tell which removal moves something, and the closed loop from clouds disturbed less
  // taking them from the top (docs/decisions/0006).
  const auto safe = [&](const RankedObject& r) { return r.p_safe >= settings.p_safe_min; };
  const auto safe_end = std::stable_partition(out.ranking.begin(), out.ranking.end(), safe);
  if (graph.mode == AnalysisMode::kIcso) {
    std::stable_sort(out.ranking.begin(), safe_end, [&](const RankedObject& l, const RankedObject& r) {
      return heights[l.object] > heights[r.object];
    });
  }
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
  Result result;
  const std::chrono::duration<double> age = now - stamp;
  if (age > max_age_) {
    result.verdict = Verdict::kTooOld;
    result.reason =
        fmt::format("scan {} is {:.3f} s old, more than the allowed {:.3f} s", scan_id, age.count(), max_age_.count());
    return result;
  }
  if (-age > max_future_) {
    result.verdict = Verdict::kFromTheFuture;
    result.reason = fmt::format("scan {} is stamped {:.3f} s ahead of this clock, more than the allowed {:.3f} s",
                                scan_id, -age.count(), max_future_.count());
    return result;
  }
  if (newest_ && newest_->first - now > max_future_) {
    result.clock_stepped_back_s = std::chrono::duration<double>(newest_->first - now).count();
    newest_.reset();
  }
  if (newest_ && std::pair(stamp, scan_id) <= *newest_) {
    result.verdict = Verdict::kSuperseded;
    result.reason =
        fmt::format("scan {} is superseded: the later scan {} was already decided", scan_id, newest_->second);
    return result;
  }
  newest_ = std::pair(stamp, scan_id);
  return result;
}

}  // namespace pilesafe
