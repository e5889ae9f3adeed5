#include "core/physics/ring_hull_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

#include "core/geometry/rough_atan2.h"

namespace pilesafe {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A line {q : n·q = offset} of the profile plane (ρ, z), n the outward unit normal.
struct Line {
  Eigen::Vector2d n;
  double offset;
};

}  // namespace

RingHullShape::RingHullShape(const std::vector<Ring>& rings, int segments, double margin,
                             const btVector3& inertia_per_kg)
    : segments_(segments), inertia_per_kg_(inertia_per_kg) {
  if (segments < 3 || segments > 256 || rings.size() < 2) {
    throw std::invalid_argument("RingHullShape: needs 3 to 256 segments and 2 rings");
  }
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
  // Each lateral face is symmetric about the meridian plane through its middle, where it
  // is the line between its rings' points at distance radius · cos(π/n) from the axis (the
  // apothem). In the meridian plane through a vertex, the same face is a·cos(π/n)·ρ + b·z =
  // offset: so the profile of apothems, shrunk as a polygon, gives the vertices' heights
  // and their distances from the axis once divided by cos(π/n).
  const double c = std::cos(std::numbers::pi / segments);
  std::vector<Eigen::Vector2d> profile;
  for (const auto& ring : rings) profile.emplace_back(ring.radius * c, ring.z);
  std::vector<Line> lines{{{0.0, -1.0}, -rings.front().z}};  // bottom cap, then the sides
  for (size_t r = 0; r + 1 < profile.size(); ++r) {
    const Eigen::Vector2d t = profile[r + 1] - profile[r];
    const Eigen::Vector2d n = Eigen::Vector2d(t.y(), -t.x()).normalized();
    lines.push_back({n, n.dot(profile[r])});
  }
  lines.push_back({{0.0, 1.0}, rings.back().z});  // top cap
  double nearest_face = std::numeric_limits<double>::infinity();
  for (const auto& line : lines) nearest_face = std::min(nearest_face, line.offset);
  const double inset = std::min(margin, 0.25 * nearest_face);

  vertices_.reserve(rings.size() * static_cast<size_t>(segments));
  for (size_t r = 0; r < rings.size(); ++r) {
    // Ring r lies on lines r (below it) and r + 1 (above it).
    Eigen::Matrix2d normals;
    normals << lines[r].n.transpose(), lines[r + 1].n.transpose();
    const Eigen::Vector2d q = normals.lu().solve(Eigen::Vector2d(lines[r].offset - inset, lines[r + 1].offset - inset));
    const double radius = q.x() / c;
    radius_.push_back(radius);
    z_.push_back(q.y());
    for (int k = 0; k < segments; ++k) {
      const double angle = kTwoPi * k / segments;
      vertices_.emplace_back(radius * std::cos(angle), radius * std::sin(angle), q.y());
    }
  }
  for (int k = -1; k <= segments; ++k) {
    const double angle = kTwoPi * ((k + segments) % segments) / segments;
    cos_.push_back(std::cos(angle));
    sin_.push_back(std::sin(angle));
  }
  setMargin(margin);
  recalcLocalAabb();  // the cached box includes the margin: set it first
}

btVector3 RingHullShape::localGetSupportingVertexWithoutMargin(const btVector3& d) const {
  // Every ring's farthest vertex has the same angle index k, the one nearest in angle to d's
  // projection on the xy plane: a rough angle finds it to within one index, and the
  // neighbours settle it exactly. Bullet calls this in every iteration of every contact's
  // distance search: no integer division, no lround.
  const int n = segments_;
  double t = RoughAtan2(d.y(), d.x()) * (n / kTwoPi) + 0.5;  // in [−n/2, n/2 + 1]
  if (!(t >= -n && t <= n)) t = 0.0;                         // NaN directions
  int k = static_cast<int>(t + n) - n;                       // floor(t)
  if (k < 0) k += n;
  if (k >= n) k -= n;
  int best_k = k;
  double best_m = -std::numeric_limits<double>::infinity();
  for (int step = -1; step <= 1; ++step) {  // tables hold vertex k at index k + 1
    const int index = k + step + 1;
    const double m = d.x() * cos_[index] + d.y() * sin_[index];
    if (m > best_m) {
      best_m = m;
      best_k = k + step;
    }
  }
  if (best_k < 0) best_k += n;
  if (best_k >= n) best_k -= n;
  size_t best_ring = 0;
  double best_dot = -std::numeric_limits<double>::infinity();
  for (size_t r = 0; r < radius_.size(); ++r) {
    const double dot = radius_[r] * best_m + z_[r] * d.z();
    if (dot > best_dot) {
      best_dot = dot;
      best_ring = r;
    }
  }
  return vertices_[best_ring * static_cast<size_t>(n) + static_cast<size_t>(best_k)];
}

void RingHullShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* directions, btVector3* out,
                                                                      int count) const {
  for (int i = 0; i < count; ++i) out[i] = localGetSupportingVertexWithoutMargin(directions[i]);
}

void RingHullShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const { inertia = mass * inertia_per_kg_; }

}  // namespace pilesafe
