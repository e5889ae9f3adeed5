#include "core/learn/pair_features.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace pilesafe {
namespace {

// A uniform grid over space with cells of the truncation radius: every cloud point within
// the radius of a probe lies in one of the 27 cells around the probe's cell.
struct ProbeGrid {
  double cell;
  std::unordered_map<std::int64_t, std::vector<int>> probes_near;  // cell → probes within reach

  static std::int64_t Key(std::int64_t i, std::int64_t j, std::int64_t k) {
    constexpr std::int64_t kSpan = 1 << 20;  // cells per axis: ±100 km at 0.2 m
    return ((i + kSpan / 2) * kSpan + (j + kSpan / 2)) * kSpan + (k + kSpan / 2);
  }
  std::array<std::int64_t, 3> Cell(double x, double y, double z) const {
    return {static_cast<std::int64_t>(std::floor(x / cell)), static_cast<std::int64_t>(std::floor(y / cell)),
            static_cast<std::int64_t>(std::floor(z / cell))};
  }
};

}  // namespace

std::vector<ObjectDescriptor> DescribeObjects(const std::vector<ConvexPolyhedron>& objects,
                                              const std::vector<Eigen::Vector3f>& cloud_W, double floor_z,
                                              const FeatureParameters& parameters) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(parameters.sigma) || !positive(parameters.offset) || !positive(parameters.cutoff)) {
    throw std::invalid_argument("pair features: sigma, offset and cutoff must be finite and positive");
  }
  static const Eigen::Vector3d kDirections[6] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                                 Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                                 Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  std::vector<ObjectDescriptor> out(objects.size());
  std::vector<Eigen::Vector3d> probes;
  for (size_t o = 0; o < objects.size(); ++o) {
    out[o].height = objects[o].centroid().z() - floor_z;
    for (const auto& v : objects[o].vertices()) out[o].box_W.extend(v);
    for (const auto& d : kDirections) probes.push_back(objects[o].centroid() + parameters.offset * d);
  }
  const double radius = parameters.cutoff * parameters.sigma;
  ProbeGrid grid{radius, {}};
  for (int p = 0; p < static_cast<int>(probes.size()); ++p) {
    const auto c = grid.Cell(probes[p].x(), probes[p].y(), probes[p].z());
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) grid.probes_near[ProbeGrid::Key(c[0] + di, c[1] + dj, c[2] + dk)].push_back(p);
  }
  std::vector<double> activation(probes.size(), 0.0);
  const double radius2 = radius * radius;
  const double inv_two_sigma2 = 1.0 / (2.0 * parameters.sigma * parameters.sigma);
  for (const auto& q : cloud_W) {
    if (!q.allFinite()) continue;
    const auto c = grid.Cell(q.x(), q.y(), q.z());
    const auto it = grid.probes_near.find(ProbeGrid::Key(c[0], c[1], c[2]));
    if (it == grid.probes_near.end()) continue;
    const Eigen::Vector3d qd = q.cast<double>();
    for (int p : it->second) {
      const double d2 = (probes[p] - qd).squaredNorm();
      if (d2 <= radius2) activation[p] += std::exp(-d2 * inv_two_sigma2);
    }
  }
  for (size_t o = 0; o < objects.size(); ++o) {
    for (int k = 0; k < 6; ++k) out[o].activation[k] = activation[6 * o + k];
  }
  return out;
}

PairFeatureVector PairFeatures(const ObjectDescriptor& x, const ObjectDescriptor& y) {
  PairFeatureVector f{};
  f[0] = static_cast<float>(x.height);
  f[1] = static_cast<float>(y.height);
  for (int a = 0; a < 3; ++a) {
    f[2 + a] = static_cast<float>(x.box_W.min()[a] - y.box_W.min()[a]);
    f[5 + a] = static_cast<float>(x.box_W.max()[a] - y.box_W.max()[a]);
  }
  for (int k = 0; k < 6; ++k) {
    f[8 + k] = static_cast<float>(x.activation[k]);
    f[14 + k] = static_cast<float>(y.activation[k]);
  }
  return f;
}

const std::array<std::string_view, kPairFeatureCount>& PairFeatureNames() {
  static const std::array<std::string_view, kPairFeatureCount> kNames = {
      "h_x",      "h_y",      "dmin_x",   "dmin_y",   "dmin_z",   "dmax_x",   "dmax_y",
      "dmax_z",   "x_act_px", "x_act_nx", "x_act_py", "x_act_ny", "x_act_pz", "x_act_nz",
      "y_act_px", "y_act_nx", "y_act_py", "y_act_ny", "y_act_pz", "y_act_nz"};
  return kNames;
}

}  // namespace pilesafe
