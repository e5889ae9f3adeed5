#include "core/geometry/convex_polyhedron.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <numeric>
#include <type_traits>

#include <LinearMath/btConvexHullComputer.h>
#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/geometry/rough_atan2.h"
#include "core/geometry/vectorised.h"

namespace pilesafe {
namespace {

// Relative to the size of the hull: how far a vertex may lie off its face's plane.
constexpr double kPlanarityTolerance = 1e-8;

bool IsParallel(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return u.cross(v).norm() < ConvexPolyhedron::kParallelTolerance;
}

// Appends unit vector `d` unless a parallel (or anti-parallel) one is already there.
void AddUniqueDirection(const Eigen::Vector3d& d, std::vector<Eigen::Vector3d>* set) {
  for (const auto& u : *set) {
    if (IsParallel(u, d)) return;
  }
  set->push_back(d);
}

// max over the ring's unit vertices k of x cos θk + y sin θk.
double RingMax(const internal::RingSupport& ring, double x, double y) {
  const int n = ring.segments;
  // The nearest vertex in angle maximises the dot product. A rough angle (error below
  // half a segment) finds it to within one index; the neighbours settle it exactly.
  const double angle = n <= 256 ? RoughAtan2(y, x) : std::atan2(y, x);
  int k = static_cast<int>(std::lround(angle * n / (2.0 * std::numbers::pi)));
  if (k < 0) k += n;
  // The tables hold vertex k at index k + 1, with vertices −1 and n around them.
  const double* c = ring.cos_k.data() + k;
  const double* s = ring.sin_k.data() + k;
  return std::max({x * c[0] + y * s[0], x * c[1] + y * s[1], x * c[2] + y * s[2]});
}

Interval ProjectRing(const internal::RingSupport& ring, const Eigen::Vector3d& axis_W) {
  const Eigen::Vector3d d_B = ring.R_WB.transpose() * axis_W;
  const double m_max = RingMax(ring, d_B.x(), d_B.y());
  // A ring with an even number of vertices is centrally symmetric.
  const double m_min = ring.segments % 2 == 0 ? -m_max : -RingMax(ring, -d_B.x(), -d_B.y());
  const double z_reach = ring.half_height * std::abs(d_B.z());
  Interval out{ring.end_radius * m_min - z_reach, ring.end_radius * m_max + z_reach};
  if (ring.mid_radius > 0.0) {
    out.min = std::min(out.min, ring.mid_radius * m_min);
    out.max = std::max(out.max, ring.mid_radius * m_max);
  }
  return out;
}

internal::RingSupport MakeRingSupport(const Eigen::Matrix3d& R_WB, int segments, double end_radius, double mid_radius,
                                      double half_height) {
  internal::RingSupport ring{R_WB,       segments,    end_radius,
                             mid_radius, half_height, std::cos(std::numbers::pi / segments) * (1.0 - 1e-12),
                             {},         {}};
  for (int k = -1; k <= segments; ++k) {
    const int wrapped = (k + segments) % segments;  // the same doubles as ShapePoints
    const double angle = 2.0 * std::numbers::pi * wrapped / segments;
    ring.cos_k.push_back(std::cos(angle));
    ring.sin_k.push_back(std::sin(angle));
  }
  return ring;
}

// BoundProjection of a cylinder or a barrel on axes in columns: the projections of its round
// shape with the polygon's inner and outer radii. The vertices lie on the circle; the
// polygon's edges stay outside the inner circle.
PILESAFE_VECTORISED void BoundRing(const internal::RingSupport& ring, const Eigen::Vector3d& p_W,
                                   const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                   size_t count, double* __restrict center, double* __restrict inner_reach,
                                   double* __restrict outer_reach) {
  const Eigen::Matrix3d& R = ring.R_WB;
  const double px = p_W.x(), py = p_W.y(), pz = p_W.z();
  const double r00 = R(0, 0), r10 = R(1, 0), r20 = R(2, 0), r01 = R(0, 1), r11 = R(1, 1), r21 = R(2, 1);
  const double r02 = R(0, 2), r12 = R(1, 2), r22 = R(2, 2);
  const double end = ring.end_radius, widest = std::max(ring.end_radius, ring.mid_radius);
  const double half_height = ring.half_height, inner = ring.inner;
  for (size_t i = 0; i < count; ++i) {
    center[i] = x[i] * px + y[i] * py + z[i] * pz;
    const double dx = x[i] * r00 + y[i] * r10 + z[i] * r20;  // the axis in the ring's frame
    const double dy = x[i] * r01 + y[i] * r11 + z[i] * r21;
    const double dz = x[i] * r02 + y[i] * r12 + z[i] * r22;
    const double across = std::sqrt(dx * dx + dy * dy);
    const double height_reach = half_height * std::abs(dz);
    const double radius = widest * across;
    inner_reach[i] = std::max(inner * end * across + height_reach, inner * radius);
    outer_reach[i] = std::max(end * across + height_reach, radius) * (1.0 + 1e-12);
  }
}

// The exact projection of a box (half sizes along the columns of R, centred at p_W) on axes in
// columns.
PILESAFE_VECTORISED void BoundBox(const Eigen::Matrix3d& R, const Eigen::Vector3d& half_size,
                                  const Eigen::Vector3d& p_W, const double* __restrict x, const double* __restrict y,
                                  const double* __restrict z, size_t count, double* __restrict center,
                                  double* __restrict reach) {
  const double px = p_W.x(), py = p_W.y(), pz = p_W.z();
  const double r00 = R(0, 0), r10 = R(1, 0), r20 = R(2, 0), r01 = R(0, 1), r11 = R(1, 1), r21 = R(2, 1);
  const double r02 = R(0, 2), r12 = R(1, 2), r22 = R(2, 2);
  const double hx = half_size.x(), hy = half_size.y(), hz = half_size.z();
  for (size_t i = 0; i < count; ++i) {
    center[i] = x[i] * px + y[i] * py + z[i] * pz;
    reach[i] = std::abs(x[i] * r00 + y[i] * r10 + z[i] * r20) * hx +
               std::abs(x[i] * r01 + y[i] * r11 + z[i] * r21) * hy +
               std::abs(x[i] * r02 + y[i] * r12 + z[i] * r22) * hz;
  }
}

// edge_families in columns (EdgeFamilyColumns).
EdgeFamilyColumns FamilyColumnsOf(const std::vector<EdgeFamily>& families) {
  EdgeFamilyColumns out;
  out.count = families.size();
  out.padded =
      (out.count + EdgeFamilyColumns::kPadding - 1) / EdgeFamilyColumns::kPadding * EdgeFamilyColumns::kPadding;
  const auto in_slots = [](const EdgeFamily& family) {
    return !family.full_circle && family.arcs.size() <= EdgeFamilyColumns::kMaxSlots;
  };
  for (const auto& family : families) {
    if (in_slots(family)) out.slots = std::max(out.slots, family.arcs.size());
  }
  for (auto* column : {&out.x, &out.y, &out.z}) column->assign(out.padded, 0.0);
  for (auto* column : {&out.h1x, &out.h1y, &out.h1z, &out.h2x, &out.h2y, &out.h2z}) {
    column->assign(out.slots * out.padded, 0.0);
  }
  out.full_circle.assign(out.padded, 0);
  out.valid.assign(out.slots * out.padded, 0);
  for (size_t g = 0; g < out.count; ++g) {
    const EdgeFamily& family = families[g];
    out.x[g] = family.u_W.x();
    out.y[g] = family.u_W.y();
    out.z[g] = family.u_W.z();
    out.full_circle[g] = !in_slots(family);
    for (size_t k = 0; k < family.arcs.size() && in_slots(family); ++k) {
      const size_t i = k * out.padded + g;
      const auto& arc = family.arcs[k];
      out.h1x[i] = arc.h1_W.x();
      out.h1y[i] = arc.h1_W.y();
      out.h1z[i] = arc.h1_W.z();
      out.h2x[i] = arc.h2_W.x();
      out.h2y[i] = arc.h2_W.y();
      out.h2z[i] = arc.h2_W.z();
      out.valid[i] = 1;
    }
  }
  return out;
}

// Turns the vectors (x[i], y[i], z[i]) by R.
void RotateColumns(const Eigen::Matrix3d& R, std::vector<double>* x, std::vector<double>* y, std::vector<double>* z) {
  for (size_t i = 0; i < x->size(); ++i) {
    const Eigen::Vector3d v = R * Eigen::Vector3d((*x)[i], (*y)[i], (*z)[i]);
    (*x)[i] = v.x();
    (*y)[i] = v.y();
    (*z)[i] = v.z();
  }
}

}  // namespace

namespace internal {

Eigen::Vector3d NewellNormal(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& loop) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < loop.size(); ++i) {
    n += vertices[loop[i]].cross(vertices[loop[(i + 1) % loop.size()]]);
  }
  return n;
}

