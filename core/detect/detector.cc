// pilesafe's detector: smooth surfaces by region growing on the organised grid, planes grouped
// into boxes at convex creases, curved surfaces fitted as cylinders with their caps
// (docs/design.md, "Detector").
#include "core/detect/detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <numeric>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "core/common/input_error.h"
#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The subsampled organised grid the detector works on.
struct Grid {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3d> p;                 // world points
  std::vector<char> valid;                        // finite and inside the container
  std::vector<char> returned;                     // finite: the sensor had a return there
  std::vector<int> full_index;                    // index into the input cloud
  std::vector<Eigen::Vector3d> n;                 // unit normals, towards the sensor
  std::vector<double> curvature;                  // λ0 / (λ0 + λ1 + λ2) of the neighbourhood
  std::vector<double> sigma;                      // the range noise there
  std::vector<int> window;                        // the grid half-width its normal was taken over
  double angle = 0.0;                             // radians between adjacent grid rays
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();  // the sensor, in W
  int at(int r, int c) const { return r * width + c; }
  // Farthest two grid neighbours at range `range` may lie and still be one surface.
  double Gap(double range, double gap) const { return std::max(gap, 3.0 * range * angle); }
};

// A smooth surface of the grid and its fits.
struct Surface {
  std::vector<int> cells;  // grid indices
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // plane normal towards the sensor
  double plane_rms = 0.0;
  bool curved = false;
  bool used = false;
};

Eigen::Matrix3d Scatter(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& mean) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const auto& q : points) s += (q - mean) * (q - mean).transpose();
  return s / static_cast<double>(std::max<size_t>(points.size(), 1));
}

// The q-quantile (0..1) of `values`, which it reorders.
double Quantile(std::vector<double>& values, double q) {
  const size_t k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

// The span [lo, hi] of points along `axis`, robust to a few stray points.
std::pair<double, double> Span(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis) {
  std::vector<double> t;
  t.reserve(points.size());
  for (const auto& q : points) t.push_back(axis.dot(q));
  const double lo = Quantile(t, 0.005);
  const double hi = Quantile(t, 0.995);
  return {lo, hi};
}

// The median angles between the rays of horizontally and of vertically adjacent returns.
std::pair<double, double> RayAngles(const WorldCloud& cloud) {
  const Eigen::Vector3f eye = cloud.X_WS.p_WB.cast<float>();
  std::vector<double> h, v;
  const auto angle = [&](size_t a, size_t b) {
    const Eigen::Vector3f& p = cloud.points_W[a];
    const Eigen::Vector3f& q = cloud.points_W[b];
    if (!p.allFinite() || !q.allFinite()) return -1.0;
    return static_cast<double>(std::acos(std::clamp((p - eye).normalized().dot((q - eye).normalized()), -1.0f, 1.0f)));
  };
  for (int r = 0; r + 1 < cloud.height; r += std::max(1, cloud.height / 60)) {
    for (int c = 0; c + 1 < cloud.width; c += std::max(1, cloud.width / 60)) {
      const size_t i = static_cast<size_t>(r) * static_cast<size_t>(cloud.width) + static_cast<size_t>(c);
      if (const double a = angle(i, i + 1); a > 0.0) h.push_back(a);
      if (const double a = angle(i, i + static_cast<size_t>(cloud.width)); a > 0.0) v.push_back(a);
    }
  }
  return {h.empty() ? 0.0 : Quantile(h, 0.5), v.empty() ? 0.0 : Quantile(v, 0.5)};
}

Grid BuildGrid(const WorldCloud& cloud, const std::vector<ConvexPolyhedron>& walls, const DetectorSettings& s,
               DetectionResult& result) {
  // Columns are subsampled to at most max_columns, rows to the same angular step (a tilting
  // laser's rows lie far closer than its beams).
  const int col_step = std::max(1, (cloud.width + s.max_columns - 1) / std::max(1, s.max_columns));
  const auto [h_angle, v_angle] = RayAngles(cloud);
  const int row_step =
      v_angle > 0.0 ? std::max(1, static_cast<int>(std::lround(col_step * h_angle / v_angle))) : col_step;
  Grid g;
  g.eye = cloud.X_WS.p_WB;
  g.angle = std::max(col_step * h_angle, row_step * v_angle);
  g.width = (cloud.width + col_step - 1) / col_step;
  g.height = (cloud.height + row_step - 1) / row_step;
  const size_t cells = static_cast<size_t>(g.width) * static_cast<size_t>(g.height);
  g.p.assign(cells, Eigen::Vector3d::Zero());
  g.valid.assign(cells, 0);
  g.returned.assign(cells, 0);
  g.full_index.assign(cells, -1);
  for (const auto& q : cloud.points_W) result.returns += q.allFinite() ? 1 : 0;
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const int full = r * row_step * cloud.width + c * col_step;
      const Eigen::Vector3f& q = cloud.points_W[static_cast<size_t>(full)];
      const int i = g.at(r, c);
      g.full_index[static_cast<size_t>(i)] = full;
      if (!q.allFinite()) continue;
      g.returned[static_cast<size_t>(i)] = 1;
      const Eigen::Vector3d p = q.cast<double>();
      if (!OutsideWalls(p, walls, s.crop_margin)) continue;
      g.p[static_cast<size_t>(i)] = p;
      g.valid[static_cast<size_t>(i)] = 1;
      ++result.kept;
    }
  }
  return g;
}

void EstimateNormals(Grid& g, const Eigen::Vector3d& eye_W, const DetectorSettings& s) {
  const size_t cells = g.p.size();
  g.n.assign(cells, Eigen::Vector3d::Zero());
  g.curvature.assign(cells, 1.0);
  g.sigma.assign(cells, s.noise_sigma0);
  g.window.assign(cells, 1);
  std::vector<Eigen::Vector3d> near;
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const int i = g.at(r, c);
      if (!g.valid[static_cast<size_t>(i)]) continue;
      const Eigen::Vector3d& p = g.p[static_cast<size_t>(i)];
      const double range = (p - eye_W).norm();
      const double sigma = s.noise_sigma0 + s.noise_sigma2 * range * range;
      const double noise_radius = std::clamp(8.0 * sigma, s.min_normal_radius, s.max_normal_radius);
      // The grid spacing here, from the nearest valid neighbour on the same surface.
      double spacing = std::numeric_limits<double>::infinity();
      for (const auto& [dr, dc] : {std::pair{0, 1}, std::pair{0, -1}, std::pair{1, 0}, std::pair{-1, 0}}) {
        const int rr = r + dr;
        const int cc = c + dc;
        if (rr < 0 || cc < 0 || rr >= g.height || cc >= g.width || !g.valid[static_cast<size_t>(g.at(rr, cc))])
          continue;
        const double d = (g.p[static_cast<size_t>(g.at(rr, cc))] - p).norm();
        if (d < g.Gap(range, s.gap)) spacing = std::min(spacing, d);
      }
      if (!std::isfinite(spacing)) continue;
      // At least the nearest ring of neighbours, however sparse the grid.
      const double radius = std::max(noise_radius, 2.5 * spacing);
      const int k = std::clamp(static_cast<int>(std::ceil(radius / std::max(spacing, 1e-4))), 2, 10);
      const int stride = std::max(1, k / 3);
      const double r2 = radius * radius;
      near.clear();
      for (int dr = -k; dr <= k; dr += stride) {
        for (int dc = -k; dc <= k; dc += stride) {
          const int rr = r + dr;
          const int cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= g.height || cc >= g.width) continue;
          const int j = g.at(rr, cc);
          if (g.valid[static_cast<size_t>(j)] && (g.p[static_cast<size_t>(j)] - p).squaredNorm() < r2) {
            near.push_back(g.p[static_cast<size_t>(j)]);
          }
        }
      }
      if (near.size() < 6) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& q : near) mean += q;
      mean /= static_cast<double>(near.size());
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(Scatter(near, mean));
      Eigen::Vector3d normal = eig.eigenvectors().col(0);
      if (normal.dot(eye_W - p) < 0.0) normal = -normal;
      const double sum = eig.eigenvalues().sum();
      g.n[static_cast<size_t>(i)] = normal;
      g.curvature[static_cast<size_t>(i)] = sum > 0.0 ? eig.eigenvalues()(0) / sum : 0.0;
      g.sigma[static_cast<size_t>(i)] = sigma;
      g.window[static_cast<size_t>(i)] = k;
    }
  }
}

