#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/contact/contact.h"
#include "core/geometry/convex_polyhedron.h"
#include "core/support/statics.h"

namespace pilesafe {

struct SupportOptions {
  double contact_tolerance = 0.002;  ///< ε of DESIGN.md, metres
  double friction_max = 0.8;         ///< μ of every contact's Coulomb cone
};

/// Why a scene cannot be analysed: two objects penetrating by more than ε (refine first),
/// or an object that cannot rest even with nothing removed.
struct Inconsistency {
  int object = -1;
  int other = -1;  ///< the penetrated object, or -1
  std::string reason;
};

/// Support analysis of a complete set of objects (thesis §5.2) under DESIGN.md's statics
/// model: uniform density, forces at the vertices of each contact polygon or segment (or at
/// its point) inside Coulomb cones of μ = friction_max, pushing only, normal-only on
/// (near-)vertical planes (|n_z| < kVerticalPlaneBound). Static objects never move.
///
/// The analyzer owns its polyhedra and contact network; queries are const and may run on
/// several threads at once.
class SupportAnalyzer {
 public:
  /// Finds the contact network. @pre is_static.size() == polyhedra.size().
  SupportAnalyzer(std::vector<ConvexPolyhedron> polyhedra, std::vector<bool> is_static,
                  SupportOptions options);

  const std::vector<ConvexPolyhedron>& polyhedra() const { return polyhedra_; }
  const std::vector<bool>& is_static() const { return is_static_; }
  const std::vector<Contact>& contacts() const { return contacts_; }

  /// The objects in contact with x, sorted, each once.
  std::vector<int> Neighbours(int x) const;

  /// ACT(upper, lower) pairs (Proposition 5.1), sorted.
  std::vector<std::pair<int, int>> Act() const;

  /// The first reason the scene cannot be analysed, or std::nullopt. An object whose rest
  /// is only marginal (see EquilibriumResult) is given the benefit of the doubt here.
  std::optional<Inconsistency> FindInconsistency() const;

  /// Whether movable object x can rest when the objects flagged in `gone` are removed and
  /// every other object is held where it is.
  EquilibriumResult CheckObject(int x, const std::vector<bool>& gone) const;

  /// Direct SUPP(Z, X) (thesis Algorithm 5.2): with Z removed and every other object held,
  /// X cannot rest. Pairs (Z, X) sorted; analyses run in parallel over X.
  std::vector<std::pair<int, int>> DirectSupport() const;

  /// would_move(z): the objects that lose equilibrium when z is removed, then when those
  /// are removed too, until nothing changes. Objects in `held` never move (a second arm
  /// holds them). Sorted indices.
  std::vector<int> WouldMove(int z, const std::vector<int>& held = {}) const;

 private:
  std::vector<ConvexPolyhedron> polyhedra_;
  std::vector<bool> is_static_;
  SupportOptions options_;
  std::vector<Contact> contacts_;
  std::vector<std::vector<int>> contacts_of_;  // contact indices per object
};

}  // namespace pilesafe