void MergeCoplanarFaces(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::vector<int>>& loops,
                        double distance_tolerance, std::vector<Eigen::Vector3d>* merged_vertices,
                        std::vector<std::vector<int>>* merged_loops) {
  const int num_faces = static_cast<int>(loops.size());
  std::vector<Eigen::Vector3d> normals;
  for (const auto& loop : loops) normals.push_back(NewellNormal(vertices, loop).normalized());
  std::map<std::pair<int, int>, int> face_of_edge;
  for (int f = 0; f < num_faces; ++f) {
    for (size_t i = 0; i < loops[f].size(); ++i) {
      face_of_edge[{loops[f][i], loops[f][(i + 1) % loops[f].size()]}] = f;
    }
  }
  // Union-find over faces joined by an edge whose two faces lie in one plane.
  std::vector<int> group(num_faces);
  std::iota(group.begin(), group.end(), 0);
  const auto find = [&](int f) {
    while (group[f] != f) f = group[f] = group[group[f]];
    return f;
  };
  const auto coplanar = [&](int f, int g) {
    if (normals[f].cross(normals[g]).norm() > ConvexPolyhedron::kParallelTolerance ||
        normals[f].dot(normals[g]) < 0.0) {
      return false;
    }
    const double offset = normals[f].dot(vertices[loops[f][0]]);
    for (int v : loops[g]) {
      if (std::abs(normals[f].dot(vertices[v]) - offset) > distance_tolerance) return false;
    }
    return true;
  };
  for (const auto& [edge, f] : face_of_edge) {
    const auto reverse = face_of_edge.find({edge.second, edge.first});
    if (reverse != face_of_edge.end() && find(f) != find(reverse->second) && coplanar(f, reverse->second)) {
      group[find(f)] = find(reverse->second);
    }
  }
  // Each group's boundary: its directed edges whose reverse belongs to another group.
  std::map<int, std::map<int, int>> next_in_group;  // group -> tail -> head
  for (const auto& [edge, f] : face_of_edge) {
    const auto reverse = face_of_edge.find({edge.second, edge.first});
    if (reverse == face_of_edge.end() || find(reverse->second) != find(f)) {
      next_in_group[find(f)][edge.first] = edge.second;
    }
  }
  std::vector<std::vector<int>> boundary_loops;
  for (const auto& [g, next] : next_in_group) {
    std::vector<int> loop;
    int v = next.begin()->first;
    do {
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end() || loop.size() > next.size()) {
        throw InputError("the hull's faces do not form closed polygons");
      }
      v = it->second;
    } while (v != loop.front());
    boundary_loops.push_back(std::move(loop));
  }
  // Drop vertices that lie on a straight run of a loop (they are on an edge, not corners),
  // then those that no loop uses.
  std::vector<int> uses(vertices.size(), 0);
  for (auto& loop : boundary_loops) {
    std::vector<int> corners;
    for (size_t i = 0; i < loop.size(); ++i) {
      const Eigen::Vector3d& p = vertices[loop[(i + loop.size() - 1) % loop.size()]];
      const Eigen::Vector3d& v = vertices[loop[i]];
      const Eigen::Vector3d& q = vertices[loop[(i + 1) % loop.size()]];
      const Eigen::Vector3d in = (v - p).normalized(), out = (q - v).normalized();
      if (in.cross(out).norm() > ConvexPolyhedron::kParallelTolerance || in.dot(out) < 0.0) {
        corners.push_back(loop[i]);
      }
    }
    loop = std::move(corners);
    for (int v : loop) ++uses[v];
  }
  std::vector<int> new_index(vertices.size(), -1);
  merged_vertices->clear();
  for (size_t v = 0; v < vertices.size(); ++v) {
    if (uses[v] > 0) {
      new_index[v] = static_cast<int>(merged_vertices->size());
      merged_vertices->push_back(vertices[v]);
    }
  }
  merged_loops->clear();
  for (const auto& loop : boundary_loops) {
    std::vector<int> renumbered;
    for (int v : loop) renumbered.push_back(new_index[v]);
    merged_loops->push_back(std::move(renumbered));
  }
}

}  // namespace internal

