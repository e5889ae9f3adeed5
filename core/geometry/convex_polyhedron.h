#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "core/geometry/pose.h"
#include "core/geometry/shape.h"

namespace pilesafe {

/// Closed interval of a polyhedron's projection on an axis, in metres along that axis.
struct Interval {
  double min = 0.0;
  double max = 0.0;
};

namespace internal {

/// Closed-form projection of a box, given by its half extents along the columns of R_WB.
struct BoxSupport {
  Eigen::Matrix3d R_WB;
  Eigen::Vector3d half_size;
  /// The column of R_WB that each unique face normal, and each edge family, lies along (the
  /// same in every pose: both turn with R_WB).
  std::array<int, 3> normal_column{}, family_column{};
};

/// Closed-form projection of a cylinder (no middle ring) or a barrel: rings of a regular
/// polygon around B's z axis, vertex k at angle 2πk/segments.
struct RingSupport {
  Eigen::Matrix3d R_WB;
  int segments = 0;
  double end_radius = 0.0;
  double mid_radius = 0.0;  // 0 for a cylinder
  double half_height = 0.0;
  /// cos(π/segments), less a margin for rounding: the inner circle of the polygon, radius 1.
  double inner = 0.0;
  std::vector<double> cos_k, sin_k;  // of vertex k's angle 2πk/segments at index k + 1,
                                     // for k = −1 … segments (wrapping around)
};

/// Projection by scanning every vertex (hulls of arbitrary points).
struct VertexSupport {};

using Support = std::variant<VertexSupport, BoxSupport, RingSupport>;

/// Newell's normal of a polygon loop (not normalised; its length is twice the area).
Eigen::Vector3d NewellNormal(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& loop);

/// Merges adjacent faces that lie in one plane (normals parallel within
/// ConvexPolyhedron::kParallelTolerance, vertices within `distance_tolerance` of the plane)
/// and drops the vertices that are then no corner of any face.
/// @throws InputError when the faces do not form a closed surface.
void MergeCoplanarFaces(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::vector<int>>& loops,
                        double distance_tolerance, std::vector<Eigen::Vector3d>* merged_vertices,
                        std::vector<std::vector<int>>* merged_loops);

}  // namespace internal

/// A family of parallel edges of a polyhedron, with the arcs that its edges make on the
/// Gauss map (the great-circle arc between the normals of an edge's two faces). An axis
/// n = u × v from this family and another polyhedron's can only be the normal of a face
/// of the Minkowski difference when ±n lies on one of the arcs (Gregorius, GDC 2013).
struct EdgeFamily {
  Eigen::Vector3d u_W;  ///< unit direction
  /// The arcs cover the whole great circle ⟂ u_W (as for every box edge and every ring
  /// edge of a prism): any n ⟂ u_W qualifies and `arcs` is left empty.
  bool full_circle = false;
  struct Arc {
    /// g1 × u and g2 × u, where n ⟂ u lies on the arc from f1 to f2 iff n·g1 ≥ 0 and n·g2 ≥ 0
    /// (g1 = (f1 × f2) × f1, g2 = f2 × (f1 × f2)): since (u × v)·g = v·(g × u), the test of the
    /// axis u × v needs v only.
    Eigen::Vector3d h1_W, h2_W;
  };
  std::vector<Arc> arcs;

  /// Whether ±(u_W × v_W) lies on one of the arcs, for a unit v_W (another family's
  /// direction), with a slack of `slack` on the unnormalised product (so never stricter than
  /// the same slack on the unit axis).
  bool MayPairWith(const Eigen::Vector3d& v_W, double slack = 1e-9) const {
    if (full_circle) return true;
    for (const auto& arc : arcs) {
      const double s1 = v_W.dot(arc.h1_W), s2 = v_W.dot(arc.h2_W);
      if ((s1 >= -slack && s2 >= -slack) || (s1 <= slack && s2 <= slack)) return true;
    }
    return false;
  }
};

/// The edge families of a polyhedron in columns, for loops that the compiler vectorises.
/// Family g's direction is (x[g], y[g], z[g]); the columns are padded with zero directions to
/// `padded` entries, a multiple of kPadding. Arc slot k of family g (at k · padded + g) holds
/// the family's k-th arc (EdgeFamily::Arc: h1 = (h1x, h1y, h1z), h2 likewise) when valid is 1.
/// A family of more than kMaxSlots arcs (boxes, cylinders and barrels have none) is marked
/// full_circle here: it pairs with every family, which adds axes that are no normal of the
/// Minkowski difference. Their overlap is never below the depth, so answers stay the same.
struct EdgeFamilyColumns {
  static constexpr size_t kPadding = 8;
  static constexpr size_t kMaxSlots = 2;
  size_t count = 0;   ///< families
  size_t padded = 0;  ///< count rounded up to a multiple of kPadding
  size_t slots = 0;   ///< the most arcs of any family, at most kMaxSlots
  std::vector<double> x, y, z;
  std::vector<std::uint64_t> full_circle;  ///< EdgeFamily::full_circle or more than kMaxSlots arcs; 0 in the padding
  std::vector<double> h1x, h1y, h1z, h2x, h2y, h2z;
  std::vector<std::uint64_t> valid;
};

/// A closed convex polyhedron in the world frame W, with the features that the
/// separating-axis test and the contact analysis need.
///
/// Faces have outward unit normals and vertex loops counter-clockwise seen from outside;
/// coplanar facets are merged. `unique_face_normals()` holds one normal per family of
/// parallel faces (n and −n are one axis) and `edge_families()` one entry per family of
/// parallel edges, both merged when the sine of the angle between them is below
/// kParallelTolerance.
///
/// Right:  auto P = ConvexPolyhedron::FromShape(Box{{0.6, 0.4, 0.3}}, X_WB);
/// Wrong:  building one per SAT query in a search loop; build once and Translate() it.
class ConvexPolyhedron {
 public:
  /// Sine of the largest angle at which two directions still count as parallel.
  static constexpr double kParallelTolerance = 1e-7;

