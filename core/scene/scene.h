#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/model_defaults.h"
#include "core/geometry/bodies.h"
#include "core/geometry/convex_polyhedron.h"
#include "core/geometry/pose.h"
#include "core/geometry/shape.h"

namespace pilesafe {

/// A pose's 6×6 covariance, row-major over x, y, z (m²) and rotations about the fixed world
/// x, y, z axes (rad²), as ROS 2's PoseWithCovariance. All zeros: the pose is exact.
using PoseCovariance = std::array<double, 36>;

/// The covariance of independent Gaussian errors: σ_t (metres) on each position component
/// and σ_r (radians) on each roll-pitch-yaw angle.
PoseCovariance DiagonalPoseCovariance(double sigma_t, double sigma_r);

/// One object of a pile, or a static part of the container (docs/design.md, "Scene files").
struct SceneObject {
  std::string id;
  bool is_static = false;
  Shape shape;
  Pose pose;                         ///< X_WB: object frame B, centred on the shape, to world
  std::optional<double> mass;        ///< kg, for the simulator
  std::optional<double> friction;    ///< Coulomb coefficient, for the simulator
  std::string surface;               ///< "carton", "metal", "rubber" or empty
  PoseCovariance pose_covariance{};  ///< of `pose`; all zeros: exact
  std::string object_class;          ///< "box", "tire", "floor", ...; empty: ObjectClass() derives it
  bool operator==(const SceneObject&) const = default;
};

struct Scene {
  static constexpr double kDefaultFrictionMax = pilesafe::kDefaultFrictionMax;
  static constexpr double kDefaultContactTolerance = pilesafe::kDefaultContactTolerance;  // metres
  static constexpr int kMaxObjects = 10000;

  std::string name;
  double friction_max = kDefaultFrictionMax;
  double contact_tolerance = kDefaultContactTolerance;  ///< ε of docs/design.md, metres
  bool complete = true;                                 ///< the objects are the whole pile (CSO) or a detection (ICSO)
  std::vector<SceneObject> objects;

  /// Index of the object with this id in `objects`, or std::nullopt.
  std::optional<int> FindObject(std::string_view id) const;
  bool operator==(const Scene&) const = default;
};

/// `object_class` when set, else "container" for a static object and the shape's kind
/// ("box", "cylinder", ...) for a movable one.
std::string ObjectClass(const SceneObject& object);

/// Checks what the file format alone cannot: ids present and unique, shapes valid,
/// poses finite with unit quaternions, pose covariances finite, symmetric and positive
/// semi-definite, tolerances finite and positive, at most Scene::kMaxObjects objects. Messages start with `source` and
/// name the object.
/// @throws InputError on the first problem found.
void ValidateScene(const Scene& scene, std::string_view source);

/// ValidateScene's checks of one list of objects; `field` names the list in messages
/// ("objects", "truth.objects").
/// @throws InputError on the first problem found.
void ValidateObjects(const std::vector<SceneObject>& objects, std::string_view source, std::string_view field);

/// The objects' polyhedra in the world frame, in the order of `objects`.
/// @throws InputError naming the object whose shape is degenerate.
std::vector<ConvexPolyhedron> BuildPolyhedra(const std::vector<SceneObject>& objects, std::string_view source);

/// BuildPolyhedra's polyhedra with each object's `is_static`.
/// @throws InputError naming the object whose shape is degenerate.
Bodies BuildBodies(const std::vector<SceneObject>& objects, std::string_view source);

/// Each object's mass, kg: its `mass` where given, else its volume (from `polyhedra`, in
/// the same order) times the mean density of the objects whose mass is given, or times
/// kDefaultDensity when none is.
std::vector<double> ObjectMasses(const std::vector<SceneObject>& objects,
                                 const std::vector<ConvexPolyhedron>& polyhedra);

constexpr double kDefaultDensity = 200.0;  ///< kg/m³, a loaded carton

}  // namespace pilesafe