ConvexPolyhedron ConvexPolyhedron::FromPoints(const std::vector<Eigen::Vector3d>& points_W) {
  ConvexPolyhedron polyhedron;
  polyhedron.BuildFromHull(points_W);
  return polyhedron;
}

namespace {

// A box, cylinder or barrel as a key: its kind and dimensions, bit for bit.
std::vector<double> ShapeKey(const Shape& shape) {
  if (const auto* box = std::get_if<Box>(&shape)) return {0, box->size.x(), box->size.y(), box->size.z()};
  if (const auto* c = std::get_if<Cylinder>(&shape)) return {1, c->radius, c->height, double(c->segments)};
  const auto& b = std::get<Barrel>(shape);
  return {2, b.end_radius, b.mid_radius, b.height, double(b.segments)};
}

}  // namespace

ConvexPolyhedron ConvexPolyhedron::FromShape(const Shape& shape, const Pose& X_WB) {
  ValidateShape(shape);
  if (RingSize(shape) == 0) {
    const Eigen::Isometry3d X = X_WB.ToIsometry();
    std::vector<Eigen::Vector3d> points_W;
    for (const auto& p_B : ShapePoints(shape)) points_W.push_back(X * p_B);
    ConvexPolyhedron polyhedron;
    polyhedron.BuildFromHull(points_W);
    return polyhedron;
  }
  // The shape at the origin, built once: merging coplanar faces is most of the cost. The lock
  // covers the lookup only; threads move their copies into place in parallel.
  static std::mutex mutex;
  static std::map<std::vector<double>, std::shared_ptr<const ConvexPolyhedron>> cache;
  const std::vector<double> key = ShapeKey(shape);
  std::shared_ptr<const ConvexPolyhedron> local;
  {
    std::lock_guard lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) local = it->second;
  }
  if (!local) {
    local = std::make_shared<const ConvexPolyhedron>(AtOrigin(shape));
    std::lock_guard lock(mutex);
    if (cache.size() >= 512) cache.clear();
    cache.emplace(key, local);
  }
  return local->Transformed(X_WB.ToIsometry());
}

