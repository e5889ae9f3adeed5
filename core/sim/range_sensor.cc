#include "core/sim/range_sensor.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Entry distance of the ray o + t·d (t ≥ 0) into a convex polyhedron, or +inf; the entry
// face's normal in n_W.
double Intersect(const ConvexPolyhedron& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* n_W) {
  double t_in = 0.0, t_out = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d* entry = nullptr;
  for (const auto& face : p.faces()) {
    const double along = face.n_W.dot(d);
    const double inside = face.offset - face.n_W.dot(o);  // > 0: origin inside this half-space
    if (std::abs(along) < 1e-15) {
      if (inside < 0.0) return std::numeric_limits<double>::infinity();
      continue;
    }
    const double t = inside / along;
    if (along < 0.0) {
      if (t > t_in) {
        t_in = t;
        entry = &face.n_W;
      }
    } else {
      t_out = std::min(t_out, t);
    }
    if (t_in > t_out) return std::numeric_limits<double>::infinity();
  }
  if (entry == nullptr) return std::numeric_limits<double>::infinity();  // origin inside
  *n_W = *entry;
  return t_in;
}

bool HitsBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    double a = (box.min()(k) - o(k)) * inv_d(k), b = (box.max()(k) - o(k)) * inv_d(k);
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// The pixel rectangle [col0, col1] × [row0, row1] that can see a box (its corners in the
// sensor frame): a conservative cull. Pinhole: the corners' projections bound the body's when
// all lie in front. Spherical: azimuth is bounded by the corners (it is monotonic along any
// segment), elevation is not, so every row is kept.
struct PixelRect {
  int col0, col1, row0, row1;
};

PixelRect Footprint(const Eigen::AlignedBox3d& box_W, const RangeSensor& sensor, const Eigen::Matrix3d& R_SW,
                    const Eigen::Vector3d& o_W) {
  const PixelRect all{0, sensor.width - 1, 0, sensor.height - 1};
  double u_min = 1e9, u_max = -1e9, v_min = 1e9, v_max = -1e9;
  const double tan_h = std::tan(sensor.h_fov / 2), tan_v = std::tan(sensor.v_fov / 2);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = R_SW * (box_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)) - o_W);
    if (p.x() <= 1e-6) return all;
    double u, v;
    if (sensor.spherical) {
      u = std::atan2(p.y(), p.x()) / (sensor.h_fov / 2);
      v = 0.0;
    } else {
      u = p.y() / p.x() / tan_h;
      v = p.z() / p.x() / tan_v;
    }
    u_min = std::min(u_min, u), u_max = std::max(u_max, u), v_min = std::min(v_min, v), v_max = std::max(v_max, v);
  }
  // s = 1 − 2 (c + 0.5) / n  ⇔  c = (1 − s) n / 2 − 0.5; one cell of margin each side.
  const auto cell = [](double s, int n) { return (1.0 - s) * n / 2.0 - 0.5; };
  PixelRect r{static_cast<int>(std::floor(cell(u_max, sensor.width))) - 1,
              static_cast<int>(std::ceil(cell(u_min, sensor.width))) + 1, 0, sensor.height - 1};
  if (!sensor.spherical) {
    r.row0 = static_cast<int>(std::floor(cell(v_max, sensor.height))) - 1;
    r.row1 = static_cast<int>(std::ceil(cell(v_min, sensor.height))) + 1;
  }
  r.col0 = std::max(r.col0, 0), r.col1 = std::min(r.col1, sensor.width - 1);
  r.row0 = std::max(r.row0, 0), r.row1 = std::min(r.row1, sensor.height - 1);
  return r;
}

constexpr double kSignalScale = 0.0125;  // see SurfaceReflectivity
constexpr double kEdgeJump = 0.05;       // metres between neighbours on two objects: a depth edge

}  // namespace

double SurfaceReflectivity(std::string_view surface) {
  if (surface == "carton") return 0.7;
  if (surface == "metal") return 0.5;
  if (surface == "rubber") return 0.05;
  return 0.6;
}

int RangeScan::returns() const {
  int n = 0;
  for (const auto& p : points_S) n += std::isfinite(p.x()) ? 1 : 0;
  return n;
}

