#include "core/scene/scene.h"

#include <cmath>
#include <set>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "core/common/format.h"
#include "core/common/input_error.h"

namespace pilesafe {
namespace {

// Why a pose covariance is unusable, or empty when it is fine.
std::string CovarianceProblem(const PoseCovariance& c) {
  const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> m(c.data());
  if (!m.allFinite()) return "is not finite";
  const double scale = m.cwiseAbs().maxCoeff();
  if (scale == 0.0) return {};
  constexpr double kRelativeTolerance = 1e-9;  // rounding of values written as decimal text
  const double asymmetry = (m - m.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > kRelativeTolerance * scale) {
    return fmt::format("is not symmetric (entries differ from their transposes by up to {})", asymmetry);
  }
  const double least =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(m, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (least < -kRelativeTolerance * scale) {
    return fmt::format("is not positive semi-definite (eigenvalue {})", least);
  }
  return {};
}

}  // namespace

void ValidateObjects(const std::vector<SceneObject>& objects, std::string_view source, std::string_view list) {
  if (objects.size() > static_cast<size_t>(Scene::kMaxObjects)) {
    throw InputError(
        fmt::format("{}: {} {}, more than the limit of {}", source, objects.size(), list, Scene::kMaxObjects));
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& object = objects[i];
    if (object.id.empty()) {
      throw InputError(fmt::format("{}: {}[{}] has no id", source, list, i));
    }
    const auto fail = [&](const std::string& what) {
      throw InputError(fmt::format("{}: object \"{}\": {}", source, object.id, what));
    };
    if (!ids.insert(object.id).second) fail(fmt::format("duplicate id in {}", list));
    try {
      ValidateShape(object.shape);
    } catch (const InputError& e) {
      fail(e.what());
    }
    if (!object.pose.p_WB.allFinite() || object.pose.p_WB.cwiseAbs().maxCoeff() > kMaxExtent) {
      fail(fmt::format("position {} is not finite or beyond {} m", FormatVector(object.pose.p_WB), kMaxExtent));
    }
    const double norm = object.pose.q_WB.norm();
    if (!object.pose.q_WB.coeffs().allFinite() || std::abs(norm - 1.0) > 1e-9) {
      fail(fmt::format("orientation {} is not a unit quaternion", FormatVector(object.pose.q_WB.coeffs())));
    }
    if (object.mass && !(std::isfinite(*object.mass) && *object.mass > 0.0)) {
      fail(fmt::format("mass {} must be positive", *object.mass));
    }
    if (object.friction && !(std::isfinite(*object.friction) && *object.friction >= 0.0)) {
      fail(fmt::format("friction {} must be non-negative", *object.friction));
    }
    if (const std::string problem = CovarianceProblem(object.pose_covariance); !problem.empty()) {
      fail("pose_covariance " + problem);
    }
    if (!object.surface.empty() && object.surface != "carton" && object.surface != "metal" &&
        object.surface != "rubber") {
      fail(fmt::format("surface \"{}\" is not one of carton, metal, rubber", object.surface));
    }
  }
}

PoseCovariance DiagonalPoseCovariance(double sigma_t, double sigma_r) {
  PoseCovariance c{};
  for (int i = 0; i < 6; ++i) c[i * 6 + i] = i < 3 ? sigma_t * sigma_t : sigma_r * sigma_r;
  return c;
}

std::string ObjectClass(const SceneObject& object) {
  if (!object.object_class.empty()) return object.object_class;
  return object.is_static ? "container" : ShapeKindName(object.shape);
}

std::optional<int> Scene::FindObject(std::string_view id) const {
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].id == id) return static_cast<int>(i);
  }
  return std::nullopt;
}

void ValidateScene(const Scene& scene, std::string_view source) {
  // No pair of real surfaces grips with a coefficient near 10; far beyond it the statics'
  // friction cones turn numerically degenerate and its search slow.
  constexpr double kFrictionMaxBound = 10.0;
  if (!(scene.friction_max >= 0.0 && scene.friction_max <= kFrictionMaxBound)) {
    throw InputError(
        fmt::format("{}: friction_max {} is not within [0, {}]", source, scene.friction_max, kFrictionMaxBound));
  }
  if (!(std::isfinite(scene.contact_tolerance) && scene.contact_tolerance > 0.0)) {
    throw InputError(
        fmt::format("{}: contact_tolerance {} must be finite and positive", source, scene.contact_tolerance));
  }
  ValidateObjects(scene.objects, source, "objects");
}

std::vector<ConvexPolyhedron> BuildPolyhedra(const std::vector<SceneObject>& objects, std::string_view source) {
  std::vector<ConvexPolyhedron> polyhedra;
  polyhedra.reserve(objects.size());
  for (const auto& object : objects) {
    try {
      polyhedra.push_back(ConvexPolyhedron::FromShape(object.shape, object.pose));
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: object \"{}\": {}", source, object.id, e.what()));
    }
  }
  return polyhedra;
}

Bodies BuildBodies(const std::vector<SceneObject>& objects, std::string_view source) {
  std::vector<bool> is_static;
  is_static.reserve(objects.size());
  for (const auto& object : objects) is_static.push_back(object.is_static);
  return Bodies(BuildPolyhedra(objects, source), std::move(is_static));
}

std::vector<double> ObjectMasses(const std::vector<SceneObject>& objects,
                                 const std::vector<ConvexPolyhedron>& polyhedra) {
  double given_mass = 0.0, given_volume = 0.0;
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].mass) {
      given_mass += *objects[i].mass;
      given_volume += polyhedra[i].volume();
    }
  }
  const double density = given_volume > 0.0 ? given_mass / given_volume : kDefaultDensity;
  std::vector<double> masses;
  for (size_t i = 0; i < objects.size(); ++i)
    masses.push_back(objects[i].mass.value_or(density * polyhedra[i].volume()));
  return masses;
}

}  // namespace pilesafe
