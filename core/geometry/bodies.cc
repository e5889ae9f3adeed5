#include "core/geometry/bodies.h"

#include <utility>

#include "core/common/demand.h"

namespace pilesafe {

Bodies::Bodies(std::vector<ConvexPolyhedron> polyhedra, std::vector<bool> is_static)
    : polyhedra_(std::move(polyhedra)), is_static_(std::move(is_static)) {
  PILESAFE_DEMAND(polyhedra_.size() == is_static_.size(), "one static flag per polyhedron");
}

void Bodies::Add(ConvexPolyhedron polyhedron, bool is_static) {
  polyhedra_.push_back(std::move(polyhedron));
  is_static_.push_back(is_static);
}

void Bodies::Translate(int i, const Eigen::Vector3d& t_W) {
  PILESAFE_DEMAND(i >= 0 && i < size(), "an object of the pile");
  polyhedra_[static_cast<size_t>(i)].Translate(t_W);
}

}  // namespace pilesafe
