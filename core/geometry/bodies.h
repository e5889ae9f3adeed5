#pragma once

#include <vector>

#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {

/// A pile's geometry as the analyses take it: each object's polyhedron in the world frame and
/// whether it is static (a part of the container, never moved), in one order, the scene's.
/// The indices every analysis reports (contacts, pairs, relations) are indices into it.
/// A value type; copying it copies the polyhedra.
class Bodies {
 public:
  Bodies() = default;
  /// @throws ContractViolation unless both lists have one entry per object.
  Bodies(std::vector<ConvexPolyhedron> polyhedra, std::vector<bool> is_static);

  int size() const { return static_cast<int>(polyhedra_.size()); }
  bool empty() const { return polyhedra_.empty(); }
  const std::vector<ConvexPolyhedron>& polyhedra() const { return polyhedra_; }
  const std::vector<bool>& is_static() const { return is_static_; }

  /// Appends an object; its index is the size before.
  void Add(ConvexPolyhedron polyhedron, bool is_static);
  /// Moves object i by t_W (metres, world frame), as a refinement's translation.
  /// @throws ContractViolation for an index out of range.
  void Translate(int i, const Eigen::Vector3d& t_W);

 private:
  std::vector<ConvexPolyhedron> polyhedra_;
  std::vector<bool> is_static_;
};

}  // namespace pilesafe