ConvexPolyhedron ConvexPolyhedron::AtOrigin(const Shape& shape) {
  const std::vector<Eigen::Vector3d> points = ShapePoints(shape);
  ConvexPolyhedron polyhedron;
  const int n = RingSize(shape);
  // Rings stacked from the top down: caps, and a quad between each ring and the next.
  const int rings = static_cast<int>(points.size()) / n;
  std::vector<std::vector<int>> loops(2);
  for (int k = 0; k < n; ++k) {
    loops[0].push_back(k);
    loops[1].push_back((rings - 1) * n + (n - 1 - k));
  }
  for (int i = 0; i + 1 < rings; ++i) {
    for (int k = 0; k < n; ++k) {
      const int next = (k + 1) % n;
      loops.push_back({i * n + k, (i + 1) * n + k, (i + 1) * n + next, i * n + next});
    }
  }
  polyhedron.BuildFromLoops(points, loops);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  if (const auto* box = std::get_if<Box>(&shape)) {
    internal::BoxSupport support{I, box->size / 2.0};
    // At the origin each normal and each edge direction is a unit axis (±1 in one component).
    const auto column = [](const Eigen::Vector3d& v) {
      int k = 0;
      v.cwiseAbs().maxCoeff(&k);
      return k;
    };
    for (int i = 0; i < 3; ++i) {
      support.normal_column[i] = column(polyhedron.unique_normals_W_.at(i));
      support.family_column[i] = column(polyhedron.edge_families_.at(i).u_W);
    }
    polyhedron.support_ = support;
  } else if (const auto* cylinder = std::get_if<Cylinder>(&shape)) {
    polyhedron.support_ = MakeRingSupport(I, cylinder->segments, cylinder->radius, 0.0, cylinder->height / 2.0);
  } else if (const auto* barrel = std::get_if<Barrel>(&shape)) {
    polyhedron.support_ =
        MakeRingSupport(I, barrel->segments, barrel->end_radius, barrel->mid_radius, barrel->height / 2.0);
  }
  return polyhedron;
}

