#pragma once

#include <cstdint>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_file.h"
#include "core/sim/range_sensor.h"

namespace pilesafe {

/// What counts as seen: at least this share of the rays aimed at an object reach it, and at
/// least this many rays hit it.
struct VisibleLayer {
  double min_visible_fraction = 0.5;
  int min_returns = 100;
};

/// The movable objects of `pile` in the visible layer of `scan` (a scan of it), sorted.
std::vector<int> VisibleObjects(const Scene& pile, const RangeScan& scan, const VisibleLayer& layer = {});

/// An incomplete detection as the thesis simulated it (§5.5): `m` movable objects drawn at
/// random (seeded) from the visible layer of `scan` (a scan of `pile`), static objects kept,
/// `complete` false, the whole pile in `truth` (or the truth it already has, e.g. after pose
/// noise). The chosen objects keep their order in the pile.
/// @throws InputError when fewer than `m` objects are visible, or m < 1.
SceneFile SelectDetection(const SceneFile& pile, const RangeScan& scan, int m, std::uint64_t seed,
                          const VisibleLayer& layer = {});

}  // namespace pilesafe
