#include "core/learn/support_dataset.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/scene/container.h"
#include "core/sim/detection.h"
#include "core/support/support_analyzer.h"

namespace pilesafe {

std::vector<PileSample> LabelPile(const Scene& pile, const RangeScan& scan, const Pose& X_WS,
                                  const PairDatasetOptions& options, std::uint64_t seed) {
  Bodies bodies = BuildBodies(pile.objects, pile.name);
  std::vector<double> masses = ObjectMasses(pile.objects, bodies.polyhedra());
  const SupportAnalyzer analyzer(std::move(bodies),
                                 {.contact_tolerance = pile.contact_tolerance, .friction_max = pile.friction_max},
                                 std::move(masses));
  const std::vector<ConvexPolyhedron>& polyhedra = analyzer.polyhedra();
  if (const auto bad = analyzer.FindInconsistency()) {
    throw InputError(
        fmt::format("{}: pile is inconsistent at {}: {}", pile.name, pile.objects[bad->object].id, bad->reason));
  }
  const int n = static_cast<int>(pile.objects.size());
  std::vector<std::vector<bool>> moves(n, std::vector<bool>(n, false));  // moves[x][y]: y ∈ would_move(x)
  const auto would_move = analyzer.WouldMoveAll();
  for (int x = 0; x < n; ++x) {
    for (int y : would_move[x]) moves[x][y] = true;
  }
  const auto descriptors =
      DescribeObjects(polyhedra, ScanPointsInWorld(scan.points_S, X_WS), FloorHeight(pile), options.features);
  std::vector<PileSample> out;
  for (int s = 0; s < options.subsets; ++s) {
    const SceneFile detection =
        SelectDetection(SceneFile{.scene = pile}, scan, options.detected, seed * 1000003ull + s);
    std::vector<int> seen;
    for (const auto& o : detection.scene.objects) {
      if (!o.is_static) seen.push_back(*pile.FindObject(o.id));
    }
    for (int x : seen) {
      for (int y : seen) {
        if (x == y) continue;
        out.push_back({s, x, y, {PairFeatures(descriptors[x], descriptors[y]), moves[x][y]}});
      }
    }
  }
  return out;
}

}  // namespace pilesafe