std::vector<int> GrowSurfaces(const Grid& g, const DetectorSettings& s, std::vector<Surface>& surfaces) {
  std::vector<int> label(g.p.size(), -1);
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(g.p.size()); ++i) {
    if (g.valid[static_cast<size_t>(i)] && g.curvature[static_cast<size_t>(i)] <= s.max_curvature) order.push_back(i);
  }
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return g.curvature[static_cast<size_t>(a)] < g.curvature[static_cast<size_t>(b)]; });
  const double cos_smooth = std::cos(s.smooth_angle_deg * kDeg);
  std::deque<int> queue;
  for (const int seed : order) {
    if (label[static_cast<size_t>(seed)] >= 0) continue;
    Surface surface;
    const int id = static_cast<int>(surfaces.size());
    label[static_cast<size_t>(seed)] = id;
    queue.push_back(seed);
    while (!queue.empty()) {
      const int i = queue.front();
      queue.pop_front();
      surface.cells.push_back(i);
      const int r = i / g.width;
      const int c = i % g.width;
      // The next point in each grid direction, across up to two missing returns (dark
      // surfaces such as tire rubber lose many), never across a cropped one (the floor or a
      // wall seen between two objects).
      const std::array<std::pair<int, int>, 4> directions{{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}};
      for (const auto& [dr, dc] : directions) {
        int j = -1;
        for (int k = 1; k <= 3; ++k) {
          const int rr = r + k * dr;
          const int cc = c + k * dc;
          if (rr < 0 || cc < 0 || rr >= g.height || cc >= g.width) break;
          if (g.valid[static_cast<size_t>(g.at(rr, cc))]) {
            j = g.at(rr, cc);
            break;
          }
          if (g.returned[static_cast<size_t>(g.at(rr, cc))]) break;
        }
        if (j < 0) continue;
        const auto uj = static_cast<size_t>(j);
        if (label[uj] >= 0 || g.curvature[uj] > s.max_curvature) continue;
        const Eigen::Vector3d d = g.p[uj] - g.p[static_cast<size_t>(i)];
        // Off the tangent plane: the noise, and the normal's own error over the step.
        const double step =
            std::max(s.step_distance, 3.0 * g.sigma[uj]) + std::sin(s.smooth_angle_deg * kDeg) * d.norm();
        if (d.norm() > g.Gap((g.p[uj] - g.eye).norm(), s.gap) ||
            g.n[uj].dot(g.n[static_cast<size_t>(i)]) < cos_smooth ||
            std::abs(g.n[static_cast<size_t>(i)].dot(d)) > step) {
          continue;
        }
        label[uj] = id;
        queue.push_back(j);
      }
    }
    if (static_cast<int>(surface.cells.size()) < s.min_points) {
      for (const int i : surface.cells) label[static_cast<size_t>(i)] = -2;  // too small: no surface
      continue;
    }
    surfaces.push_back(std::move(surface));
  }
  return label;
}

std::vector<Eigen::Vector3d> Points(const Grid& g, const std::vector<int>& cells) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(cells.size());
  for (const int i : cells) points.push_back(g.p[static_cast<size_t>(i)]);
  return points;
}

// The plane through `points` (least squares): unit normal and centroid, and the rms distance.
struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double rms = 0.0;
};
PlaneFit FitPoints(const std::vector<Eigen::Vector3d>& points) {
  PlaneFit f;
  for (const auto& q : points) f.centroid += q;
  f.centroid /= static_cast<double>(std::max<size_t>(points.size(), 1));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Scatter(points, f.centroid));
  f.normal = eig.eigenvectors().col(0);
  f.rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  return f;
}

void FitPlane(const Grid& g, const Eigen::Vector3d& eye_W, Surface& surface) {
  const PlaneFit plane = FitPoints(Points(g, surface.cells));
  surface.centroid = plane.centroid;
  surface.normal = plane.normal.dot(eye_W - plane.centroid) < 0.0 ? -plane.normal : plane.normal;
  surface.plane_rms = plane.rms;
  // Normals of a plane agree up to noise; those of a curved surface spread across its arc.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const int i : surface.cells) m += g.n[static_cast<size_t>(i)] * g.n[static_cast<size_t>(i)].transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(m / static_cast<double>(surface.cells.size()));
  surface.curved = spread.eigenvalues()(1) > 0.02;
}

// The grid steps within 3 cells, nearest first.
const std::vector<std::pair<int, int>> kHoleSteps = [] {
  std::vector<std::pair<int, int>> steps;
  for (int dr = -3; dr <= 3; ++dr) {
    for (int dc = -3; dc <= 3; ++dc) {
      if (dr != 0 || dc != 0) steps.emplace_back(dr, dc);
    }
  }
  std::sort(steps.begin(), steps.end(), [](const auto& a, const auto& b) {
    return a.first * a.first + a.second * a.second < b.first * b.first + b.second * b.second;
  });
  return steps;
}();

// Noise breaks a face into fragments and leaves its pixels nearest the edges in no surface.
// Each planar surface, largest first, grows again over the pixels that lie on its plane
// (whatever their normal's noise allows) and takes in the coplanar surfaces it reaches, so
// that a face is one surface; a gap in the cloud between two boxes still parts them.
void ExtendPlanes(const Grid& g, const Eigen::Vector3d& eye_W, const DetectorSettings& s, std::vector<int>& label,
                  std::vector<Surface>& surfaces) {
  std::vector<int> order(surfaces.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return surfaces[static_cast<size_t>(a)].cells.size() > surfaces[static_cast<size_t>(b)].cells.size();
  });
  const double cos_loose = std::cos(25.0 * kDeg);
  const double cos_parallel = std::cos(8.0 * kDeg);
  std::deque<int> queue;
  for (const int id : order) {
    Surface& plane = surfaces[static_cast<size_t>(id)];
    if (plane.curved || plane.cells.empty()) continue;
    const double tolerance = std::max(s.step_distance, 3.0 * plane.plane_rms);
    const auto on_plane = [&](const Eigen::Vector3d& p) {
      return std::abs(plane.normal.dot(p - plane.centroid)) < tolerance;
    };
    for (const int i : plane.cells) queue.push_back(i);
    bool grew = false;
    while (!queue.empty()) {
      const int i = queue.front();
      queue.pop_front();
      const int r = i / g.width;
      const int c = i % g.width;
      // Over holes of a few missing returns too (dark surfaces lose many).
      for (const auto& [dr, dc] : kHoleSteps) {
        const int rr = r + dr;
        const int cc = c + dc;
        if (rr < 0 || cc < 0 || rr >= g.height || cc >= g.width) continue;
        const int j = g.at(rr, cc);
        const auto uj = static_cast<size_t>(j);
        if (!g.valid[uj] || label[uj] == id ||
            (g.p[uj] - g.p[static_cast<size_t>(i)]).norm() >
                std::max(std::abs(dr), std::abs(dc)) * g.Gap((g.p[uj] - g.eye).norm(), s.gap) ||
            !on_plane(g.p[uj])) {
          continue;
        }
        const int other = label[uj];
        if (other >= 0) {
          Surface& o = surfaces[static_cast<size_t>(other)];
          if (o.curved || o.normal.dot(plane.normal) < cos_parallel || !on_plane(o.centroid)) continue;
          for (const int k : o.cells) {
            label[static_cast<size_t>(k)] = id;
            plane.cells.push_back(k);
            queue.push_back(k);
          }
          o.cells.clear();
          grew = true;
          continue;
        }
        if (g.n[uj].dot(plane.normal) < cos_loose && g.n[uj] != Eigen::Vector3d::Zero()) continue;
        label[uj] = id;
        plane.cells.push_back(j);
        queue.push_back(j);
        grew = true;
      }
    }
    if (grew) FitPlane(g, eye_W, plane);
  }
}

// A cylinder fitted to a curved surface: axis direction, a point on the axis, radius, rms.
struct CylinderFit {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double rms = std::numeric_limits<double>::infinity();
};

std::optional<CylinderFit> CylinderOf(const Grid& g, const Surface& surface, const DetectorSettings& s);

// A round object's flat cap and its side, blurred into one surface at the rim (a short barrel
// standing, seen from above): when one of SplitAtCrease's two parts is flat, its plane takes
// the points on it whose normals agree with it, and the rest is a side of its own if it is a
// cylinder (CylinderOf). The surface stays whole otherwise.
void SplitOffCap(const Grid& g, const Eigen::Vector3d& eye_W, const DetectorSettings& s, size_t index,
                 const std::array<PlaneFit, 2>& planes, double flat, std::vector<Surface>& surfaces,
                 std::vector<int>& label) {
  const std::vector<int> cells = surfaces[index].cells;
  for (const PlaneFit& plane : planes) {
    if (plane.rms > flat) continue;
    Surface cap, side;
    for (const int i : cells) {
      const bool on_cap = std::abs(plane.normal.dot(g.p[static_cast<size_t>(i)] - plane.centroid)) <= flat &&
                          std::abs(plane.normal.dot(g.n[static_cast<size_t>(i)])) >= std::cos(30.0 * kDeg);
      (on_cap ? cap : side).cells.push_back(i);
    }
    if (cap.cells.size() < static_cast<size_t>(s.min_points) || side.cells.size() < static_cast<size_t>(s.min_points))
      continue;
    FitPlane(g, eye_W, side);
    if (!CylinderOf(g, side, s)) continue;
    FitPlane(g, eye_W, cap);
    cap.curved = false;  // blurred normals at the rim, but planar points
    side.curved = true;
    surfaces[index] = std::move(cap);
    for (const int i : side.cells) label[static_cast<size_t>(i)] = static_cast<int>(surfaces.size());
    surfaces.push_back(std::move(side));
    return;
  }
}

