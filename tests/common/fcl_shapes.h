#pragma once

#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "core/geometry/convex_polyhedron.h"

namespace pilesafe::test {

/// The same shape as FCL geometry in the shape's own frame: fcl::Box for boxes (FCL's
/// specialised box–box), fcl::Convex with our polyhedron's vertices and faces otherwise.
inline std::shared_ptr<fcl::CollisionGeometryd> ToFcl(const Shape& shape) {
  if (const auto* box = std::get_if<Box>(&shape)) {
    return std::make_shared<fcl::Boxd>(box->size.x(), box->size.y(), box->size.z());
  }
  const auto local = ConvexPolyhedron::FromShape(shape, Pose{});
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(local.vertices());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& face : local.faces()) {
    faces->push_back(static_cast<int>(face.loop.size()));
    faces->insert(faces->end(), face.loop.begin(), face.loop.end());
  }
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(local.faces().size()), faces);
}

}  // namespace pilesafe::test
