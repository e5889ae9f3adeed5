#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/scene/scene.h"

namespace pilesafe {

/// Physics settings of the simulated cell. SI units.
struct PhysicsOptions {
  double time_step = 1.0 / 240.0;  ///< seconds per fixed step
  int solver_iterations = 30;
  /// Bullet's collision margin, metres. Hulls are shrunk by it, so the margin restores the
  /// true faces (edges and corners end rounded by it); boxes keep their exact shape.
  double margin = 0.004;
  /// Coulomb coefficient of every body when the scene gives none. Bullet multiplies the two
  /// bodies' values, so each gets √μ to make every pair's combined coefficient μ. Bullet's
  /// friction model is a pyramid (two tangent directions), not the exact cone.
  double friction = 0.8;
  double density = 300.0;  ///< kg/m³, for objects without a mass
};

/// A Bullet (double precision) world of a scene's objects: static ones fixed, movable ones
/// dynamic, gravity (0, 0, −9.81). Poses come back in the scene's convention (object frame
/// centred on the shape). Owns everything it creates.
class PhysicsWorld {
 public:
  /// @throws InputError when an object's shape cannot be built.
  PhysicsWorld(const std::vector<SceneObject>& objects, const PhysicsOptions& options);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Adds a movable object (appended after the existing ones); returns its index.
  int Add(const SceneObject& object);
  /// Takes object i out of the world (its index stays valid, it simply no longer collides).
  void Remove(int i);

  /// Advances the simulation by `seconds` in fixed steps.
  void Step(double seconds);

  Pose pose(int i) const;
  double linear_speed(int i) const;   ///< m/s
  double angular_speed(int i) const;  ///< rad/s
  int size() const;

  /// Steps until every present movable body is slower than the thresholds for 0.25 s, or
  /// `max_seconds` elapse. Returns whether it came to rest.
  bool Settle(double max_seconds, double max_linear = 2e-3, double max_angular = 2e-2);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pilesafe
