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
double Intersect(const ConvexPolyhedron& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 Eigen::Vector3d* n_W) {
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

}  // namespace

RangeSensor SensorByName(std::string_view name) {
  if (name == "kinect") return {"kinect", 640, 480, 57 * kDeg, 43 * kDeg, false, 0.5, 4.5, 1.5e-3, 2.85e-3, false};
  if (name == "sr4000") return {"sr4000", 176, 144, 43.6 * kDeg, 34.6 * kDeg, false, 0.1, 5.0, 4e-3, 0.0, true};
  if (name == "fotonic") return {"fotonic", 160, 120, 70 * kDeg, 50 * kDeg, false, 0.1, 7.0, 8e-3, 0.0, true};
  if (name == "sick_lms200") return {"sick_lms200", 361, 200, 180 * kDeg, 60 * kDeg, true, 0.1, 8.0, 1e-2, 0.0, true};
  throw InputError(fmt::format("unknown sensor \"{}\": expected kinect, sr4000, fotonic or sick_lms200", name));
}

Pose DefaultSensorPose() {
  Pose X_WS;
  X_WS.p_WB = Eigen::Vector3d(1.5, 0.0, 1.6);
  // Yaw 180° (look towards −x), then pitch 20° down about the sensor's own y axis.
  X_WS.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ())) *
              Eigen::Quaterniond(Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitY()));
  return X_WS;
}

int RangeScan::returns() const {
  int n = 0;
  for (const auto& p : points_S) n += std::isfinite(p.x()) ? 1 : 0;
  return n;
}

RangeScan SimulateScan(const Scene& scene, const RangeSensor& sensor, const Pose& X_WS, std::uint64_t seed) {
  const std::vector<ConvexPolyhedron> polyhedra = BuildPolyhedra(scene.objects, scene.name);
  const size_t n = polyhedra.size();
  RangeScan scan;
  scan.width = sensor.width;
  scan.height = sensor.height;
  const size_t rays = static_cast<size_t>(sensor.width) * sensor.height;
  scan.points_S.assign(rays, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  scan.intensity.assign(rays, 0.0f);
  scan.object.assign(rays, -1);
  std::vector<long> hits(n, 0), unoccluded(n, 0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);

  const Eigen::Matrix3d R_WS = X_WS.q_WB.toRotationMatrix();
  const Eigen::Vector3d o_W = X_WS.p_WB;
  const double tan_h = std::tan(sensor.h_fov / 2), tan_v = std::tan(sensor.v_fov / 2);
  for (int row = 0; row < sensor.height; ++row) {
    for (int col = 0; col < sensor.width; ++col) {
      // From +1 (left, top) to −1 (right, bottom), at the centre of each cell.
      const double su = 1.0 - 2.0 * (col + 0.5) / sensor.width;
      const double sv = 1.0 - 2.0 * (row + 0.5) / sensor.height;
      Eigen::Vector3d d_S;
      if (sensor.spherical) {
        const double az = su * sensor.h_fov / 2, el = sv * sensor.v_fov / 2;
        d_S = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      } else {
        d_S = Eigen::Vector3d(1.0, su * tan_h, sv * tan_v).normalized();
      }
      const Eigen::Vector3d d_W = R_WS * d_S;
      const Eigen::Vector3d inv_d = d_W.cwiseInverse();
      double best = std::numeric_limits<double>::infinity();
      int best_object = -1;
      Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < n; ++i) {
        if (!HitsBox(polyhedra[i].bounding_box(), o_W, inv_d)) continue;
        Eigen::Vector3d n_W;
        const double t = Intersect(polyhedra[i], o_W, d_W, &n_W);
        if (!std::isfinite(t) || t < sensor.min_range || t > sensor.max_range) continue;
        ++unoccluded[i];
        if (t < best) {
          best = t;
          best_object = static_cast<int>(i);
          best_n = n_W;
        }
      }
      if (best_object < 0) continue;
      const size_t k = static_cast<size_t>(row) * sensor.width + col;
      ++hits[best_object];
      const double r = best + (sensor.sigma_a + sensor.sigma_b * best * best) * unit(rng);
      scan.points_S[k] = (d_S * r).cast<float>();
      scan.object[k] = best_object;
      if (sensor.has_intensity) {
        scan.intensity[k] = static_cast<float>(std::abs(best_n.dot(d_W)) / std::max(r * r, 1e-6));
      }
    }
  }
  scan.visible_fraction.resize(n);
  for (size_t i = 0; i < n; ++i) {
    scan.visible_fraction[i] = unoccluded[i] == 0 ? 0.0 : static_cast<double>(hits[i]) / unoccluded[i];
  }
  return scan;
}

}  // namespace pilesafe