// Two faces of a box whose crease the normals blurred into one smooth surface: the surface
// parted by its normals (two clusters), then each point given to the nearer of the two
// planes. When both parts are planes (rms within max(1 cm, 3σ) of the surface's noise) at
// least 45° apart, the surface becomes the first part and the second is appended (labels
// follow); otherwise SplitOffCap tries a cap and a side.
void SplitAtCrease(const Grid& g, const Eigen::Vector3d& eye_W, const DetectorSettings& s, size_t index,
                   std::vector<Surface>& surfaces, std::vector<int>& label) {
  const std::vector<int> cells = surfaces[index].cells;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const int i : cells) {
    m += g.n[static_cast<size_t>(i)] * g.n[static_cast<size_t>(i)].transpose();
    mean += g.n[static_cast<size_t>(i)];
  }
  mean /= static_cast<double>(cells.size());
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m / static_cast<double>(cells.size()) - mean * mean.transpose())
          .eigenvectors()
          .col(2);
  std::vector<char> side(cells.size());
  for (size_t k = 0; k < cells.size(); ++k) side[k] = (g.n[static_cast<size_t>(cells[k])] - mean).dot(spread) > 0.0;
  std::array<PlaneFit, 2> planes;
  double sigma = 0.0;
  for (const int i : cells) sigma = std::max(sigma, g.sigma[static_cast<size_t>(i)]);
  for (int round = 0; round < 3; ++round) {
    std::array<std::vector<Eigen::Vector3d>, 2> parts;
    for (size_t k = 0; k < cells.size(); ++k) parts[side[k]].push_back(g.p[static_cast<size_t>(cells[k])]);
    if (parts[0].size() < static_cast<size_t>(s.min_points) || parts[1].size() < static_cast<size_t>(s.min_points))
      return;
    for (int j = 0; j < 2; ++j) planes[j] = FitPoints(parts[j]);
    for (size_t k = 0; k < cells.size(); ++k) {
      const Eigen::Vector3d& q = g.p[static_cast<size_t>(cells[k])];
      side[k] = std::abs(planes[1].normal.dot(q - planes[1].centroid)) <
                std::abs(planes[0].normal.dot(q - planes[0].centroid));
    }
  }
  const double flat = std::max(0.01, 3.0 * sigma);
  if (planes[0].rms > flat || planes[1].rms > flat ||
      std::abs(planes[0].normal.dot(planes[1].normal)) > std::cos(45.0 * kDeg)) {
    SplitOffCap(g, eye_W, s, index, planes, flat, surfaces, label);
    return;
  }
  Surface second;
  surfaces[index].cells.clear();
  for (size_t k = 0; k < cells.size(); ++k) (side[k] ? second.cells : surfaces[index].cells).push_back(cells[k]);
  if (surfaces[index].cells.size() < static_cast<size_t>(s.min_points) ||
      second.cells.size() < static_cast<size_t>(s.min_points)) {
    surfaces[index].cells = cells;
    return;
  }
  for (const int i : second.cells) label[static_cast<size_t>(i)] = static_cast<int>(surfaces.size());
  surfaces.push_back(std::move(second));
  for (const size_t j : {index, surfaces.size() - 1}) {
    FitPlane(g, eye_W, surfaces[j]);
    surfaces[j].curved = false;  // blurred normals at the crease, but planar points
  }
}

// The radius (a barrel's middle one) and height of a round shape; none for other shapes.
std::optional<std::pair<double, double>> RoundExtent(const Shape& shape) {
  if (const auto* c = std::get_if<Cylinder>(&shape)) return std::pair{c->radius, c->height};
  if (const auto* b = std::get_if<Barrel>(&shape)) return std::pair{b->mid_radius, b->height};
  return std::nullopt;
}

Eigen::Matrix<double, 3, 2> Perpendiculars(const Eigen::Vector3d& a) {
  const Eigen::Vector3d u = a.unitOrthogonal();
  Eigen::Matrix<double, 3, 2> b;
  b.col(0) = u;
  b.col(1) = a.cross(u);
  return b;
}

// The median angle, across the axis, between a surface's normals and the directions away
// from a cylinder's axis through its points (a barrel's bulge tilts its normals along the
// axis only).
double MedianRadialDeviation(const Grid& g, const Surface& surface, const CylinderFit& f) {
  std::vector<double> angles;
  angles.reserve(surface.cells.size());
  for (const int i : surface.cells) {
    const Eigen::Vector3d d = g.p[static_cast<size_t>(i)] - f.point;
    const Eigen::Vector3d radial = d - f.axis.dot(d) * f.axis;
    const Eigen::Vector3d& n = g.n[static_cast<size_t>(i)];
    const Eigen::Vector3d across = n - f.axis.dot(n) * f.axis;
    angles.push_back(std::atan2(across.cross(radial).norm(), std::abs(across.dot(radial))));
  }
  return Quantile(angles, 0.5);
}

double CylinderRms(const std::vector<Eigen::Vector3d>& points, const CylinderFit& f) {
  double sum = 0.0;
  for (const auto& q : points) {
    const Eigen::Vector3d d = q - f.point;
    const double e = (d - f.axis.dot(d) * f.axis).norm() - f.radius;
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(std::max<size_t>(points.size(), 1)));
}

std::optional<CylinderFit> FitCylinder(const Grid& g, const Surface& surface) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const int i : surface.cells) m += g.n[static_cast<size_t>(i)] * g.n[static_cast<size_t>(i)].transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  CylinderFit fit;
  fit.axis = eig.eigenvectors().col(0);
  // At most 1500 points for the fit, evenly through the surface.
  std::vector<Eigen::Vector3d> points;
  const size_t stride = std::max<size_t>(1, surface.cells.size() / 1500);
  for (size_t k = 0; k < surface.cells.size(); k += stride)
    points.push_back(g.p[static_cast<size_t>(surface.cells[k])]);
  // Algebraic circle fit in the plane across the axis: u² + v² + D u + E v + F = 0.
  const auto b = Perpendiculars(fit.axis);
  Eigen::MatrixXd a(points.size(), 3);
  Eigen::VectorXd rhs(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d uv = b.transpose() * (points[k] - surface.centroid);
    a.row(static_cast<Eigen::Index>(k)) << uv.x(), uv.y(), 1.0;
    rhs(static_cast<Eigen::Index>(k)) = -uv.squaredNorm();
  }
  const Eigen::Vector3d def = a.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector2d centre(-def(0) / 2.0, -def(1) / 2.0);
  const double r2 = centre.squaredNorm() - def(2);
  if (!(r2 > 0.0) || !def.allFinite()) return std::nullopt;
  fit.point = surface.centroid + b * centre;
  fit.radius = std::sqrt(r2);
  // Gauss-Newton on the geometric distance, over the axis' tilt (2), its offset (2) and the radius.
  for (int iteration = 0; iteration < 10; ++iteration) {
    const auto basis = Perpendiculars(fit.axis);
    const auto residuals = [&](const Eigen::Matrix<double, 5, 1>& x) {
      CylinderFit f = fit;
      f.axis = (fit.axis + basis * x.head<2>()).normalized();
      f.point = fit.point + basis * x.segment<2>(2);
      f.radius = fit.radius + x(4);
      Eigen::VectorXd e(points.size());
      for (size_t k = 0; k < points.size(); ++k) {
        const Eigen::Vector3d d = points[k] - f.point;
        e(static_cast<Eigen::Index>(k)) = (d - f.axis.dot(d) * f.axis).norm() - f.radius;
      }
      return e;
    };
    const Eigen::Matrix<double, 5, 1> zero = Eigen::Matrix<double, 5, 1>::Zero();
    const Eigen::VectorXd e0 = residuals(zero);
    Eigen::MatrixXd jac(points.size(), 5);
    for (int p = 0; p < 5; ++p) {
      Eigen::Matrix<double, 5, 1> h = zero;
      h(p) = 1e-5;
      jac.col(p) = (residuals(h) - e0) / 1e-5;
    }
    const Eigen::Matrix<double, 5, 5> jtj = jac.transpose() * jac + 1e-9 * Eigen::Matrix<double, 5, 5>::Identity();
    const Eigen::Matrix<double, 5, 1> dx = -jtj.ldlt().solve(jac.transpose() * e0);
    if (!dx.allFinite()) break;
    fit.axis = (fit.axis + basis * dx.head<2>()).normalized();
    fit.point += basis * dx.segment<2>(2);
    fit.radius += dx(4);
    if (dx.norm() < 1e-6) break;
  }
  fit.rms = CylinderRms(points, fit);
  if (!(fit.radius > 0.0) || !std::isfinite(fit.rms)) return std::nullopt;
  return fit;
}

