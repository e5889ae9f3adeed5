#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"
#include "core/learn/pair_features.h"
#include "core/learn/support_classifier.h"
#include "core/scene/scene.h"
#include "core/sim/range_sensor.h"

namespace pilesafe {

/// How training pairs are drawn from a pile.
struct PairDatasetOptions {
  int detected = 5;  ///< m: objects per simulated incomplete detection (thesis: 5)
  int subsets = 10;  ///< detections drawn from each pile's visible layer
  FeatureParameters features;
};

/// One labelled ordered pair and where it came from.
struct PileSample {
  int subset = 0;
  int x = 0, y = 0;  ///< indices into the pile's objects
  LabelledPair pair;
};

/// Training pairs from one complete, resting pile as the thesis built them (§5.5): `subsets`
/// incomplete detections of `detected` objects drawn from the visible layer of `scan` (a
/// scan of `pile` taken from X_WS), both ordered pairs of each, labelled with the cascade of
/// the complete pile (Y ∈ would_move(X), docs/design.md), features from the whole scan.
/// @throws InputError when the pile is inconsistent (names the object), or has fewer visible
/// objects than `detected`.
std::vector<PileSample> LabelPile(const Scene& pile, const RangeScan& scan, const Pose& X_WS,
                                  const PairDatasetOptions& options, std::uint64_t seed);

}  // namespace pilesafe
