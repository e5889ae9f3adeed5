#include "core/sim/detection.h"

#include <algorithm>
#include <random>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace pilesafe {

std::vector<int> VisibleObjects(const Scene& pile, const RangeScan& scan, const VisibleLayer& layer) {
  std::vector<int> returns(pile.objects.size(), 0);
  for (int label : scan.object) {
    if (label >= 0) ++returns[label];
  }
  std::vector<int> visible;
  for (size_t i = 0; i < pile.objects.size(); ++i) {
    if (!pile.objects[i].is_static && scan.visible_fraction[i] >= layer.min_visible_fraction &&
        returns[i] >= layer.min_returns) {
      visible.push_back(static_cast<int>(i));
    }
  }
  return visible;
}

SceneFile SelectDetection(const SceneFile& pile, const RangeScan& scan, int m, std::uint64_t seed,
                          const VisibleLayer& layer) {
  if (m < 1) throw InputError(fmt::format("--detect {}: at least one object must be detected", m));
  std::vector<int> visible = VisibleObjects(pile.scene, scan, layer);
  if (static_cast<int>(visible.size()) < m) {
    throw InputError(
        fmt::format("cannot detect {} objects: only {} are in the visible layer (≥ {:.0f} % seen, ≥ {} returns)", m,
                    visible.size(), 100 * layer.min_visible_fraction, layer.min_returns));
  }
  std::mt19937_64 rng(seed);
  std::shuffle(visible.begin(), visible.end(), rng);
  visible.resize(m);
  std::sort(visible.begin(), visible.end());

  SceneFile detection = pile;
  detection.truth = pile.TrueObjects();
  const std::vector<SceneObject>& objects = pile.scene.objects;
  detection.scene.objects.clear();
  for (size_t i = 0, next = 0; i < objects.size(); ++i) {
    const bool chosen = next < visible.size() && visible[next] == static_cast<int>(i);
    if (chosen) ++next;
    if (objects[i].is_static || chosen) detection.scene.objects.push_back(objects[i]);
  }
  detection.scene.complete = false;
  if (detection.generator) detection.generator->detect = m;
  return detection;
}

}  // namespace pilesafe