// A barrel's bulge (core/geometry: two frustums from the middle ring to the end rings): the
// points' distance from the axis falls linearly with their distance along it from the middle,
// r = r_mid − slope·|t − t_mid| (t along the axis, absolute). Fitted by least squares for
// each t_mid on a grid through the seen span; none when the seen surface does not reach to
// both sides of the middle, or the bulge is within the noise.
struct BulgeFit {
  double t_mid = 0.0;
  double r_mid = 0.0;
  double slope = 0.0;
};
std::optional<BulgeFit> FitBulge(const std::vector<Eigen::Vector3d>& points, const CylinderFit& f, double lo,
                                 double hi) {
  std::vector<std::pair<double, double>> tr;  // (t, r)
  tr.reserve(points.size());
  for (const auto& q : points) {
    const Eigen::Vector3d d = q - f.point;
    tr.emplace_back(f.axis.dot(q), (d - f.axis.dot(d) * f.axis).norm());
  }
  BulgeFit best;
  double best_rms = std::numeric_limits<double>::infinity();
  constexpr int kSteps = 40;
  for (int k = 1; k < kSteps; ++k) {
    const double t_mid = lo + (hi - lo) * k / kSteps;
    // r = r_mid − slope·u with u = |t − t_mid|: a line in u.
    double su = 0, suu = 0, sr = 0, sur = 0;
    for (const auto& [t, r] : tr) {
      const double u = std::abs(t - t_mid);
      su += u;
      suu += u * u;
      sr += r;
      sur += u * r;
    }
    const double n = static_cast<double>(tr.size());
    const double det = n * suu - su * su;
    if (!(det > 0.0)) continue;
    const double slope = -(n * sur - su * sr) / det;
    const double r_mid = (sr + slope * su) / n;
    double sum = 0.0;
    for (const auto& [t, r] : tr) {
      const double e = r - (r_mid - slope * std::abs(t - t_mid));
      sum += e * e;
    }
    const double rms = std::sqrt(sum / n);
    if (rms < best_rms) {
      best_rms = rms;
      best = {t_mid, r_mid, slope};
    }
  }
  // The middle inside the seen span, not at its ends (a cone is no barrel), and a bulge over
  // the seen half-span well above the residual, which it must lower.
  const double half = std::min(best.t_mid - lo, hi - best.t_mid);
  if (!std::isfinite(best_rms) || half < 0.2 * (hi - lo) || best.slope <= 0.0 ||
      best.slope * std::max(best.t_mid - lo, hi - best.t_mid) < std::max(0.01, 3.0 * best_rms) ||
      best_rms > 0.8 * f.rms)
    return std::nullopt;
  return best;
}

// The cylinder of a curved surface, when it is one: a fit of at most max_radius, much closer
// to the points than their plane, with normals that point away from its axis.
std::optional<CylinderFit> CylinderOf(const Grid& g, const Surface& surface, const DetectorSettings& s) {
  auto fit = FitCylinder(g, surface);
  if (!fit || fit->radius > s.max_radius || fit->rms > std::max(0.01, 0.8 * surface.plane_rms)) return std::nullopt;
  const double bound = fit->radius < s.thin_radius ? s.max_radial_deviation_thin_deg : s.max_radial_deviation_deg;
  if (MedianRadialDeviation(g, surface, *fit) > bound * kDeg) return std::nullopt;
  return fit;
}

// The rotation that best maps the body axes e_k onto the face normals n_k (weights w_k).
Eigen::Matrix3d AxesFromNormals(const std::vector<std::pair<int, Eigen::Vector3d>>& axis_normals,
                                const std::vector<double>& weights) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < axis_normals.size(); ++k) {
    m += weights[k] * axis_normals[k].second * Eigen::Vector3d::Unit(axis_normals[k].first).transpose();
  }
  if (axis_normals.size() == 2) {
    // The third axis follows from the two seen.
    const int a = axis_normals[0].first;
    const int b = axis_normals[1].first;
    const int c = 3 - a - b;
    Eigen::Vector3d third = axis_normals[0].second.cross(axis_normals[1].second);
    // e_a × e_b = ±e_c: keep the frame right-handed.
    if (Eigen::Vector3d::Unit(a).cross(Eigen::Vector3d::Unit(b)).dot(Eigen::Vector3d::Unit(c)) < 0) third = -third;
    m += std::min(weights[0], weights[1]) * third.normalized() * Eigen::Vector3d::Unit(c).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// A planar face's outline in its plane: the 2D convex hull of its points and its
// minimum-area bounding rectangle (rotating calipers).
struct Outline {
  Eigen::Matrix<double, 3, 2> basis;  // in-plane axes the 2D points are taken along
  std::vector<Eigen::Vector2d> hull;
  double hull_area = 0.0;
  double rectangle_area = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();  // the rectangle's sides
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
};

Outline FaceOutline(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal) {
  Outline o;
  o.basis = Perpendiculars(normal);
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(points.size());
  for (const auto& q : points) uv.push_back(o.basis.transpose() * q);
  std::sort(uv.begin(), uv.end(),
            [](const auto& x, const auto& y) { return x.x() < y.x() || (x.x() == y.x() && x.y() < y.y()); });
  const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<Eigen::Vector2d>& hull = o.hull;
  hull.resize(2 * uv.size());
  size_t h = 0;
  for (size_t i = 0; i < uv.size(); ++i) {
    while (h >= 2 && cross(hull[h - 2], hull[h - 1], uv[i]) <= 0) --h;
    hull[h++] = uv[i];
  }
  for (size_t i = uv.size() - 1, t = h + 1; i-- > 0;) {
    while (h >= t && cross(hull[h - 2], hull[h - 1], uv[i]) <= 0) --h;
    hull[h++] = uv[i];
  }
  hull.resize(h > 1 ? h - 1 : h);
  for (size_t i = 0; i + 2 < hull.size() + 1 && hull.size() >= 3; ++i) {
    o.hull_area += 0.5 * cross(hull[0], hull[i], hull[(i + 1) % hull.size()]);
  }
  Eigen::Vector2d best_dir(1.0, 0.0);
  o.rectangle_area = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() < 1e-6) continue;
    const Eigen::Vector2d d = edge.normalized();
    const Eigen::Vector2d e(-d.y(), d.x());
    double lo_d = 1e300, hi_d = -1e300, lo_e = 1e300, hi_e = -1e300;
    for (const auto& q : hull) {
      lo_d = std::min(lo_d, d.dot(q));
      hi_d = std::max(hi_d, d.dot(q));
      lo_e = std::min(lo_e, e.dot(q));
      hi_e = std::max(hi_e, e.dot(q));
    }
    const double area = (hi_d - lo_d) * (hi_e - lo_e);
    if (area < o.rectangle_area) {
      o.rectangle_area = area;
      best_dir = d;
    }
  }
  o.u = o.basis * best_dir;
  o.v = normal.cross(o.u);
  return o;
}

// The circle of a disk-shaped face: its hull fills π/4 of the bounding rectangle, its
// vertices lie on one circle and no more than 2 % of its points lie beyond it (a square
// face has a fifth of its points in the corners). Centre (in the outline's 2D frame) and radius.
std::optional<std::pair<Eigen::Vector2d, double>> DiskOf(const Outline& o, const std::vector<Eigen::Vector3d>& points) {
  if (o.hull.size() < 8 || !(o.rectangle_area > 0.0)) return std::nullopt;
  const double fill = o.hull_area / o.rectangle_area;
  if (fill < 0.70 || fill > 0.86) return std::nullopt;
  Eigen::MatrixXd a(o.hull.size(), 3);
  Eigen::VectorXd rhs(o.hull.size());
  for (size_t k = 0; k < o.hull.size(); ++k) {
    a.row(static_cast<Eigen::Index>(k)) << o.hull[k].x(), o.hull[k].y(), 1.0;
    rhs(static_cast<Eigen::Index>(k)) = -o.hull[k].squaredNorm();
  }
  const Eigen::Vector3d def = a.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector2d centre(-def(0) / 2.0, -def(1) / 2.0);
  const double r2 = centre.squaredNorm() - def(2);
  if (!(r2 > 0.0)) return std::nullopt;
  const double radius = std::sqrt(r2);
  double sum = 0.0;
  for (const auto& q : o.hull) sum += std::pow((q - centre).norm() - radius, 2);
  if (std::sqrt(sum / static_cast<double>(o.hull.size())) > 0.08 * radius) return std::nullopt;
  int beyond = 0;
  for (const auto& q : points) beyond += (o.basis.transpose() * q - centre).norm() > 1.05 * radius ? 1 : 0;
  if (beyond > 0.02 * static_cast<double>(points.size())) return std::nullopt;
  return std::pair{centre, radius};
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[static_cast<size_t>(x)] != x)
      x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  }
};

