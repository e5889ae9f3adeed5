#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/bodies.h"
#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {

/// The kind of a contact point-set (thesis §5.2.1).
enum class ContactType { kPolygon, kSegment, kPoint };

/// "polygon", "segment" or "point".
const char* ContactTypeName(ContactType type);

/// Where two objects touch: the contact point-set on their separating plane.
struct Contact {
  int a = 0;  ///< index of the first object
  int b = 0;  ///< index of the second object
  ContactType type = ContactType::kPoint;
  /// On the separating plane, in the world frame: a polygon's vertices counter-clockwise
  /// about n_W, a segment's two ends, or the single point.
  std::vector<Eigen::Vector3d> points_W;
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< unit normal of the plane, from a towards b
  double signed_distance = 0.0;                    ///< gap (> 0) or penetration (< 0) along n_W, metres
};

/// The contact between two convex polyhedra in the world frame (thesis Algorithm 5.1), or
/// std::nullopt when they are not in contact: their gap or their penetration exceeds
/// `tolerance` (metres, the contact tolerance ε of docs/design.md), or they meet only
/// vertex-on-vertex or vertex-on-edge, which the thesis drops as unstable.
///
/// The separating plane is the one of the SAT axis of least overlap (CalcSeparation),
/// midway between the two. The features of each polyhedron within `tolerance` of that
/// plane are projected on it and intersected, in the thesis' order: face on face gives a
/// polygon, edge on face a segment, vertex on face a point, edge across edge a point (two
/// parallel edges side by side give a segment).
/// @pre tolerance > 0. The returned a, b are 0 and 1.
std::optional<Contact> FindContact(const ConvexPolyhedron& a, const ConvexPolyhedron& b, double tolerance);

/// Every contact of a scene (the contact point-set network), with a sweep-and-prune broad
/// phase; a and b index `bodies` (a < b). Pairs of two static objects are left out.
/// @pre tolerance > 0.
std::vector<Contact> FindContacts(const Bodies& bodies, double tolerance);

}  // namespace pilesafe