RangeScan SimulateScan(const Scene& scene, const RangeSensor& sensor, const Pose& X_WS, std::uint64_t seed) {
  const std::vector<ConvexPolyhedron> polyhedra = BuildPolyhedra(scene.objects, scene.name);
  const size_t n = polyhedra.size();
  const int w = sensor.width, h = sensor.height;
  const size_t rays = static_cast<size_t>(w) * h;
  const Eigen::Matrix3d R_WS = X_WS.q_WB.toRotationMatrix();
  const Eigen::Vector3d o_W = X_WS.p_WB;

  // Ray directions, sensor frame, row-major from the top left.
  std::vector<Eigen::Vector3d> d_S(rays);
  const double tan_h = std::tan(sensor.h_fov / 2), tan_v = std::tan(sensor.v_fov / 2);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const double su = 1.0 - 2.0 * (col + 0.5) / w, sv = 1.0 - 2.0 * (row + 0.5) / h;
      Eigen::Vector3d d;
      if (sensor.spherical) {
        const double az = su * sensor.h_fov / 2, el = sv * sensor.v_fov / 2;
        d = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      } else {
        d = Eigen::Vector3d(1.0, su * tan_h, sv * tan_v).normalized();
      }
      d_S[static_cast<size_t>(row) * w + col] = d;
    }
  }

  // First hits, object by object over the pixels each can cover.
  std::vector<double> t_hit(rays, std::numeric_limits<double>::infinity());
  std::vector<int> hit(rays, -1);
  std::vector<double> cos_incidence(rays, 0.0);
  std::vector<long> unoccluded(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const PixelRect r = Footprint(polyhedra[i].bounding_box(), sensor, R_WS.transpose(), o_W);
    for (int row = r.row0; row <= r.row1; ++row) {
      for (int col = r.col0; col <= r.col1; ++col) {
        const size_t k = static_cast<size_t>(row) * w + col;
        const Eigen::Vector3d d_W = R_WS * d_S[k];
        if (!HitsBox(polyhedra[i].bounding_box(), o_W, d_W.cwiseInverse())) continue;
        Eigen::Vector3d n_W;
        const double t = Intersect(polyhedra[i], o_W, d_W, &n_W);
        if (!std::isfinite(t) || t < sensor.min_range || t > sensor.max_range) continue;
        ++unoccluded[i];
        if (t < t_hit[k]) {
          t_hit[k] = t;
          hit[k] = static_cast<int>(i);
          cos_incidence[k] = std::abs(n_W.dot(d_W));
        }
      }
    }
  }

  RangeScan scan;
  scan.width = w;
  scan.height = h;
  scan.points_S.assign(rays, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  scan.intensity.assign(rays, 0.0f);
  scan.object.assign(rays, -1);
  std::vector<long> seen(n, 0);
  for (int i : hit) {
    if (i >= 0) ++seen[i];
  }
  scan.visible_fraction.resize(n);
  for (size_t i = 0; i < n; ++i) {
    scan.visible_fraction[i] = unoccluded[i] == 0 ? 0.0 : static_cast<double>(seen[i]) / unoccluded[i];
  }

  // The sensor's errors.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double systematic = sensor.model == RangeSensor::Model::kLaser ? sensor.bias * (2 * uniform(rng) - 1) : 0.0;
  std::vector<double> range(rays, std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < rays; ++k) {
    if (hit[k] < 0) continue;
    const double t = t_hit[k];
    const double signal = SurfaceReflectivity(scene.objects[hit[k]].surface) * cos_incidence[k] / (t * t);
    if (uniform(rng) > 1.0 - std::exp(-signal / kSignalScale)) continue;  // too little light came back
    double r = t;
    switch (sensor.model) {
      case RangeSensor::Model::kStructuredLight: {
        const double z = t * d_S[k].x();
        const double sigma_z = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
        const double step = 2.85e-3 * z * z;
        const double z_noisy = std::round((z + sigma_z * gauss(rng)) / step) * step;
        r = z_noisy / d_S[k].x();
        break;
      }
      case RangeSensor::Model::kTimeOfFlight: r = t + sensor.sigma * gauss(rng); break;
      case RangeSensor::Model::kLaser: r = t + systematic + sensor.sigma * gauss(rng); break;
    }
    range[k] = r;
    scan.object[k] = hit[k];
    if (sensor.has_intensity) scan.intensity[k] = static_cast<float>(signal);
  }
  // Mixed pixels: where a footprint straddles a depth edge (neighbours on two objects, more
  // than kEdgeJump apart), time-of-flight and laser sensors return a range between the two
  // surfaces (half the time here).
  if (sensor.model != RangeSensor::Model::kStructuredLight) {
    const std::vector<double> measured = range;
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        const size_t k = static_cast<size_t>(row) * w + col;
        if (!std::isfinite(measured[k])) continue;
        for (const size_t m : {col + 1 < w ? k + 1 : k, row + 1 < h ? k + w : k}) {
          if (m == k || !std::isfinite(measured[m]) || scan.object[m] == scan.object[k] ||
              std::abs(measured[m] - measured[k]) < kEdgeJump) {
            continue;
          }
          if (uniform(rng) < 0.5) range[k] = measured[k] + uniform(rng) * (measured[m] - measured[k]);
          break;
        }
      }
    }
  }
  for (size_t k = 0; k < rays; ++k) {
    if (std::isfinite(range[k])) scan.points_S[k] = (d_S[k] * range[k]).cast<float>();
  }
  return scan;
}

}  // namespace pilesafe
