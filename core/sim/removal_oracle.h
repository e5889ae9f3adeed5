#pragma once

#include <cstdint>
#include <vector>

#include "core/physics/physics_world.h"
#include "core/scene/scene.h"

namespace pilesafe {

/// Physics fine enough to judge a removal: 1 kHz steps, 50 solver iterations, and friction
/// along two tangent directions at every contact point. With Bullet's default of one, a
/// loaded pile creeps after a removal although nothing loses its support — about 1 cm/s at
/// the generator's 240 Hz, still up to 2.5 cm/s for some boxes at 1 kHz — and the 2 cm
/// threshold takes that creep for motion. The creep halves with each halving of the time
/// step; a real fall does not (docs/evaluation/support.md, *The oracle's creep*).
PhysicsOptions OraclePhysics();

/// The physics engine that judges a removal: Bullet (the engine that builds the piles and runs
/// the simulated cell) or MuJoCo (MujocoWorld), a second, independent judge.
enum class PhysicsEngine { kBullet, kMujoco };

/// Physics' answer to "does removing X make Y move": independent of every pilesafe algorithm.
struct OracleOptions {
  double seconds = 2.0;           ///< simulated after each removal
  double move_threshold = 0.02;   ///< metres of centre displacement that count as moving
  double turn_threshold_deg = 5;  ///< degrees of rotation that count as moving
  PhysicsOptions physics = OraclePhysics();
  PhysicsEngine engine = PhysicsEngine::kBullet;
};

struct Removal {
  int removed = -1;        ///< -1: nothing removed (the baseline)
  std::vector<int> moved;  ///< sorted indices into the objects
};

/// The movable objects of `before` (other than `skip`) that `world`, simulated from them,
/// has moved or turned past the thresholds of `options`. Sorted indices.
std::vector<int> MovedObjects(const std::vector<SceneObject>& before, const PhysicsWorld& world, int skip,
                              const OracleOptions& options);

/// For each index in `removals` (movable objects of `objects`): a fresh world of
/// `options.engine`, that object
/// taken out, `seconds` simulated, and the objects that moved or turned past the
/// thresholds. removed = -1 runs the baseline: what moves with nothing removed. The
/// removals run in parallel over the cores; results are in the order of `removals`.
std::vector<Removal> RunRemovalOracle(const std::vector<SceneObject>& objects, const std::vector<int>& removals,
                                      const OracleOptions& options);

/// The movable objects that move (past the thresholds of `options`) with nothing removed in
/// any of `runs` worlds whose movable objects start from poses jittered at random by up to
/// `jitter` metres along each axis (and turned by up to jitter / 1 m radians about a random
/// axis): objects at rest only at a knife's edge, which any jolt — a removal anywhere near —
/// tips, whatever holds them up. Seeded: the same arguments give the same answer.
std::vector<int> FragileObjects(const std::vector<SceneObject>& objects, double jitter, int runs, std::uint64_t seed,
                                const OracleOptions& options);

}  // namespace pilesafe