PoseCovariance CovarianceInFrame(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& sigma_t_B,
                                 const Eigen::Vector3d& sigma_r_B) {
  const Eigen::Matrix3d t = R_WB * sigma_t_B.cwiseProduct(sigma_t_B).asDiagonal() * R_WB.transpose();
  const Eigen::Matrix3d r = R_WB * sigma_r_B.cwiseProduct(sigma_r_B).asDiagonal() * R_WB.transpose();
  PoseCovariance cov{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      cov[static_cast<size_t>(6 * i + j)] = t(i, j);
      cov[static_cast<size_t>(6 * (i + 3) + j + 3)] = r(i, j);
    }
  }
  return cov;
}

Eigen::Quaterniond ToQuaternion(const Eigen::Matrix3d& r) { return Eigen::Quaterniond(r).normalized(); }

void AddIndices(const Grid& g, const Surface& surface, DetectedObject& object) {
  for (const int i : surface.cells) object.cloud_index.push_back(g.full_index[static_cast<size_t>(i)]);
  object.points += static_cast<int>(surface.cells.size());
}

// Free space: grid points the sensor saw through the box, more than 2 cm beyond where its
// ray would enter the box (shrunk by 2 cm). A box that is really there hides what lies behind it.
int FreeSpaceViolations(const Grid& g, const Eigen::Matrix3d& R, const Eigen::Vector3d& centre_W,
                        const Eigen::Vector3d& size) {
  constexpr double kMargin = 0.02;
  const Eigen::Vector3d half = (size / 2.0 - Eigen::Vector3d::Constant(kMargin)).cwiseMax(1e-3);
  const Eigen::Vector3d to_centre = centre_W - g.eye;
  const double distance = to_centre.norm();
  if (distance <= half.norm()) return 0;
  const double cos_cone = std::cos(std::asin(std::min(1.0, half.norm() / distance)));
  const Eigen::Vector3d axis = to_centre / distance;
  const Eigen::Vector3d o_B = R.transpose() * (g.eye - centre_W);
  int violations = 0;
  for (size_t i = 0; i < g.p.size(); ++i) {
    if (!g.valid[i]) continue;
    const Eigen::Vector3d d = g.p[i] - g.eye;
    const double length = d.norm();
    if (length < distance - half.norm() || d.dot(axis) < cos_cone * length) continue;
    const Eigen::Vector3d d_B = R.transpose() * d;
    double enter = 0.0;
    double leave = 1.0;
    for (int k = 0; k < 3 && enter <= leave; ++k) {
      if (std::abs(d_B(k)) < 1e-12) {
        if (std::abs(o_B(k)) > half(k)) leave = -1.0;
        continue;
      }
      double t0 = (-half(k) - o_B(k)) / d_B(k);
      double t1 = (half(k) - o_B(k)) / d_B(k);
      if (t0 > t1) std::swap(t0, t1);
      enter = std::max(enter, t0);
      leave = std::min(leave, t1);
    }
    if (enter <= leave && (1.0 - enter) * length > kMargin) ++violations;
  }
  return violations;
}

