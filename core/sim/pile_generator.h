#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/common/model_defaults.h"
#include "core/physics/physics_world.h"
#include "core/scene/scene.h"
#include "core/scene/scene_file.h"

namespace pilesafe {

/// How to generate a pile (thesis §4.3, §5.5: objects dropped into the container with a
/// physics engine until they rest).
///
/// Sizes, uniform: boxes 0.2–0.8 m edges; cylinders radius 0.1–0.4 m, height 0.2–1.0 m;
/// barrels end radius 0.1–0.35 m, mid radius 1.05–1.25 × end, height 0.3–1.0 m; the
/// thesis' objects alike: cartons 0.59 × 0.57 × 0.55 m, tires P205/55R16 (cylinders of
/// radius 0.316 m and height 0.205 m, rubber, class "tire"); 36 segments. Densities, uniform: boxes (carton) 50–250
/// kg/m³, cylinders and barrels 150–600 (tires 130–150) kg/m³. Per-object friction uniform in [0.75, 1] × friction_max.
/// Surfaces: boxes carton, barrels metal, cylinders metal or (one in three) rubber.
struct PileOptions {
  std::string kind = "mix";  ///< box, cylinder, barrel, carton, tire or mix (box, cylinder, barrel equally likely)
  int objects = 10;          ///< 1 to 100
  std::uint64_t seed = 1;
  double friction_max = kDefaultFrictionMax;
  double contact_tolerance = kDefaultContactTolerance;  ///< ε; the settled pile must penetrate by less than ε/2
  /// A try is redone when objects still roll out of the open end or stand above the ceiling
  /// after 6 rounds of dropping them again, when its pile still moves with every body awake
  /// (> 2 cm or 5° at any moment of 2 s with the oracle's physics) in 8 checks in a row, or when it
  /// penetrates by ε/2 or more.
  int max_tries = 8;
  double max_settle_seconds = 30.0;  ///< per settling phase (simulated), damped after half
  PhysicsOptions physics;
};

/// No try of GeneratePile gave a pile at rest; what() lists why each try failed.
struct NoSettledPile : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A settled pile inside the container's walls (which come first in `scene.objects`,
/// static), with how it was made in `generator`. The same options give the same scene on the
/// same binary and machine.
/// @throws InputError for bad options; NoSettledPile when no try succeeds.
SceneFile GeneratePile(const PileOptions& options);

/// Largest penetration between any two objects (exact SAT), metres.
double MaxPenetration(const std::vector<SceneObject>& objects);

}  // namespace pilesafe