ConvexPolyhedron ConvexPolyhedron::Transformed(const Eigen::Isometry3d& X) const {
  const Eigen::Matrix3d R = X.linear();
  const Eigen::Vector3d& t = X.translation();
  ConvexPolyhedron out = *this;
  for (auto& v : out.vertices_W_) v = X * v;
  for (auto& face : out.faces_) {
    face.n_W = R * face.n_W;
    face.offset += face.n_W.dot(t);
  }
  for (auto& n : out.unique_normals_W_) n = R * n;
  for (auto& family : out.edge_families_) {
    family.u_W = R * family.u_W;
    for (auto& arc : family.arcs) {
      arc.h1_W = R * arc.h1_W;
      arc.h2_W = R * arc.h2_W;
    }
  }
  EdgeFamilyColumns& columns = out.family_columns_;
  RotateColumns(R, &columns.x, &columns.y, &columns.z);
  RotateColumns(R, &columns.h1x, &columns.h1y, &columns.h1z);
  RotateColumns(R, &columns.h2x, &columns.h2y, &columns.h2z);
  out.centroid_W_ = X * centroid_W_;
  out.p_WB_ = X * p_WB_;
  out.bounding_box_W_.setEmpty();
  for (const auto& v : out.vertices_W_) out.bounding_box_W_.extend(v);
  std::visit(
      [&R](auto& support) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(support)>, internal::VertexSupport>) {
          support.R_WB = R * support.R_WB;
        }
      },
      out.support_);
  return out;
}

void ConvexPolyhedron::BuildFromHull(const std::vector<Eigen::Vector3d>& points_W) {
  if (points_W.size() < 4) {
    throw InputError(fmt::format("a polyhedron needs at least 4 points, got {}", points_W.size()));
  }
  btConvexHullComputer hull;
  hull.compute(points_W.front().data(), sizeof(Eigen::Vector3d), static_cast<int>(points_W.size()), 0.0, 0.0);
  if (hull.faces.size() < 4) {
    throw InputError("the points are coplanar or collinear: they span no volume");
  }

  // The hull computer works on quantised coordinates: take each vertex back to the exact
  // input point it came from.
  std::vector<Eigen::Vector3d> hull_vertices;
  for (int i = 0; i < hull.vertices.size(); ++i) {
    const Eigen::Vector3d q(hull.vertices[i].x(), hull.vertices[i].y(), hull.vertices[i].z());
    const auto nearest = std::min_element(points_W.begin(), points_W.end(), [&](const auto& a, const auto& b) {
      return (a - q).squaredNorm() < (b - q).squaredNorm();
    });
    hull_vertices.push_back(*nearest);
  }
  std::vector<std::vector<int>> hull_loops;
  for (int f = 0; f < hull.faces.size(); ++f) {
    std::vector<int> loop;
    const btConvexHullComputer::Edge* start = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = start;
    do {
      loop.push_back(e->getTargetVertex());
      e = e->getNextEdgeOfFace();
    } while (e != start);
    hull_loops.push_back(std::move(loop));
  }
  BuildFromLoops(hull_vertices, hull_loops);
}

