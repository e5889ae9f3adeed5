#include "core/collision/sat.h"

#include <algorithm>
#include <limits>

namespace pilesafe {
namespace {

struct Best {
  double depth = std::numeric_limits<double>::infinity();
  Eigen::Vector3d mtv_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
  SatAxisKind kind = SatAxisKind::kFaceOfA;
};

// Tests one unit axis; returns false when it separates the pair (overlap ≤ tolerance).
bool TestAxis(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Eigen::Vector3d& axis_W,
              SatAxisKind kind, double tolerance, Best* best) {
  const Interval ia = a.Project(axis_W);
  const Interval ib = b.Project(axis_W);
  const double slide_down = ia.max - ib.min;  // move a by −slide_down · axis
  const double slide_up = ib.max - ia.min;    // move a by +slide_up · axis
  const double overlap = std::min(slide_down, slide_up);
  if (overlap <= tolerance) return false;
  if (overlap < best->depth) {
    best->depth = overlap;
    best->axis_W = axis_W;
    best->mtv_W = slide_down < slide_up ? Eigen::Vector3d(-slide_down * axis_W)
                                        : Eigen::Vector3d(slide_up * axis_W);
    best->kind = kind;
  }
  return true;
}

}  // namespace

std::optional<Penetration> CalcPenetration(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                           double tolerance) {
  if (!a.bounding_box().intersects(b.bounding_box())) return std::nullopt;
  Best best;
  for (const auto& n_W : a.unique_face_normals()) {
    if (!TestAxis(a, b, n_W, SatAxisKind::kFaceOfA, tolerance, &best)) return std::nullopt;
  }
  for (const auto& n_W : b.unique_face_normals()) {
    if (!TestAxis(a, b, n_W, SatAxisKind::kFaceOfB, tolerance, &best)) return std::nullopt;
  }
  for (const auto& family_a : a.edge_families()) {
    for (const auto& family_b : b.edge_families()) {
      const Eigen::Vector3d axis_W = family_a.u_W.cross(family_b.u_W);
      const double length = axis_W.norm();
      if (length < ConvexPolyhedron::kParallelTolerance) continue;
      // Only normals of faces of the Minkowski difference can give the minimum.
      if (!family_a.MayBeMinkowskiNormal(axis_W) || !family_b.MayBeMinkowskiNormal(axis_W)) continue;
      if (!TestAxis(a, b, axis_W / length, SatAxisKind::kEdgeEdge, tolerance, &best)) {
        return std::nullopt;
      }
    }
  }
  return Penetration{best.depth, best.mtv_W, best.axis_W, best.kind};
}

}  // namespace pilesafe
