#include "core/geometry/shape.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/common/format.h"
#include "core/common/input_error.h"

namespace pilesafe {
namespace {

bool IsPositive(double x) { return std::isfinite(x) && x > 0.0 && x <= kMaxExtent; }

void CheckSegments(const char* kind, int segments) {
  if (segments < 3 || segments > kMaxSegments) {
    throw InputError(fmt::format("{} has {} segments; 3 to {} are allowed", kind, segments, kMaxSegments));
  }
}

void AppendRing(double radius, double z, int segments, std::vector<Eigen::Vector3d>* points) {
  for (int k = 0; k < segments; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / segments;
    points->emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
  }
}

}  // namespace

std::string ShapeKindName(const Shape& shape) {
  static constexpr const char* kNames[] = {"box", "cylinder", "barrel", "convex"};
  return kNames[shape.index()];
}

void ValidateShape(const Shape& shape) {
  if (const auto* box = std::get_if<Box>(&shape)) {
    if (!(IsPositive(box->size.x()) && IsPositive(box->size.y()) && IsPositive(box->size.z()))) {
      throw InputError(
          fmt::format("box size {} has a non-positive, non-finite or absurd (> 1 km) edge", FormatVector(box->size)));
    }
  } else if (const auto* cylinder = std::get_if<Cylinder>(&shape)) {
    if (!IsPositive(cylinder->radius) || !IsPositive(cylinder->height)) {
      throw InputError(
          fmt::format("cylinder radius {} and height {} must be positive", cylinder->radius, cylinder->height));
    }
    CheckSegments("cylinder", cylinder->segments);
  } else if (const auto* barrel = std::get_if<Barrel>(&shape)) {
    if (!IsPositive(barrel->end_radius) || !IsPositive(barrel->mid_radius) || !IsPositive(barrel->height)) {
      throw InputError(fmt::format("barrel end_radius {}, mid_radius {} and height {} must be positive",
                                   barrel->end_radius, barrel->mid_radius, barrel->height));
    }
    if (barrel->mid_radius < barrel->end_radius) {
      throw InputError(fmt::format("barrel mid_radius {} is smaller than end_radius {}: the barrel would not be convex",
                                   barrel->mid_radius, barrel->end_radius));
    }
    CheckSegments("barrel", barrel->segments);
  } else {
    const auto& convex = std::get<Convex>(shape);
    if (convex.vertices_B.size() > static_cast<size_t>(kMaxConvexVertices)) {
      throw InputError(fmt::format("convex shape has {} vertices; at most {} are allowed", convex.vertices_B.size(),
                                   kMaxConvexVertices));
    }
    if (convex.vertices_B.size() < 4) {
      throw InputError(fmt::format("convex shape has {} vertices; at least 4 are needed", convex.vertices_B.size()));
    }
    for (const auto& v : convex.vertices_B) {
      if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxExtent) {
        throw InputError(fmt::format("convex vertex {} is not finite or beyond {} m", FormatVector(v), kMaxExtent));
      }
    }
  }
}

int RingSize(const Shape& shape) {
  if (std::holds_alternative<Box>(shape)) return 4;
  if (const auto* cylinder = std::get_if<Cylinder>(&shape)) return cylinder->segments;
  if (const auto* barrel = std::get_if<Barrel>(&shape)) return barrel->segments;
  return 0;
}

std::vector<Eigen::Vector3d> ShapePoints(const Shape& shape) {
  std::vector<Eigen::Vector3d> points;
  if (const auto* box = std::get_if<Box>(&shape)) {
    // Two rings of four corners, counter-clockwise about +z: a prism over a rectangle.
    const Eigen::Vector3d h = box->size / 2.0;
    for (double z : {h.z(), -h.z()}) {
      points.emplace_back(h.x(), h.y(), z);
      points.emplace_back(-h.x(), h.y(), z);
      points.emplace_back(-h.x(), -h.y(), z);
      points.emplace_back(h.x(), -h.y(), z);
    }
  } else if (const auto* cylinder = std::get_if<Cylinder>(&shape)) {
    AppendRing(cylinder->radius, cylinder->height / 2.0, cylinder->segments, &points);
    AppendRing(cylinder->radius, -cylinder->height / 2.0, cylinder->segments, &points);
  } else if (const auto* barrel = std::get_if<Barrel>(&shape)) {
    AppendRing(barrel->end_radius, barrel->height / 2.0, barrel->segments, &points);
    AppendRing(barrel->mid_radius, 0.0, barrel->segments, &points);
    AppendRing(barrel->end_radius, -barrel->height / 2.0, barrel->segments, &points);
  } else {
    points = std::get<Convex>(shape).vertices_B;
  }
  return points;
}

}  // namespace pilesafe
