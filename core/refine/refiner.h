#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/bodies.h"
#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {

/// Pose refinement by minimum translations (thesis §4.2): translations of the movable
/// objects, orientations kept, that leave no pair penetrating by more than
/// `goal_tolerance`, moving objects as little as the search finds.
///
/// A state is the set of translations. Each pair penetrating in a state gives the
/// actions "move a by its MTV" and "move b by −MTV" (only the movable ones), each
/// costing its depth; an MTV is exact, so a resolved pair is left touching. Escapes
/// (Actions) cost their length and leave the pairs they resolve touching too.
struct RefineOptions {
  enum class Algorithm { kDepthLimited, kAStar };
  Algorithm algorithm = Algorithm::kAStar;
  int max_nodes = 5000;  ///< expanded nodes (thesis: 5,000)
  int max_depth = 1000;  ///< depth-limited search only (thesis: 1,000)
  /// Wall time the search may take, seconds; 0: unbounded. The best state found by then is
  /// the result (RefineLimit::kTime).
  double max_seconds = 0.0;
  /// A* only (the depth-limited search holds one path): memory its states may hold, bytes
  /// (estimated from their translations, pairs and moves); 0: unbounded. Stops with
  /// RefineLimit::kMemory.
  std::size_t max_state_bytes = 0;
  /// A* only: f = g + w·h. w = 1 is the thesis' A*; larger w trusts the heuristic more.
  /// Default 10: along a productive path g grows about as h falls, so with w = 1 every
  /// order of the same moves ties and A* spreads over them (eval refine, docs/evaluation/refine.md).
  double heuristic_weight = 10.0;
  double goal_tolerance = 1e-6;  ///< metres of penetration a goal may keep
  /// Metres: states are the same when their translations round alike. No coarser than the
  /// smallest move (goal_tolerance): settled piles penetrate by micrometres.
  double state_quantum = 1e-6;
  /// Which actions a state offers.
  enum class Actions {
    /// Every penetrating pair's two moves (the thesis).
    kEveryPair,
    /// Only the deepest pair's. Every pair must be resolved some time and only by moving
    /// one of its own two objects, so branching on one pair at a time keeps what the
    /// search needs and cuts the branching from 2 per pair to 2.
    kDeepestPair,
    /// The deepest pair's, plus an escape for each of its objects that is wedged (one of
    /// its pair moves alone would push it into another object) and has moved four times
    /// on the path already: the shortest translation that resolves all its penetrations
    /// at once without entering the objects near it, up to half its bounding-box diagonal.
    kDeepestPairAndEscapes,
  };
  Actions actions = Actions::kDeepestPairAndEscapes;
};

/// "every", "deepest" or "escape" (RefineOptions::Actions, in that order); none for
/// another name.
std::optional<RefineOptions::Actions> ParseRefineActions(std::string_view name);

/// What stopped a search that did not resolve every penetration.
enum class RefineLimit : std::uint8_t {
  kNone,        ///< nothing: it succeeded
  kNodes,       ///< RefineOptions::max_nodes expanded
  kDepth,       ///< every path reached RefineOptions::max_depth (depth-limited search)
  kTime,        ///< RefineOptions::max_seconds
  kMemory,      ///< RefineOptions::max_state_bytes
  kExhausted,   ///< no state left to expand (A*)
  kRevisiting,  ///< every path leads back to a visited state (depth-limited search)
};

/// The limit in words, as the logs and the refined-objects message say it: "expanded-node
/// limit reached", "time limit reached", ...; "" for kNone.
std::string_view RefineLimitText(RefineLimit limit);

struct RefineResult {
  bool success = false;
  RefineLimit stopped_by = RefineLimit::kNone;  ///< kNone exactly when success
  int nodes = 0;                                ///< expanded
  int depth = 0;                                ///< actions on the path to the result
  double time_ms = 0.0;
  double initial_total_dop = 0.0;  ///< sum of the depths of all penetrating pairs, metres
  double final_total_dop = 0.0;
  /// Displacement applied to each object (zero for static ones). On failure: the best
  /// state found (least total depth).
  std::vector<Eigen::Vector3d> translations_W;
};

/// Searches translations that resolve every inter-penetration.
/// A* uses f = g + h with g the accumulated translation length (the actions' depths) and
/// h the total depth of the state (thesis Eq. 4.2; not admissible), ties to the lower h;
/// states already expanded are skipped (closed set on quantised translations).
/// Depth-limited search (Algorithm 4.3) goes depth first, children in order of their
/// total depth, never revisiting a state on its current path.
/// Both recompute only the pairs of the moved object after each action.
RefineResult Refine(const Bodies& bodies, const RefineOptions& options);

}  // namespace pilesafe