// A box from a group of mutually perpendicular faces (each assigned a body axis).
std::vector<DetectedObject> FitBox(const Grid& g, const std::vector<Surface>& surfaces, const std::vector<int>& faces,
                                   const DetectorSettings& s) {
  // Axes: faces sorted by size, the largest on x, the next on y, then z.
  std::vector<int> sorted = faces;
  std::sort(sorted.begin(), sorted.end(), [&](int a, int b) {
    return surfaces[static_cast<size_t>(a)].cells.size() > surfaces[static_cast<size_t>(b)].cells.size();
  });
  std::vector<std::pair<int, Eigen::Vector3d>> axis_normals;
  std::vector<double> weights;
  for (size_t k = 0; k < sorted.size() && k < 3; ++k) {
    axis_normals.emplace_back(static_cast<int>(k), surfaces[static_cast<size_t>(sorted[k])].normal);
    weights.push_back(static_cast<double>(surfaces[static_cast<size_t>(sorted[k])].cells.size()));
  }
  std::vector<Eigen::Vector3d> all;
  for (const int f : sorted) {
    const auto q = Points(g, surfaces[static_cast<size_t>(f)].cells);
    all.insert(all.end(), q.begin(), q.end());
  }
  Eigen::Matrix3d R;
  if (axis_normals.size() == 1) {
    const Eigen::Vector3d n = axis_normals[0].second;
    const Outline outline = FaceOutline(all, n);
    R.col(0) = n;
    R.col(1) = outline.u;
    R.col(2) = outline.v;
  } else {
    R = AxesFromNormals(axis_normals, weights);
  }
  // Per axis: the face's plane (the box's side towards the sensor) and how far the box spans.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::array<bool, 3> has_face{false, false, false};
  std::array<bool, 3> known{true, true, true};
  std::array<double, 3> face_at{0.0, 0.0, 0.0};
  std::array<double, 3> sign{1.0, 1.0, 1.0};
  for (size_t k = 0; k < axis_normals.size(); ++k) {
    const int axis = axis_normals[k].first;
    has_face[static_cast<size_t>(axis)] = true;
    sign[static_cast<size_t>(axis)] = R.col(axis).dot(axis_normals[k].second) >= 0.0 ? 1.0 : -1.0;
    face_at[static_cast<size_t>(axis)] = R.col(axis).dot(surfaces[static_cast<size_t>(sorted[k])].centroid);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const auto ua = static_cast<size_t>(axis);
    if (!has_face[ua]) {
      const auto [lo, hi] = Span(all, R.col(axis));
      size(axis) = hi - lo;
      centre(axis) = (lo + hi) / 2.0;
      continue;
    }
    // The other faces' points reach from this face to the far side.
    std::vector<Eigen::Vector3d> others;
    for (size_t k = 0; k < sorted.size() && k < 3; ++k) {
      if (axis_normals[k].first == axis) continue;
      const auto q = Points(g, surfaces[static_cast<size_t>(sorted[k])].cells);
      others.insert(others.end(), q.begin(), q.end());
    }
    if (others.empty()) {
      known[ua] = false;
      size(axis) = s.unseen_depth;
    } else {
      const auto [lo, hi] = Span(others, R.col(axis));
      size(axis) = sign[ua] > 0 ? face_at[ua] - lo : hi - face_at[ua];
    }
    centre(axis) = face_at[ua] - sign[ua] * size(axis) / 2.0;
  }
  // A lone face narrower than min_face_extent is too little to place a box by.
  if (axis_normals.size() == 1 && std::min(size(1), size(2)) < s.min_face_extent) return {};
  // The catalogue: the entry and axis order nearest the measured sizes, and how many of it
  // the span along each face-less axis holds (identical boxes side by side look like one).
  bool from_catalogue = false;
  Eigen::Vector3i count(1, 1, 1);
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d measured = size;
  for (const auto& entry : s.catalogue) {
    const auto* box = std::get_if<Box>(&entry);
    if (box == nullptr) continue;
    std::array<int, 3> perm{0, 1, 2};
    do {
      const Eigen::Vector3d e(box->size(perm[0]), box->size(perm[1]), box->size(perm[2]));
      double cost = 0.0;
      Eigen::Vector3i n(1, 1, 1);
      bool ok = true;
      for (int axis = 0; axis < 3 && ok; ++axis) {
        const auto ua = static_cast<size_t>(axis);
        if (!known[ua]) continue;
        n(axis) = std::max(1, static_cast<int>(std::lround(measured(axis) / e(axis))));
        // A span may fall short of the entry where something in front hides the object's
        // far side, never reach beyond it.
        const double d = measured(axis) - n(axis) * e(axis);
        const double tolerance = s.catalogue_tolerance * n(axis);
        ok = d <= tolerance;
        cost += d >= -tolerance ? std::abs(d) : tolerance + 0.5 * (-d - tolerance);
      }
      if (ok && cost < best) {
        best = cost;
        size = e;
        count = n;
        from_catalogue = true;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  if (from_catalogue) {
    for (int axis = 0; axis < 3; ++axis) {
      const auto ua = static_cast<size_t>(axis);
      if (has_face[ua]) centre(axis) = face_at[ua] - sign[ua] * size(axis) * count(axis) / 2.0;
      known[ua] = true;
    }
    // A span shorter than the entry: something hides one end. Of the placements flush with
    // either end or centred, the one the sensor did not see through.
    for (int axis = 0; axis < 3; ++axis) {
      const double shortfall = size(axis) * count(axis) - measured(axis);
      if (has_face[static_cast<size_t>(axis)] || shortfall < 0.01) continue;
      const Eigen::Vector3d block = size.cwiseProduct(count.cast<double>());
      double best_centre = centre(axis);
      int fewest = std::numeric_limits<int>::max();
      for (const double shift : {0.0, -shortfall / 2.0, shortfall / 2.0}) {
        Eigen::Vector3d c = centre;
        c(axis) += shift;
        const int violations = FreeSpaceViolations(g, R, R * c, block);
        if (violations < fewest) {
          fewest = violations;
          best_centre = c(axis);
        }
      }
      centre(axis) = best_centre;
    }
  }
  std::vector<DetectedObject> boxes;
  const Eigen::Vector3d extent = size.cwiseProduct(count.cast<double>());
  for (int i = 0; i < count(0); ++i) {
    for (int j = 0; j < count(1); ++j) {
      for (int k = 0; k < count(2); ++k) {
        Eigen::Vector3d c_B = centre;
        const Eigen::Vector3i ijk(i, j, k);
        for (int axis = 0; axis < 3; ++axis) {
          if (count(axis) > 1) c_B(axis) = centre(axis) - extent(axis) / 2.0 + (ijk(axis) + 0.5) * size(axis);
        }
        DetectedObject box;
        box.shape = Box{size};
        box.pose.p_WB = R * c_B;
        box.pose.q_WB = ToQuaternion(R);
        box.faces = static_cast<int>(axis_normals.size());
        box.from_catalogue = from_catalogue;
        double rms = 0.0;
        for (const int f : sorted) rms = std::max(rms, surfaces[static_cast<size_t>(f)].plane_rms);
        Eigen::Vector3d sigma_t = Eigen::Vector3d::Constant(0.005 + rms);
        for (int axis = 0; axis < 3; ++axis) {
          if (!known[static_cast<size_t>(axis)]) sigma_t(axis) = s.unseen_depth / 2.0;
        }
        const double sigma_r = (box.faces >= 2 ? 1.0 : 2.0) * kDeg;
        box.pose_covariance = CovarianceInFrame(R, sigma_t, Eigen::Vector3d::Constant(sigma_r));
        const bool all_known = known[0] && known[1] && known[2];
        box.confidence = std::clamp(0.4 + 0.2 * box.faces + (all_known ? 0.0 : -0.3), 0.0, 1.0);
        for (const int f : sorted) {
          // The grid points of a split face go to the box whose slab they lie in.
          for (const int cell : surfaces[static_cast<size_t>(f)].cells) {
            const Eigen::Vector3d q_B = R.transpose() * g.p[static_cast<size_t>(cell)] - c_B;
            bool inside = true;
            for (int axis = 0; axis < 3; ++axis) {
              if (count(axis) > 1 && std::abs(q_B(axis)) > size(axis) / 2.0) inside = false;
            }
            if (!inside) continue;
            box.cloud_index.push_back(g.full_index[static_cast<size_t>(cell)]);
            ++box.points;
          }
        }
        boxes.push_back(std::move(box));
      }
    }
  }
  return boxes;
}

// The crop hides the last crop_margin of an object that touches the container: a box face
// or cylinder end that stops short of a wall parallel to it, by no more than the margin
// (and a centimetre of noise), is taken to reach it.
void ReachCroppedWalls(const std::vector<ConvexPolyhedron>& walls, const DetectorSettings& s, DetectedObject& object) {
  const Eigen::Matrix3d R = object.pose.q_WB.toRotationMatrix();
  Eigen::Vector3d half;
  std::array<bool, 3> may_grow{true, true, true};
  if (auto* box = std::get_if<Box>(&object.shape)) {
    half = box->size / 2.0;
  } else if (auto* cylinder = std::get_if<Cylinder>(&object.shape)) {
    half = Eigen::Vector3d(cylinder->radius, cylinder->radius, cylinder->height / 2.0);
    may_grow = {false, false, true};
  } else {
    return;
  }
  for (const auto& wall : walls) {
    for (const auto& face : wall.faces()) {
      for (int axis = 0; axis < 3; ++axis) {
        if (!may_grow[static_cast<size_t>(axis)]) continue;
        const double along = face.n_W.dot(R.col(axis));
        if (std::abs(along) < std::cos(10.0 * kDeg)) continue;
        // The object's side facing this wall face, and its gap to the face's plane.
        const Eigen::Vector3d towards = -(along > 0 ? 1.0 : -1.0) * R.col(axis);
        const Eigen::Vector3d side = object.pose.p_WB + half(axis) * towards;
        const double gap = face.n_W.dot(side) - face.offset;
        if (gap <= 0.0 || gap > s.crop_margin + 0.01) continue;
        // Only where the side lies over the face, not beside the wall.
        const Eigen::Vector3d foot = side - gap * face.n_W;
        double outside = -std::numeric_limits<double>::infinity();
        for (const auto& f : wall.faces()) outside = std::max(outside, f.n_W.dot(foot) - f.offset);
        if (outside > 1e-3) continue;
        half(axis) += gap / 2.0;
        object.pose.p_WB += gap / 2.0 * towards;
      }
    }
  }
  if (auto* box = std::get_if<Box>(&object.shape)) {
    box->size = 2.0 * half;
  } else if (auto* cylinder = std::get_if<Cylinder>(&object.shape)) {
    cylinder->height = 2.0 * half(2);
  }
}

// A dark or partly hidden round surface breaks into fragments, each fitted as a cylinder of
// its own. Cylinders with parallel axes (within 15°) on one line (each axis within half the
// larger radius of the other's) and radii within 30 % are one: the one with more points
// keeps its axis and takes the radius weighted by points and the union of the lengths.
void MergeCylinderFragments(std::vector<DetectedObject>& objects) {
  const auto axis_of = [](const DetectedObject& o) { return o.pose.q_WB.toRotationMatrix().col(2).eval(); };
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t a = 0; a < objects.size() && !merged; ++a) {
      auto* ca = std::get_if<Cylinder>(&objects[a].shape);
      if (ca == nullptr) continue;
      for (size_t b = 0; b < objects.size() && !merged; ++b) {
        auto* cb = std::get_if<Cylinder>(&objects[b].shape);
        if (b == a || cb == nullptr || objects[b].points > objects[a].points) continue;
        const Eigen::Vector3d axis = axis_of(objects[a]);
        if (std::abs(axis.dot(axis_of(objects[b]))) < std::cos(15.0 * kDeg)) continue;
        const double r = std::max(ca->radius, cb->radius);
        if (std::abs(ca->radius - cb->radius) > 0.3 * r) continue;
        const Eigen::Vector3d d = objects[b].pose.p_WB - objects[a].pose.p_WB;
        if ((d - axis.dot(d) * axis).norm() > 0.5 * r) continue;
        // The union of the two along a's axis.
        const double ta = axis.dot(objects[a].pose.p_WB);
        const double tb = axis.dot(objects[b].pose.p_WB);
        const double lo = std::min(ta - ca->height / 2.0, tb - cb->height / 2.0);
        const double hi = std::max(ta + ca->height / 2.0, tb + cb->height / 2.0);
        const double wa = objects[a].points;
        const double wb = objects[b].points;
        if (!objects[a].from_catalogue) {
          ca->radius = (wa * ca->radius + wb * cb->radius) / (wa + wb);
          ca->height = hi - lo;
          objects[a].pose.p_WB += ((lo + hi) / 2.0 - ta) * axis;
        }
        objects[a].faces = std::max(objects[a].faces, objects[b].faces);
        objects[a].points += objects[b].points;
        objects[a].cloud_index.insert(objects[a].cloud_index.end(), objects[b].cloud_index.begin(),
                                      objects[b].cloud_index.end());
        objects.erase(objects.begin() + static_cast<std::ptrdiff_t>(b));
        merged = true;
      }
    }
  }
}

}  // namespace

SceneObject ToSceneObject(const DetectedObject& detected, std::string id) {
  SceneObject o;
  o.id = std::move(id);
  o.shape = detected.shape;
  o.pose = detected.pose;
  o.pose_covariance = detected.pose_covariance;
  return o;
}

std::vector<Shape> DefaultCatalogue() { return {Box{{0.59, 0.57, 0.55}}, Cylinder{0.316, 0.205, 36}}; }

WorldCloud CloudToWorld(const std::vector<Eigen::Vector3f>& points_S, int width, int height, const Pose& X_WS) {
  if (width <= 0 || height <= 0 || points_S.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    throw InputError(fmt::format("cloud of {} points is not {} × {}", points_S.size(), width, height));
  }
  WorldCloud cloud{width, height, {}, X_WS};
  const Eigen::Isometry3f X = X_WS.ToIsometry().cast<float>();
  cloud.points_W.reserve(points_S.size());
  for (const auto& p : points_S) cloud.points_W.push_back(p.allFinite() ? Eigen::Vector3f(X * p) : p);
  return cloud;
}

