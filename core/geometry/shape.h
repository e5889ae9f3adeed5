#pragma once

#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

namespace pilesafe {

/// Shapes are defined in their own frame B, centred on their centroid (docs/design.md). Metres.

/// A box with full edge lengths `size` along B's x, y and z axes.
struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  bool operator==(const Box&) const = default;
};

/// A prism over a regular `segments`-gon, axis along B's z; vertex k lies at angle
/// 2πk/segments from +x on the circle of `radius`, at z = ±height/2.
struct Cylinder {
  double radius = 0.0;
  double height = 0.0;
  int segments = 36;
  bool operator==(const Cylinder&) const = default;
};

/// Two frusta joined at mid height, axis along B's z: rings of `end_radius` at
/// z = ±height/2 and of `mid_radius` at z = 0, vertices at the cylinder's angles.
/// Convex only if mid_radius ≥ end_radius.
struct Barrel {
  double end_radius = 0.0;
  double mid_radius = 0.0;
  double height = 0.0;
  int segments = 36;
  bool operator==(const Barrel&) const = default;
};

/// The convex hull of `vertices_B`.
struct Convex {
  std::vector<Eigen::Vector3d> vertices_B;
  bool operator==(const Convex&) const = default;
};

using Shape = std::variant<Box, Cylinder, Barrel, Convex>;

/// Limits that keep a malformed file from exhausting memory.
constexpr int kMaxSegments = 1024;
constexpr int kMaxConvexVertices = 10000;
constexpr double kMaxExtent = 1000.0;  ///< metres: no size or vertex coordinate beyond it

/// "box", "cylinder", "barrel" or "convex".
std::string ShapeKindName(const Shape& shape);

/// Throws InputError naming the problem ("box size [0.6, 0, 0.3] has a non-positive edge")
/// when the shape's parameters are not finite, positive and at most kMaxExtent, a prism has fewer than 3 or
/// more than kMaxSegments segments, a barrel is not convex, or a convex shape has fewer
/// than 4 or more than kMaxConvexVertices points.
void ValidateShape(const Shape& shape);

/// The points whose convex hull is the shape, in B. For the parametric shapes these
/// are exactly the vertices of docs/design.md, ring by ring from the top (z = +height/2) down,
/// each ring counter-clockwise about +z; a box is two rings of four corners.
/// @pre ValidateShape(shape) passes.
std::vector<Eigen::Vector3d> ShapePoints(const Shape& shape);

/// For a box, cylinder or barrel: the number of points in each ring of ShapePoints();
/// 0 for a convex shape (no ring structure).
int RingSize(const Shape& shape);

}  // namespace pilesafe