void ConvexPolyhedron::BuildFromLoops(const std::vector<Eigen::Vector3d>& points_W,
                                      const std::vector<std::vector<int>>& input_loops) {
  Eigen::AlignedBox3d input_box;
  for (const auto& p : points_W) input_box.extend(p);
  const double scale = std::max(input_box.diagonal().norm(), 1e-300);
  // Faces that are planar up to rounding (a rotated box's, a straight barrel's, or the
  // triangles the quantised hull splits them into) become one face.
  std::vector<std::vector<int>> loops;
  internal::MergeCoplanarFaces(points_W, input_loops, kPlanarityTolerance * scale, &vertices_W_, &loops);

  faces_.clear();
  for (auto& loop : loops) {
    Face face;
    face.loop = std::move(loop);
    face.n_W = internal::NewellNormal(vertices_W_, face.loop);
    if (face.n_W.norm() <= std::numeric_limits<double>::min()) {
      throw InputError("the hull has a face of zero area");
    }
    face.n_W.normalize();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int v : face.loop) mean += vertices_W_[v];
    face.offset = face.n_W.dot(mean / static_cast<double>(face.loop.size()));
    faces_.push_back(std::move(face));
  }

  // Volume and centroid from tetrahedra between an interior point and a fan of each face.
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (const auto& v : vertices_W_) inside += v;
  inside /= static_cast<double>(vertices_W_.size());
  volume_ = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& face : faces_) {
    const Eigen::Vector3d& a = vertices_W_[face.loop[0]];
    for (size_t i = 1; i + 1 < face.loop.size(); ++i) {
      const Eigen::Vector3d& b = vertices_W_[face.loop[i]];
      const Eigen::Vector3d& c = vertices_W_[face.loop[i + 1]];
      const double v = (a - inside).dot((b - inside).cross(c - inside)) / 6.0;
      volume_ += v;
      moment += v * (inside + a + b + c) / 4.0;
    }
  }
  if (!(volume_ > 1e-12 * scale * scale * scale)) {
    throw InputError("the points span no volume (degenerate polyhedron)");
  }
  centroid_W_ = moment / volume_;

  // Closed and convex: every face planar and every vertex behind every face's plane.
  for (const auto& face : faces_) {
    for (int v : face.loop) {
      if (std::abs(face.n_W.dot(vertices_W_[v]) - face.offset) > kPlanarityTolerance * scale) {
        throw InputError("the hull has a non-planar face");
      }
    }
    for (const auto& v : vertices_W_) {
      if (face.n_W.dot(v) - face.offset > kPlanarityTolerance * scale) {
        throw InputError("the polyhedron is not convex");
      }
    }
  }

  edges_.clear();
  std::map<std::pair<int, int>, int> face_of_directed_edge;
  for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
    const auto& loop = faces_[f].loop;
    for (size_t i = 0; i < loop.size(); ++i) {
      face_of_directed_edge[{loop[i], loop[(i + 1) % loop.size()]}] = f;
    }
  }
  for (const auto& [directed, face] : face_of_directed_edge) {
    const auto [tail, head] = directed;
    const auto reverse = face_of_directed_edge.find({head, tail});
    if (reverse == face_of_directed_edge.end()) {
      throw InputError("the hull is not a closed surface (an edge borders one face)");
    }
    if (tail < head) edges_.push_back(Edge{tail, head, face, reverse->second});
  }
  if (static_cast<int>(vertices_W_.size()) - static_cast<int>(edges_.size()) + static_cast<int>(faces_.size()) != 2) {
    throw InputError("the hull is not a closed surface (Euler characteristic is not 2)");
  }

  unique_normals_W_.clear();
  for (const auto& face : faces_) AddUniqueDirection(face.n_W, &unique_normals_W_);
  // Edge families, each with its edges' arcs on the Gauss map.
  edge_families_.clear();
  std::vector<double> covered;  // radians of great circle covered by each family's arcs
  for (const auto& edge : edges_) {
    const Eigen::Vector3d u = (vertices_W_[edge.head] - vertices_W_[edge.tail]).normalized();
    const Eigen::Vector3d& f1 = faces_[edge.left_face].n_W;
    const Eigen::Vector3d& f2 = faces_[edge.right_face].n_W;
    const Eigen::Vector3d c = f1.cross(f2);
    size_t family = 0;
    while (family < edge_families_.size() && !IsParallel(edge_families_[family].u_W, u)) ++family;
    if (family == edge_families_.size()) {
      edge_families_.push_back(EdgeFamily{u, false, {}});
      covered.push_back(0.0);
    }
    const Eigen::Vector3d& family_u = edge_families_[family].u_W;
    edge_families_[family].arcs.push_back({c.cross(f1).cross(family_u), f2.cross(c).cross(family_u)});
    covered[family] += std::atan2(c.norm(), f1.dot(f2));
  }
  for (size_t family = 0; family < edge_families_.size(); ++family) {
    if (covered[family] > 2.0 * std::numbers::pi - 1e-6) {
      edge_families_[family].full_circle = true;
      edge_families_[family].arcs.clear();
    }
  }
  family_columns_ = FamilyColumnsOf(edge_families_);

  bounding_box_W_.setEmpty();
  for (const auto& v : vertices_W_) bounding_box_W_.extend(v);
  support_ = internal::VertexSupport{};
}