  struct Face {
    Eigen::Vector3d n_W;    ///< outward unit normal
    double offset = 0.0;    ///< the face's plane is {x : n_W·x = offset}
    std::vector<int> loop;  ///< vertex indices, counter-clockwise seen from outside
  };

  struct Edge {
    int tail = 0;        ///< vertex index
    int head = 0;        ///< vertex index
    int left_face = 0;   ///< face whose loop runs tail → head
    int right_face = 0;  ///< face whose loop runs head → tail
  };

  /// The convex hull of `points_W`.
  /// @throws InputError when the points span no volume (fewer than 4 points not in a plane).
  static ConvexPolyhedron FromPoints(const std::vector<Eigen::Vector3d>& points_W);

  /// `shape` placed at X_WB. Boxes, cylinders and barrels keep a closed-form projection; they
  /// are built once per shape at the origin (a cache of the last 512 shapes, shared by the
  /// threads of the process) and moved into place. Thread-safe.
  /// @throws InputError when ValidateShape(shape) fails or the hull is degenerate.
  static ConvexPolyhedron FromShape(const Shape& shape, const Pose& X_WB);

  const std::vector<Eigen::Vector3d>& vertices() const { return vertices_W_; }
  const std::vector<Face>& faces() const { return faces_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<Eigen::Vector3d>& unique_face_normals() const { return unique_normals_W_; }
  const std::vector<EdgeFamily>& edge_families() const { return edge_families_; }
  /// edge_families() in columns.
  const EdgeFamilyColumns& edge_family_columns() const { return family_columns_; }
  const Eigen::Vector3d& centroid() const { return centroid_W_; }
  double volume() const { return volume_; }
  const Eigen::AlignedBox3d& bounding_box() const { return bounding_box_W_; }

  /// Extent of the polyhedron along `axis_W` (any non-zero vector; a unit one gives metres).
  Interval Project(const Eigen::Vector3d& axis_W) const;

  /// Intervals within and around Project(axis_W), cheaper to find: exact for a box; for a
  /// cylinder or a barrel, the projections of its round shape with the polygon's inner and
  /// outer radii (cos(π/segments) and 1 times the vertices'), no search for the extreme
  /// vertex; for other hulls the centroid's projection and the bounding box's. Both hold to
  /// within rounding (below 1e-12 m on a unit axis).
  struct ProjectionBounds {
    Interval inner;  ///< within Project(axis_W)
    Interval outer;  ///< around it
  };
  ProjectionBounds BoundProjection(const Eigen::Vector3d& axis_W) const;
  /// BoundProjection of `count` unit axes at once, axis i being (x[i], y[i], z[i]), in loops
  /// that the compiler vectorises: its inner interval is inner_center[i] ± inner_reach[i]
  /// and its outer one outer_center[i] ± outer_reach[i].
  struct BoundColumns {
    double* inner_center;
    double* inner_reach;
    double* outer_center;
    double* outer_reach;
  };
  void BoundProjections(const double* x, const double* y, const double* z, size_t count, const BoundColumns& out) const;
  /// A cylinder or a barrel: BoundProjection is cheaper than Project and close to it.
  bool has_round_bounds() const { return std::holds_alternative<internal::RingSupport>(support_); }
  /// A box's frame and half sizes, nullptr for any other polyhedron; its centre is
  /// box_center().
  const internal::BoxSupport* box() const { return std::get_if<internal::BoxSupport>(&support_); }
  /// The centre of a box (meaningful only when box() is not nullptr).
  const Eigen::Vector3d& box_center() const { return p_WB_; }

  /// Moves the polyhedron by t_W; normals and directions are unchanged.
  void Translate(const Eigen::Vector3d& t_W);

  /// The polyhedron moved rigidly by X (a rotation then a translation, both in the world
  /// frame): the same faces, edges and families, their vectors turned. FromShape(shape, X_WB)
  /// is the shape built once at the origin, then Transformed(X_WB).
  ConvexPolyhedron Transformed(const Eigen::Isometry3d& X) const;

 private:
  ConvexPolyhedron() = default;
  /// A box, cylinder or barrel at the origin of its own frame.
  static ConvexPolyhedron AtOrigin(const Shape& shape);
  void BuildFromHull(const std::vector<Eigen::Vector3d>& points_W);
  // Builds from face loops (counter-clockwise seen from outside) over `points_W`, merging
  // coplanar faces, and validates the result. @throws InputError.
  void BuildFromLoops(const std::vector<Eigen::Vector3d>& points_W, const std::vector<std::vector<int>>& loops);

  std::vector<Eigen::Vector3d> vertices_W_;
  std::vector<Face> faces_;
  std::vector<Edge> edges_;
  std::vector<Eigen::Vector3d> unique_normals_W_;
  std::vector<EdgeFamily> edge_families_;
  EdgeFamilyColumns family_columns_;
  Eigen::Vector3d centroid_W_ = Eigen::Vector3d::Zero();
  double volume_ = 0.0;
  Eigen::AlignedBox3d bounding_box_W_;
  internal::Support support_;
  Eigen::Vector3d p_WB_ = Eigen::Vector3d::Zero();  // origin of the closed-form support
};

}  // namespace pilesafe
