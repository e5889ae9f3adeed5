#pragma once

#include <memory>
#include <vector>

#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>

namespace pilesafe {

/// A Bullet convex shape for a solid of revolution's hull — a cylinder's or a barrel's:
/// rings of `segments` vertices at the angles 2πk/segments around the local z axis, centred
/// on the origin, with planar end caps; shrunk by Bullet's collision margin (every face plane
/// moved inwards by it, exactly), so that the margin gives back the true faces.
///
/// Its support point costs a few dot products where btConvexHullShape scans every vertex,
/// and it has exactly 2 or 3 rings of vertices: btConvexHullComputer's shrink splits a
/// barrel's 108 vertices into 224, and scanning them took half of pile generation's time.
/// Internal to core/sim.
class RingHullShape final : public btConvexInternalAabbCachingShape {
 public:
  struct Ring {
    double radius;  ///< of the circle through the ring's vertices, metres
    double z;       ///< metres
  };

  /// `rings` from the bottom cap to the top cap, z increasing. `margin`: Bullet's collision
  /// margin, metres, which the shape gets; the hull is shrunk by as much, capped at a
  /// quarter of the distance from the centre to the nearest face (as Bullet's shrink clamp),
  /// so that a thin shape keeps a core. `inertia_per_kg`: the principal moments of inertia
  /// about the centre per kilogram (the frame's axes are principal by symmetry).
  RingHullShape(const std::vector<Ring>& rings, int segments, double margin, const btVector3& inertia_per_kg);

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& direction) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* directions, btVector3* out,
                                                         int count) const override;
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  const char* getName() const override { return "RingHull"; }

  /// Ring r's vertex k at r · segments + k.
  const std::vector<btVector3>& vertices() const { return vertices_; }

 private:
  std::vector<btVector3> vertices_;
  std::vector<double> cos_, sin_;   // of vertex k's angle at index k + 1, k = −1 … segments
  std::vector<double> radius_, z_;  // of each ring
  int segments_;
  btVector3 inertia_per_kg_;
};

}  // namespace pilesafe
