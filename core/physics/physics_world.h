#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/model_defaults.h"
#include "core/scene/scene.h"

namespace pilesafe {

/// Physics settings of the simulated cell. SI units.
struct PhysicsOptions {
  double time_step = 1.0 / 240.0;  ///< seconds per fixed step
  int solver_iterations = 30;
  /// Bullet's collision margin, metres (Bullet's default is 4 cm). Hulls are shrunk by it
  /// and boxes carry it inside, so faces are exact and only edges and corners end rounded
  /// by it: a box corner then stands out of Bullet's shape by (√3 − 1)·margin, 0.7 mm here,
  /// within docs/design.md's ε/2 for settled piles.
  double margin = 0.001;
  /// Coulomb coefficient of every body when the scene gives none. Bullet multiplies the two
  /// bodies' values, so each gets √μ to make every pair's combined coefficient μ. Bullet's
  /// friction is not the exact cone: see two_friction_directions.
  double friction = kDefaultFrictionMax;
  /// Bullet's solver resists sliding at each contact point along one tangent direction only
  /// (that of the sliding velocity; its default). With two (SOLVER_USE_2_FRICTION_DIRECTIONS)
  /// each point's friction is a pyramid, and a loaded pile no longer creeps: see
  /// OraclePhysics. Off by default (the generator drops and settles with one; its rest
  /// check runs the oracle's physics).
  bool two_friction_directions = false;
  double density = 300.0;  ///< kg/m³, for objects without a mass
  double linear_damping = 0.05;
  double angular_damping = 0.05;
  /// Let bodies slower than 5 cm/s and 0.2 rad/s for 2 s sleep (pile generation). Off, every
  /// body stays awake, so that removing a support always lets its load move (the oracle).
  bool allow_sleep = false;
};

/// When a world counts as settled.
struct SettleCriteria {
  double max_linear = 5e-3;   ///< m/s, of every body that counts
  double max_angular = 5e-2;  ///< rad/s
  /// Bodies whose centre is outside this box do not count (they have left the scene: an
  /// object rolling away over the ground). Empty (the default): every body counts.
  Eigen::AlignedBox3d region;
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
  /// Takes object i out of the world (its index stays valid, it simply no longer collides)
  /// and wakes every body.
  void Remove(int i);

  /// Advances the simulation by `seconds` in fixed steps.
  void Step(double seconds);

  Pose pose(int i) const;
  /// Puts movable body i at `pose` at rest; it stays free to move from there.
  void Place(int i, const Pose& pose);
  double linear_speed(int i) const;   ///< m/s
  double angular_speed(int i) const;  ///< rad/s
  int size() const;
  bool present(int i) const;
  /// Bullet's world-frame bounding box of body i (margin included).
  Eigen::AlignedBox3d bounding_box(int i) const;

  /// Sets the damping of every body (a settled state is a valid rest whatever the damping).
  void SetDamping(double linear, double angular);

  /// Steps until every present movable body that counts is slower than the criteria's
  /// speeds for 0.25 s, or `max_seconds` elapse. Returns whether it came to rest.
  bool Settle(double max_seconds, const SettleCriteria& criteria = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The diagonal of a uniform solid polyhedron's inertia tensor about `centre`, per kilogram
/// (m²), in the polyhedron's frame: its principal moments when the frame's axes are
/// principal, as for a cylinder or a barrel about its centre.
Eigen::Vector3d InertiaDiagonalPerKg(const ConvexPolyhedron& polyhedron, const Eigen::Vector3d& centre);

/// Settles for up to half of `max_seconds`; when the pile keeps rocking, settles again for the
/// other half with heavy damping (a state it comes to rest in is a valid rest whatever the
/// damping), then restores `physics`' damping. Returns whether it came to rest.
bool SettleDamped(PhysicsWorld& world, double max_seconds, const PhysicsOptions& physics,
                  const SettleCriteria& criteria = {});

}  // namespace pilesafe
