#pragma once

namespace pilesafe {

/// The contact tolerance ε of docs/design.md ("The contact tolerance ε"), metres: the default
/// of every scene, analysis and generator that takes one.
inline constexpr double kDefaultContactTolerance = 0.002;

/// The Coulomb coefficient μ of every contact's friction cone by default (docs/design.md,
/// "The statics"), and the simulator's friction where a scene gives none.
inline constexpr double kDefaultFrictionMax = 0.8;

}  // namespace pilesafe