Interval ConvexPolyhedron::Project(const Eigen::Vector3d& axis_W) const {
  if (const auto* box = std::get_if<internal::BoxSupport>(&support_)) {
    const double center = axis_W.dot(p_WB_);
    const double reach = (box->R_WB.transpose() * axis_W).cwiseAbs().dot(box->half_size);
    return {center - reach, center + reach};
  }
  if (const auto* ring = std::get_if<internal::RingSupport>(&support_)) {
    const double center = axis_W.dot(p_WB_);
    const Interval local = ProjectRing(*ring, axis_W);
    return {center + local.min, center + local.max};
  }
  Interval out{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& v : vertices_W_) {
    const double s = axis_W.dot(v);
    out.min = std::min(out.min, s);
    out.max = std::max(out.max, s);
  }
  return out;
}

ConvexPolyhedron::ProjectionBounds ConvexPolyhedron::BoundProjection(const Eigen::Vector3d& axis_W) const {
  double inner_center = 0.0, inner_reach = 0.0, outer_center = 0.0, outer_reach = 0.0;
  BoundProjections(&axis_W.x(), &axis_W.y(), &axis_W.z(), 1,
                   {&inner_center, &inner_reach, &outer_center, &outer_reach});
  return {{inner_center - inner_reach, inner_center + inner_reach},
          {outer_center - outer_reach, outer_center + outer_reach}};
}

void ConvexPolyhedron::BoundProjections(const double* x, const double* y, const double* z, size_t count,
                                        const BoundColumns& out) const {
  if (const auto* ring = std::get_if<internal::RingSupport>(&support_)) {
    BoundRing(*ring, p_WB_, x, y, z, count, out.inner_center, out.inner_reach, out.outer_reach);
    std::copy_n(out.inner_center, count, out.outer_center);
  } else if (const auto* box = std::get_if<internal::BoxSupport>(&support_)) {
    BoundBox(box->R_WB, box->half_size, p_WB_, x, y, z, count, out.inner_center, out.inner_reach);
    std::copy_n(out.inner_center, count, out.outer_center);
    std::copy_n(out.inner_reach, count, out.outer_reach);
  } else {
    // The centroid's projection within, the bounding box's around.
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    BoundBox(Eigen::Matrix3d::Identity(), zero, centroid_W_, x, y, z, count, out.inner_center, out.inner_reach);
    BoundBox(Eigen::Matrix3d::Identity(), bounding_box_W_.sizes() / 2.0, bounding_box_W_.center(), x, y, z, count,
             out.outer_center, out.outer_reach);
  }
}

void ConvexPolyhedron::Translate(const Eigen::Vector3d& t_W) {
  for (auto& v : vertices_W_) v += t_W;
  for (auto& face : faces_) face.offset += face.n_W.dot(t_W);
  centroid_W_ += t_W;
  p_WB_ += t_W;
  bounding_box_W_.translate(t_W);
}

}  // namespace pilesafe
