#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/contact/contact.h"
#include "core/decide/cso_decision.h"
#include "core/learn/support_classifier.h"
#include "core/physics/settle.h"
#include "core/refine/refiner.h"
#include "core/scene/scene.h"

/// The stages of the services (docs/design.md, "The pipeline") as plain functions on core types:
/// the services convert messages and call these, `pilesafe unload` and the benchmarks call
/// them directly. Each stage either produces its output or a status that says why not; the
/// status travels down the pipeline with the scan id.
namespace pilesafe {

/// Values match idl/pilesafe_msgs/msg/Status.idl.
enum class StageStatus : std::uint8_t {
  kOk = 0,
  kNoSafeObject = 1,  ///< ranked, but removing any object moves another
  kStale = 2,         ///< older than allowed, or superseded by a newer scan
  kInconsistent = 3,  ///< objects penetrate by more than ε, or one cannot rest at all
  kInvalid = 4,       ///< the input breaks the scene rules (NaN, zero size, duplicate ids, ...)
  kInternal = 5,      ///< a failure of pilesafe itself, never the input's fault
};

/// "OK", "NO_SAFE_OBJECT", "STALE_INPUT", "INCONSISTENT_INPUT", "INVALID_INPUT", "INTERNAL_ERROR".
std::string_view StageStatusName(StageStatus status);

/// Which support analysis a scene gets: the complete set's statics (CSO) when the detection
/// is the whole pile, the classifier's probabilities (ICSO, thesis §5.3) when it is not.
enum class AnalysisMode : std::uint8_t { kCso, kIcso };

/// "cso" or "icso", as the DDS messages and reports spell the mode.
std::string_view AnalysisModeName(AnalysisMode mode);

/// The mode of a name AnalysisModeName gives; std::nullopt for any other text.
std::optional<AnalysisMode> ParseAnalysisMode(std::string_view name);

struct RefineStageOptions {
  RefineOptions search;  ///< the penetration search (thesis chapter 4)
  /// The settle that restores the resting contacts noise broke, each object within
  /// settle->bound_sigma σ of its detected pose; none: the thesis' translation search.
  std::optional<SettleOptions> settle = SettleOptions{};
};

/// How far refinement moved one object from its detected pose.
struct ObjectMove {
  double translation_m = 0.0;
  double rotation_deg = 0.0;
  /// Within bound_sigma σ of its covariance on every axis (an exact pose: not moved more
  /// than the contact tolerance); false for an object the settle held at its bound (its rest
  /// needs more) and one the translation search pushed further.
  bool within_bound = true;
};

struct RefineStageResult {
  StageStatus status = StageStatus::kOk;
  std::string reason;
  Scene scene;                    ///< refined poses (the best state found when the search failed)
  RefineResult result;            ///< empty when the input was invalid
  std::vector<ObjectMove> moves;  ///< one per object of `scene`
  /// Ids of the objects that are not within_bound.
  std::vector<std::string> left_bound;
  bool settled = true;  ///< the settle (if it ran) came to rest
  std::string method;   ///< "settle" or "translations": what refined the poses
};

/// Validates `detected` (ValidateScene) and refines its poses (docs/design.md, "Refinement"):
/// with options.settle and an object with a covariance, a settle under gravity that resolves
/// penetrations, closes the gaps under resting objects and turns tilted ones back, each
/// object within its bound (SettleWithinBounds); otherwise the thesis' minimum translations
/// (chapter 4). A search that
/// fails keeps status kOk: the support stage decides whether what is left is consistent
/// (penetration beyond ε that the bounds kept is kInconsistent there). `source` names the
/// input in messages.
RefineStageResult RunRefineStage(const Scene& detected, const RefineStageOptions& options, std::string_view source);

/// A support relation a → b (SUPP(a, b): b would move if a were removed).
struct SupportRelation {
  int a = 0;
  int b = 0;
  double probability = 1.0;  ///< 1 in CSO mode
  bool direct = false;       ///< b falls with only a removed, every other object held
  bool operator==(const SupportRelation&) const = default;
};

/// Who holds up whom in one scene (thesis §5.2), indices into `ids`.
struct SupportGraph {
  StageStatus status = StageStatus::kOk;
  std::string reason;
  AnalysisMode mode = AnalysisMode::kCso;
  std::vector<std::string> ids;
  std::vector<bool> is_static;
  std::vector<Eigen::Vector3d> centroids_W;  ///< metres
  /// The analysed objects (refined poses when refinement ran), for what the arm needs of a
  /// candidate: class, shape, pose and covariance. Same order as `ids`; may be empty when the
  /// graph was read from a sender that did not fill them.
  std::vector<SceneObject> objects;
  std::vector<Contact> contacts;
  std::vector<std::pair<int, int>> act;  ///< (acts, acted on)
  /// Transitively closed: (a, b) for every b in would_move(a); `direct` marks Algorithm 5.2's.
  std::vector<SupportRelation> supp;
  /// Objects whose rest the analysis could not explain (held by something unseen): never
  /// safe. Indices into `ids`.
  std::vector<int> unexplained;
  /// CSO, when no removal is safe: (remove, hold) pairs whose removal with the other held
  /// moves nothing else.
  std::vector<TwoArmPair> two_arm;
  /// Pose samples behind supp's probabilities and p_safe; 1: the poses as given alone.
  int samples = 1;
  /// When sampled: per object, the fraction of the samples in which removing it moves
  /// nothing, whether or not it can rest in them. Empty otherwise (the poses as given alone).
  std::vector<double> p_safe;
  double time_ms = 0.0;
};

/// What the incomplete-set analysis (ICSO) needs besides the detection.
struct IcsoInputs {
  const SupportClassifier* classifier = nullptr;          ///< none configured: nullptr
  const std::vector<Eigen::Vector3f>* cloud_W = nullptr;  ///< the detection's scan, world frame
};

/// How the complete-set (CSO) analysis runs.
struct CsoSettings {
  bool wall_friction = true;  ///< SupportOptions::wall_friction
  /// Support under pose uncertainty (docs/design.md, "Support under pose uncertainty"): the
  /// scene's objects with a covariance are drawn K times from it, each draw refined (search
  /// and settle, `refine`) and analysed, and every relation's probability and each object's
  /// p_safe is its frequency over the K. K is at least samples_min, grows while time_budget
  /// lasts (in batches of samples_min), and stops at samples_max. samples_min 0, or no
  /// covariance in the scene: the poses as given alone.
  static constexpr int kMaxSamples = 100000;
  int samples_min = 0;
  int samples_max = 256;  ///< at most kMaxSamples
  std::chrono::duration<double> time_budget{0.0};
  std::uint64_t seed = 1;  ///< of the draws (the scan id is a good one: reproducible per scan)
  RefineStageOptions refine{.search = {}, .settle = SampleSettleOptions()};  ///< of each draw
};

/// Validates the scene and analyses its support. A complete scene gets the CSO analysis:
/// status kInconsistent when objects penetrate by more than ε or one touches nothing; an
/// object that cannot rest is unexplained (held by something unseen, never safe). An
/// incomplete one (ICSO, thesis §5.3) gets the classifier's P(SUPP(a, b)) for every ordered
/// pair of detected movable objects, as relations with that probability; kInvalid when no
/// classifier or no point cloud is given. kInvalid for a scene that breaks the rules.
SupportGraph RunSupportStage(const Scene& scene, std::string_view source, const IcsoInputs& icso = {},
                             const CsoSettings& cso = {});

struct CandidateRanking {
  StageStatus status = StageStatus::kOk;
  std::string reason;
  AnalysisMode mode = AnalysisMode::kCso;
  std::vector<RankedObject> ranking;  ///< best first; empty unless kOk or kNoSafeObject
  std::vector<int> unexplained;       ///< the graph's unexplained objects
  std::vector<TwoArmPair> two_arm;    ///< the graph's pairs, when no candidate is safe
};

/// How the decision stage judges a ranking.
struct DecisionSettings {
  static constexpr double kDefaultPSafeMin = 0.9;
  /// A candidate is safe when its p_safe is at least this (docs/design.md, "Safe").
  double p_safe_min = kDefaultPSafeMin;
  /// Time the decision may take (incomplete detections: the possible-worlds estimate stops
  /// when it runs out, after a minimum of samples); 0: unbounded.
  std::chrono::duration<double> time_budget{0.0};
};

/// Ranks the movable objects of a graph by expected cost. CSO: |would_move|, p_safe 1 or 0.
/// ICSO: over the consistent worlds of the relations' probabilities (exact up to
/// kMaxExactObjects detected objects, estimated beyond). An unexplained object gets p_safe 0.
/// kNoSafeObject when no candidate has p_safe ≥ settings.p_safe_min (the ranking is kept, and
/// the graph's two-arm pairs offered). A graph with a non-OK status is relayed with its
/// reason and no ranking.
/// @throws InputError when the graph's indices or sizes do not agree, a probability is not
/// within [0, 1], or p_safe_min is not within [0, 1].
CandidateRanking RunDecisionStage(const SupportGraph& graph, const DecisionSettings& settings = {});

/// The staleness rules of the decision service. A scan is too old when its stamp is more than
/// `max_age` before now, and from the future when it is more than `max_future` after now (a
/// sender's clock that is wrong, or a forged stamp: never adopted as the newest). It is superseded when a scan with a
/// later stamp (or the same stamp and a higher id) was accepted before: scans are ordered by stamp, so that a sensor
/// process that restarts its ids from 1 is not mistaken for a stream of old scans. When the newest
/// accepted scan is itself more than `max_future` ahead of now, this clock has stepped back since
/// (docs/design.md, "Clocks"): that order is forgotten, so a step back does not supersede every
/// scan until the clock catches up.
class ScanGate {
 public:
  using Clock = std::chrono::system_clock;
  enum class Verdict { kAccepted, kTooOld, kFromTheFuture, kSuperseded };
  struct Result {
    Verdict verdict = Verdict::kAccepted;
    std::string reason;  ///< empty when accepted
    /// Accepted after a step back of this clock: the seconds the newest scan was ahead of now.
    std::optional<double> clock_stepped_back_s;
  };
  ScanGate(std::chrono::duration<double> max_age, std::chrono::duration<double> max_future)
      : max_age_(max_age), max_future_(max_future) {}

  /// Judges scan `scan_id` taken at `stamp` at time `now`; an accepted scan becomes the newest.
  Result Admit(std::uint64_t scan_id, Clock::time_point stamp, Clock::time_point now);

 private:
  std::chrono::duration<double> max_age_;
  std::chrono::duration<double> max_future_;
  std::optional<std::pair<Clock::time_point, std::uint64_t>> newest_;
};

}  // namespace pilesafe
