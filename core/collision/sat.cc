#include "core/collision/sat.h"

#include <algorithm>
#include <limits>

namespace pilesafe {
namespace {

// The axis of least overlap found so far. Overlaps are negative on separating axes.
struct Best {
  double overlap = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  // unit, from a towards b
  SatAxisKind kind = SatAxisKind::kFaceOfA;
};

// Visits every fundamental axis, keeping the least overlap. Stops, returning false, at the
// first axis whose overlap is ≤ stop_at (use −∞ to visit them all).
bool VisitAxes(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double stop_at, Best* best) {
  const auto test = [&](const Eigen::Vector3d& axis_W, SatAxisKind kind) {
    const Interval ia = a.Project(axis_W);
    const Interval ib = b.Project(axis_W);
    const double slide_down = ia.max - ib.min;  // move a by −slide_down · axis: a below b
    const double slide_up = ib.max - ia.min;    // move a by +slide_up · axis: a above b
    const double overlap = std::min(slide_down, slide_up);
    if (overlap < best->overlap) {
      best->overlap = overlap;
      best->n_W = slide_down < slide_up ? axis_W : Eigen::Vector3d(-axis_W);
      best->kind = kind;
    }
    return overlap > stop_at;
  };
  for (const auto& n_W : a.unique_face_normals()) {
    if (!test(n_W, SatAxisKind::kFaceOfA)) return false;
  }
  for (const auto& n_W : b.unique_face_normals()) {
    if (!test(n_W, SatAxisKind::kFaceOfB)) return false;
  }
  for (const auto& family_a : a.edge_families()) {
    for (const auto& family_b : b.edge_families()) {
      const Eigen::Vector3d axis_W = family_a.u_W.cross(family_b.u_W);
      const double length = axis_W.norm();
      if (length < ConvexPolyhedron::kParallelTolerance) continue;
      // Only normals of faces of the Minkowski difference can give the minimum.
      if (!family_a.MayBeMinkowskiNormal(axis_W) || !family_b.MayBeMinkowskiNormal(axis_W)) continue;
      if (!test(axis_W / length, SatAxisKind::kEdgeEdge)) return false;
    }
  }
  return true;
}

}  // namespace

std::optional<Penetration> CalcPenetration(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double tolerance) {
  if (!a.bounding_box().intersects(b.bounding_box())) return std::nullopt;
  Best best;
  if (!VisitAxes(a, b, tolerance, &best)) return std::nullopt;
  // n points from a towards b: a leaves b by moving against it.
  return Penetration{best.overlap, -best.overlap * best.n_W, best.n_W, best.kind};
}

Separation CalcSeparation(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  Best best;
  VisitAxes(a, b, -std::numeric_limits<double>::infinity(), &best);
  return Separation{-best.overlap, best.n_W, best.kind};
}

}  // namespace pilesafe