void CheckCloud(const WorldCloud& cloud) {
  if (cloud.width <= 0 || cloud.height <= 0 ||
      cloud.points_W.size() != static_cast<size_t>(cloud.width) * static_cast<size_t>(cloud.height)) {
    throw InputError(
        fmt::format("cloud of {} points is not {} × {}", cloud.points_W.size(), cloud.width, cloud.height));
  }
  if (!cloud.X_WS.p_WB.allFinite() || !cloud.X_WS.q_WB.coeffs().allFinite()) {
    throw InputError("cloud viewpoint is not finite");
  }
}

bool OutsideWalls(const Eigen::Vector3d& p, const std::vector<ConvexPolyhedron>& walls, double margin) {
  for (const auto& wall : walls) {
    double outside = -std::numeric_limits<double>::infinity();
    for (const auto& face : wall.faces()) outside = std::max(outside, face.n_W.dot(p) - face.offset);
    if (outside < margin) return false;
  }
  return true;
}

std::vector<ConvexPolyhedron> ContainerWalls(const std::vector<SceneObject>& container) {
  std::vector<ConvexPolyhedron> walls;
  for (const auto& object : container) {
    if (object.is_static) walls.push_back(ConvexPolyhedron::FromShape(object.shape, object.pose));
  }
  return walls;
}

std::vector<Eigen::Vector3d> PointsInsideContainer(const WorldCloud& cloud, const std::vector<ConvexPolyhedron>& walls,
                                                   double margin, double noise_sigma0, double noise_sigma2) {
  std::vector<Eigen::Vector3d> inside;
  for (const auto& q : cloud.points_W) {
    if (!q.allFinite()) continue;
    const Eigen::Vector3d p = q.cast<double>();
    const double r2 = (p - cloud.X_WS.p_WB).squaredNorm();
    if (OutsideWalls(p, walls, std::max(margin, 3.0 * (noise_sigma0 + noise_sigma2 * r2)))) inside.push_back(p);
  }
  return inside;
}

DetectionResult DetectObjects(const WorldCloud& cloud, const std::vector<SceneObject>& container,
                              const DetectorSettings& settings) {
  CheckCloud(cloud);
  DetectionResult result;
  const Eigen::Vector3d eye = cloud.X_WS.p_WB;
  const std::vector<ConvexPolyhedron> walls = ContainerWalls(container);
  Grid g = BuildGrid(cloud, walls, settings, result);
  EstimateNormals(g, eye, settings);
  std::vector<Surface> surfaces;
  std::vector<int> label = GrowSurfaces(g, settings, surfaces);
  for (auto& surface : surfaces) FitPlane(g, eye, surface);
  // A curved surface that is no cylinder may be two faces of a box: split, their parts join
  // the coplanar surfaces next to them. By index: a split appends its second part.
  for (size_t k = 0; k < surfaces.size(); ++k) {
    if (surfaces[k].curved && !CylinderOf(g, surfaces[k], settings))
      SplitAtCrease(g, eye, settings, k, surfaces, label);
  }
  ExtendPlanes(g, eye, settings, label, surfaces);
  result.surfaces = 0;
  for (const auto& surface : surfaces) result.surfaces += surface.cells.empty() ? 0 : 1;

  // Curved surfaces: cylinders, with the planar caps that close them.
  // Fitted again: a planar surface that ExtendPlanes grew may have turned curved.
  for (auto& side : surfaces) {
    if (!side.curved) continue;
    const auto fit = CylinderOf(g, side, settings);
    if (!fit) continue;
    side.used = true;
    DetectedObject object;
    AddIndices(g, side, object);
    const auto points = Points(g, side.cells);
    const auto [seen_lo, seen_hi] = Span(points, fit->axis);
    double lo = seen_lo, hi = seen_hi;  // the caps found extend them
    int caps = 0;
    for (auto& cap : surfaces) {
      if (cap.used || cap.curved || cap.cells.empty() || std::abs(cap.normal.dot(fit->axis)) < std::cos(15.0 * kDeg))
        continue;
      const Eigen::Vector3d d = cap.centroid - fit->point;
      if ((d - fit->axis.dot(d) * fit->axis).norm() > fit->radius) continue;
      const double t = fit->axis.dot(cap.centroid);
      if (std::abs(t - lo) < 0.05) {
        lo = t;
      } else if (std::abs(t - hi) < 0.05) {
        hi = t;
      } else {
        continue;
      }
      cap.used = true;
      ++caps;
      AddIndices(g, cap, object);
    }
    double radius = fit->radius;
    double height = hi - lo;
    for (const auto& entry : settings.catalogue) {
      const auto* c = std::get_if<Cylinder>(&entry);
      if (c != nullptr && std::abs(c->radius - radius) < settings.catalogue_tolerance &&
          std::abs(c->height - height) < settings.catalogue_tolerance) {
        radius = c->radius;
        height = c->height;
        object.from_catalogue = true;
      }
    }
    double axis_mid = (lo + hi) / 2.0;
    object.shape = Cylinder{radius, height, 36};
    // A bulge makes it a barrel, whose middle ring also places it along its axis when a cap
    // is hidden: the seen end farthest from the middle is taken for an end.
    if (const auto bulge = object.from_catalogue ? std::nullopt : FitBulge(points, *fit, seen_lo, seen_hi)) {
      const double mid = caps < 2 ? bulge->t_mid : axis_mid;
      const double length = caps < 2 ? 2.0 * std::max(mid - lo, hi - mid) : height;
      const double end_radius = bulge->r_mid - bulge->slope * length / 2.0;
      if (end_radius >= 0.5 * bulge->r_mid) {
        axis_mid = mid;
        height = length;
        object.shape = Barrel{end_radius, bulge->r_mid, length, 36};
      }
    }
    const Eigen::Vector3d centre = fit->point + (axis_mid - fit->axis.dot(fit->point)) * fit->axis;
    Eigen::Matrix3d R;
    R.col(2) = fit->axis;
    R.col(0) = fit->axis.unitOrthogonal();
    R.col(1) = R.col(2).cross(R.col(0));
    object.pose.p_WB = centre;
    object.pose.q_WB = ToQuaternion(R);
    object.faces = 1 + caps;
    const double sigma_axis = caps > 0 ? 0.005 + fit->rms : 0.02 + fit->rms;
    const double tilt = std::atan2(fit->rms + 0.005, std::max(height, 0.05)) + 1.0 * kDeg;
    object.pose_covariance = CovarianceInFrame(R, Eigen::Vector3d(0.005 + fit->rms, 0.005 + fit->rms, sigma_axis),
                                               Eigen::Vector3d(tilt, tilt, 1.0 * kDeg));
    object.confidence = std::clamp(0.6 + 0.2 * caps, 0.0, 1.0);
    result.objects.push_back(std::move(object));
  }

  MergeCylinderFragments(result.objects);
  const size_t cylinders = result.objects.size();

  // Planes: faces of one box meet at a convex crease, perpendicular, each lying on the
  // other's plane where they meet.
  const int count = static_cast<int>(surfaces.size());
  std::vector<int> crease(static_cast<size_t>(count) * static_cast<size_t>(count), 0);
  // Normals blur across a crease over the normal window on either side, so its two faces'
  // nearest labelled points lie up to twice the window apart. Only points on a surface's
  // border look.
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const int i = g.at(r, c);
      const int a = label[static_cast<size_t>(i)];
      if (a < 0 || surfaces[static_cast<size_t>(a)].used || surfaces[static_cast<size_t>(a)].curved) continue;
      bool border = false;
      for (const auto& [dr, dc] : {std::pair{0, 1}, std::pair{0, -1}, std::pair{1, 0}, std::pair{-1, 0}}) {
        const int rr = r + dr;
        const int cc = c + dc;
        if (rr >= 0 && cc >= 0 && rr < g.height && cc < g.width && label[static_cast<size_t>(g.at(rr, cc))] != a) {
          border = true;
        }
      }
      if (!border) continue;
      const int reach = 2 * g.window[static_cast<size_t>(i)] + 2;
      const double sigma = g.sigma[static_cast<size_t>(i)];
      const double range = (g.p[static_cast<size_t>(i)] - g.eye).norm();
      const double near =
          std::max(2.5 * std::clamp(8.0 * sigma, settings.min_normal_radius, settings.max_normal_radius),
                   1.5 * reach * range * g.angle);
      const double on_plane = std::max(0.02, 3.0 * sigma);
      for (int dr = 0; dr <= reach; ++dr) {
        for (int dc = -reach; dc <= reach; ++dc) {
          if (dr == 0 && dc <= 0) continue;
          const int rr = r + dr;
          const int cc = c + dc;
          if (rr >= g.height || cc < 0 || cc >= g.width) continue;
          const int b = label[static_cast<size_t>(g.at(rr, cc))];
          if (b < 0 || b == a) continue;
          const auto& sa = surfaces[static_cast<size_t>(a)];
          const auto& sb = surfaces[static_cast<size_t>(b)];
          if (sb.used || sb.curved) continue;
          const Eigen::Vector3d& pa = g.p[static_cast<size_t>(i)];
          const Eigen::Vector3d& pb = g.p[static_cast<size_t>(g.at(rr, cc))];
          if ((pa - pb).norm() > near) continue;
          if (std::abs(sb.normal.dot(pa - sb.centroid)) < on_plane &&
              std::abs(sa.normal.dot(pb - sa.centroid)) < on_plane) {
            ++crease[static_cast<size_t>(std::min(a, b) * count + std::max(a, b))];
          }
        }
      }
    }
  }
  // Whether a point lies on one of the cylinders found from curved surfaces (within 5 cm).
  const auto on_cylinder = [&](const Eigen::Vector3d& c) {
    for (size_t k = 0; k < cylinders; ++k) {
      const auto& o = result.objects[k];
      const auto round = RoundExtent(o.shape);
      if (!round) continue;
      const auto [radius, height] = *round;
      const Eigen::Vector3d axis = o.pose.q_WB.toRotationMatrix().col(2);
      const Eigen::Vector3d d = c - o.pose.p_WB;
      if (std::abs(axis.dot(d)) <= height / 2.0 + 0.05 && (d - axis.dot(d) * axis).norm() <= radius + 0.05) {
        return true;
      }
    }
    return false;
  };
  // A disk of a catalogue cylinder's radius is that cylinder's cap (a tire lying flat or
  // standing), even where it meets another face at a crease (a neighbour, or the facets of the
  // tire's own tread): no box face passes the disk test. A disk on a cylinder found already
  // is that one's.
  for (int id = 0; id < count; ++id) {
    Surface& cap = surfaces[static_cast<size_t>(id)];
    if (cap.used || cap.curved || cap.cells.empty() || on_cylinder(cap.centroid)) continue;
    const auto points = Points(g, cap.cells);
    const Outline outline = FaceOutline(points, cap.normal);
    const auto disk = DiskOf(outline, points);
    if (!disk) continue;
    for (const auto& entry : settings.catalogue) {
      const auto* c = std::get_if<Cylinder>(&entry);
      if (c == nullptr || std::abs(c->radius - disk->second) > settings.catalogue_tolerance) continue;
      const Eigen::Vector3d on_plane = outline.basis * disk->first + cap.normal * cap.normal.dot(cap.centroid);
      Eigen::Matrix3d R;
      R.col(2) = cap.normal;
      R.col(0) = cap.normal.unitOrthogonal();
      R.col(1) = R.col(2).cross(R.col(0));
      DetectedObject object;
      object.shape = *c;
      object.pose.p_WB = on_plane - cap.normal * c->height / 2.0;
      object.pose.q_WB = ToQuaternion(R);
      object.faces = 1;
      object.from_catalogue = true;
      const double sigma = 0.005 + cap.plane_rms;
      object.pose_covariance = CovarianceInFrame(R, Eigen::Vector3d(0.01 + sigma, 0.01 + sigma, sigma),
                                                 Eigen::Vector3d(2.0 * kDeg, 2.0 * kDeg, 1.0 * kDeg));
      object.confidence = 0.6;
      AddIndices(g, cap, object);
      cap.used = true;
      result.objects.push_back(std::move(object));
      break;
    }
  }

  UnionFind groups(count);
  std::vector<std::vector<int>> members(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) members[static_cast<size_t>(i)] = {i};
  std::vector<std::tuple<int, int, int>> pairs;
  for (int a = 0; a < count; ++a) {
    for (int b = a + 1; b < count; ++b) {
      const int n = crease[static_cast<size_t>(a * count + b)];
      if (n >= 5) pairs.emplace_back(n, a, b);
    }
  }
  std::sort(pairs.rbegin(), pairs.rend());
  for (const auto& [n, a, b] : pairs) {
    const auto& sa = surfaces[static_cast<size_t>(a)];
    const auto& sb = surfaces[static_cast<size_t>(b)];
    if (sa.used || sb.used) continue;  // a cylinder's cap already
    if (std::abs(sa.normal.dot(sb.normal)) > std::sin(15.0 * kDeg)) continue;
    // Convex: each face lies behind the other's plane.
    if (sa.normal.dot(sb.centroid - sa.centroid) > 0.01 || sb.normal.dot(sa.centroid - sb.centroid) > 0.01) continue;
    const int ra = groups.Find(a);
    const int rb = groups.Find(b);
    if (ra == rb) continue;
    auto& ma = members[static_cast<size_t>(ra)];
    auto& mb = members[static_cast<size_t>(rb)];
    if (ma.size() + mb.size() > 3) continue;
    bool perpendicular = true;
    for (const int x : ma) {
      for (const int y : mb) {
        if (std::abs(surfaces[static_cast<size_t>(x)].normal.dot(surfaces[static_cast<size_t>(y)].normal)) >
            std::sin(15.0 * kDeg)) {
          perpendicular = false;
        }
      }
    }
    if (!perpendicular) continue;
    groups.parent[static_cast<size_t>(rb)] = ra;
    ma.insert(ma.end(), mb.begin(), mb.end());
    mb.clear();
  }
  for (int root = 0; root < count; ++root) {
    if (groups.Find(root) != root) continue;
    const auto& faces = members[static_cast<size_t>(root)];
    if (faces.empty() || surfaces[static_cast<size_t>(faces[0])].cells.empty() ||
        surfaces[static_cast<size_t>(faces[0])].used || surfaces[static_cast<size_t>(faces[0])].curved) {
      continue;
    }
    // A lone flat patch on a cylinder found already is its cap or a facet of it, no box.
    if (faces.size() == 1 && on_cylinder(surfaces[static_cast<size_t>(faces[0])].centroid)) continue;
    for (auto& box : FitBox(g, surfaces, faces, settings)) result.objects.push_back(std::move(box));
  }
  std::vector<int> owner(cloud.points_W.size(), -1);
  for (size_t k = 0; k < result.objects.size(); ++k) {
    for (const int i : result.objects[k].cloud_index) owner[static_cast<size_t>(i)] = static_cast<int>(k);
  }
  for (const auto& surface : surfaces) {
    if (surface.cells.empty()) continue;
    result.found_surfaces.push_back({surface.centroid, surface.normal, static_cast<int>(surface.cells.size()),
                                     surface.curved,
                                     owner[static_cast<size_t>(g.full_index[static_cast<size_t>(surface.cells[0])])]});
  }
  int explained = 0;
  for (auto& object : result.objects) {
    if (!object.from_catalogue) ReachCroppedWalls(walls, settings, object);
    explained += object.points;
  }
  result.unexplained = std::max(0, result.kept - explained);
  return result;
}

std::optional<PoseError> DetectionError(const SceneObject& truth, const Shape& shape, const Pose& X_WB) {
  PoseError error;
  error.translation = (truth.pose.p_WB - X_WB.p_WB).norm();
  const Eigen::Matrix3d R_t = truth.pose.q_WB.toRotationMatrix();
  const Eigen::Matrix3d R_d = X_WB.q_WB.toRotationMatrix();
  const auto angle = [](const Eigen::Matrix3d& r) { return std::acos(std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0)); };
  const auto* box_t = std::get_if<Box>(&truth.shape);
  const auto* box_d = std::get_if<Box>(&shape);
  if (box_t != nullptr && box_d != nullptr) {
    // The 24 rotations that map the axes onto the axes: signed permutation matrices with det 1.
    double best_matching = std::numeric_limits<double>::infinity();
    double best_any = std::numeric_limits<double>::infinity();
    double size_at_best = std::numeric_limits<double>::infinity();
    double size_any = std::numeric_limits<double>::infinity();
    std::array<int, 3> perm{0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
        for (int i = 0; i < 3; ++i) g(i, perm[static_cast<size_t>(i)]) = (signs >> i & 1) ? -1.0 : 1.0;
        if (g.determinant() < 0.0) continue;
        // Detected axis perm[i] plays the truth's axis i.
        const double a = angle(R_t.transpose() * R_d * g.transpose());
        double size = 0.0;
        for (int i = 0; i < 3; ++i)
          size = std::max(size, std::abs(box_t->size(i) - box_d->size(perm[static_cast<size_t>(i)])));
        if (size <= 0.05 && a < best_matching) {
          best_matching = a;
          size_at_best = size;
        }
        if (a < best_any) {
          best_any = a;
          size_any = size;
        }
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    const bool matched = std::isfinite(best_matching);
    error.rotation = matched ? best_matching : best_any;
    error.size = matched ? size_at_best : size_any;
    return error;
  }
  const auto round_t = RoundExtent(truth.shape);
  const auto round_d = RoundExtent(shape);
  if (!round_t || !round_d) return std::nullopt;
  const double cos_axes = std::abs(R_t.col(2).dot(R_d.col(2)));
  error.rotation = std::acos(std::clamp(cos_axes, -1.0, 1.0));
  error.size = std::max(std::abs(round_t->first - round_d->first), std::abs(round_t->second - round_d->second));
  return error;
}

}  // namespace pilesafe
