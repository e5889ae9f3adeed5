#pragma once

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/model_defaults.h"
#include "core/contact/contact.h"
#include "core/geometry/bodies.h"
#include "core/geometry/convex_polyhedron.h"
#include "core/support/act.h"
#include "core/support/statics.h"

namespace pilesafe {

struct SupportOptions {
  double contact_tolerance = kDefaultContactTolerance;  ///< ε of docs/design.md, metres
  double friction_max = kDefaultFrictionMax;            ///< μ of every contact's Coulomb cone
  /// How far the cascade looks for joint equilibrium. 0: each object alone, every other
  /// object held where it is with unbounded forces (thesis Algorithm 5.2). k ≥ 1: an object
  /// that can rest alone must also rest jointly with its movable neighbours up to k
  /// contacts away, each of which then pushes only as hard as its own weight and
  /// equilibrium allow (objects further out are held; see bound_outside_pushes).
  int joint_hops = 1;
  /// A removal is not quasi-static: the arm pulls, neighbours give way, contacts slip. So
  /// the cascade asks an object that could rest before the removal with friction up to
  /// friction_margin·μ on its contacts with movable objects (μ on static ones) to rest with
  /// that much after it; one that needed more, with μ. 1: no margin, as the thesis.
  /// Chosen on generated piles against the removal oracle (docs/evaluation/support.md).
  double friction_margin = 0.5;
  /// Friction on a steep contact needs a squeeze, and a squeeze needs a load that presses
  /// the two objects together; when a removal takes away what an object rested on, nothing
  /// in a pile of rigid bodies preloads its contacts with its neighbours' sides. So the
  /// cascade also asks an object that could rest before the removal with contacts whose
  /// |n_z| is below this (planes within asin(steep_normal_only) of vertical) carrying normal
  /// force only to rest that way after it. At most kVerticalPlaneBound: no such rule.
  /// Chosen on generated piles against the removal oracle (docs/evaluation/support.md).
  double steep_normal_only = 0.2;
  /// The thesis' model instead of docs/design.md's: each contact pushes at one point, the centroid
  /// of its point-set, so no contact resists twisting (for comparison; off by default).
  bool single_point_of_action = false;
  /// In a joint equilibrium, a movable object outside the neighbourhood (not held by an
  /// arm) presses on it no harder in all than the weight it carries: its own and that of
  /// every object above it (ACT, transitively, with nothing removed: an over-estimate once
  /// objects above it are gone). False: such objects push without bound, as
  /// if held. Off by default: on generated piles it lowered no dangerous rate and cost
  /// precision and time (docs/evaluation/support.md, *The clamps*); a lever can press harder than the weight
  /// it carries.
  bool bound_outside_pushes = false;
  /// A clamp: an object left on an edge or a point by a removal, which the statics lets the
  /// objects above it (held, or pushed on by held ones) press against what is left below.
  /// In physics those objects ride on it and it falls. So the cascade asks an object that
  /// could rest alone before the removal without pushes from movable objects above it (ACT)
  /// to rest that way after it. The price is a lever: a load on an object's far side can
  /// truly hold it (tests/data/plank_levered_by_heavy_stack.json). Chosen on generated
  /// piles against the removal oracle (docs/evaluation/support.md).
  bool unpressed_rest = true;
  /// A wedge: an object left between the near-vertical sides of its neighbours, held by
  /// normal forces whose small upward part the held neighbours make as large as its weight
  /// needs (a plane 0.6° off vertical must push 95 times the weight). In physics those
  /// neighbours give way and it slides down. So where the steep rule makes a contact carry
  /// normal force only, its push is also taken as horizontal: it carries no weight. Only
  /// with steep_normal_only > kVerticalPlaneBound. Checked on generated piles against the
  /// removal oracle (docs/evaluation/support.md).
  bool level_steep_pushes = true;
  /// Friction on the (near-)vertical planes of contacts with static objects, such as the
  /// container's walls, where docs/design.md's model gives normal force only. Proposition 5.1
  /// leaves ACT unidentified on such a plane, but a static object's side is known: it
  /// acts, it is never supported. Off by default (docs/design.md's model); an experiment on the
  /// piles that model refuses (docs/evaluation/support.md).
  bool wall_friction = false;

  /// The thesis' statics (Algorithm 5.2): each object alone with its neighbours held, no
  /// friction margin.
  static SupportOptions Thesis(double contact_tolerance, double friction_max) {
    return {.contact_tolerance = contact_tolerance,
            .friction_max = friction_max,
            .joint_hops = 0,
            .friction_margin = 1.0,
            .steep_normal_only = 0.0,
            .unpressed_rest = false,
            .level_steep_pushes = false};
  }
};

/// Why a scene cannot be analysed: two objects penetrating by more than ε (refine first),
/// or an object that cannot rest even with nothing removed.
struct Inconsistency {
  int object = -1;
  int other = -1;  ///< the penetrated object, or -1
  std::string reason;
};

/// Support analysis of a complete set of objects (thesis §5.2) under docs/design.md's statics
/// model: uniform density, forces at the vertices of each contact polygon or segment (or at
/// its point) inside Coulomb cones of μ = friction_max, pushing only, normal-only on
/// (near-)vertical planes (|n_z| < kVerticalPlaneBound). Static objects never move. The
/// direct relation (CheckObject, DirectSupport) is exactly that model; the cascade
/// (WouldMove) adds joint equilibria and a friction margin (SupportOptions).
///
/// The analyzer owns its polyhedra and contact network; queries are const and may run on
/// several threads at once.
class SupportAnalyzer {
 public:
  /// Finds the contact network. `masses` (kg, one per object) weigh the objects in joint
  /// equilibria; empty: uniform density, mass proportional to volume.
  /// @pre masses empty or one per object, each > 0.
  SupportAnalyzer(Bodies bodies, SupportOptions options, std::vector<double> masses = {});

  const Bodies& bodies() const { return bodies_; }
  const std::vector<ConvexPolyhedron>& polyhedra() const { return bodies_.polyhedra(); }
  const std::vector<bool>& is_static() const { return bodies_.is_static(); }
  const std::vector<Contact>& contacts() const { return contacts_; }

  /// The objects in contact with x, sorted, each once.
  const std::vector<int>& Neighbours(int x) const { return neighbours_[x]; }

  /// ACT(upper, lower) pairs (Proposition 5.1), sorted.
  std::vector<std::pair<int, int>> Act() const;

  /// The first reason the scene cannot be analysed, or std::nullopt: two objects penetrating
  /// by more than ε, or a movable object that touches nothing (it floats).
  std::optional<Inconsistency> FindInconsistency() const;

  /// The movable objects that cannot rest on their contacts even with nothing removed, by
  /// the most lenient model: CheckObject's, and then friction up to friction_max on the
  /// (near-)vertical planes of contacts with movable objects too (an object leaning on a
  /// neighbour's side, judged by that model from then on: removing the neighbour moves it).
  /// Those left are held by something the scene does not show. An object whose rest is only
  /// marginal (see EquilibriumResult) is given the benefit of the doubt. The cascade treats
  /// them as held until anything they touch moves; then they move too. Sorted.
  const std::vector<int>& Unexplained() const;

  /// Whether movable object x can rest when the objects flagged in `gone` are removed and
  /// every other object is held where it is.
  EquilibriumResult CheckObject(int x, const std::vector<bool>& gone) const;

  /// Direct SUPP(Z, X) (thesis Algorithm 5.2): with Z removed and every other object held,
  /// X cannot rest. Pairs (Z, X) sorted; analyses run in parallel over X.
  std::vector<std::pair<int, int>> DirectSupport() const;

  /// would_move(z): the objects that lose equilibrium when z is removed, then when those
  /// are removed too, until nothing changes. Objects in `held` never move (a second arm
  /// holds them). Sorted indices.
  ///
  /// An object loses equilibrium when it cannot rest alone (CheckObject) or, with
  /// options.joint_hops ≥ 1, when it cannot rest jointly with its neighbourhood (its
  /// movable neighbours up to joint_hops contacts away, none gone or held, those further
  /// out held) although that neighbourhood could with nothing removed (where our
  /// contact model cannot hold a neighbourhood even then, the object is judged alone).
  /// An unexplained object (Unexplained) is held until one of its neighbours moves; then it
  /// moves. Both checks judge each object by the strictest model that holds it with nothing
  /// removed, of: friction margin and steep contacts normal only (and level), friction
  /// margin, full friction (SupportOptions); alone, first of all, those rules and no
  /// pushes from movable objects above it (unpressed_rest). Objects alone are settled
  /// first; then every object whose neighbourhood fails moves, all judged on the same
  /// objects gone (so the order of the objects does not matter), and so on.
  std::vector<int> WouldMove(int z, const std::vector<int>& held = {}) const;

  /// WouldMove(z) of every object (empty for static ones), in parallel over z.
  std::vector<std::vector<int>> WouldMoveAll() const;

 private:
  // How strictly the cascade judges an object: friction movable_friction·μ on contacts
  // between movable objects (μ on static ones), normal force only on contacts whose |n_z|
  // is below vertical_bound (pushing horizontally if level_normal_only), and (alone only)
  // whether movable objects above it push.
  struct Strictness {
    double movable_friction = 1.0;
    double vertical_bound = kVerticalPlaneBound;
    bool pressed_from_above = true;
    bool level_normal_only = false;  // normal-only pushes taken as horizontal
    // Friction on the (near-)vertical planes of contacts between movable objects too (a
    // static object's, with wall_friction): the last resort for an object that leans on a
    // neighbour's side (see Unexplained).
    bool vertical_friction = false;

    // Whether a contact with normal n carries normal force only.
    bool NormalOnly(const Eigen::Vector3d& n) const { return std::abs(n.z()) < vertical_bound; }
    // The direction in which a contact with normal n pushes along n: n itself, or levelled
    // where it is normal-only and level_normal_only.
    Eigen::Vector3d Push(const Eigen::Vector3d& n) const;
  };
  // CheckObject (the default Strictness), and the joint equilibrium of a neighbourhood
  // (NeighbourhoodOf; objects outside it held).
  EquilibriumResult Alone(int x, const std::vector<bool>& gone, const Strictness& strictness) const;
  // Whether a contact carries normal force only, under `strictness` and wall_friction.
  bool NormalOnly(const Contact& contact, const Strictness& strictness) const;
  // The points where a contact pushes: its point-set, or its centroid (single_point_of_action).
  std::vector<Eigen::Vector3d> PointsOfAction(const Contact& contact) const;
  // `loaded`, when given and at rest: the contacts whose forces in the solution are not zero.
  // Objects flagged in `fixed` (static or held by an arm) push without bound.
  EquilibriumResult Jointly(const std::vector<int>& members, const std::vector<bool>& gone,
                            const std::vector<bool>& fixed, const Strictness& strictness,
                            std::vector<int>* loaded = nullptr) const;

  // x and its movable neighbours up to options_.joint_hops contacts away, x first.
  std::vector<int> NeighbourhoodOf(int x, const std::vector<bool>& gone, const std::vector<bool>& fixed) const;

  Bodies bodies_;
  SupportOptions options_;
  std::vector<double> masses_;
  // Each object's mass and that of every object above it (ACT, transitively); found only
  // with bound_outside_pushes.
  std::vector<double> carried_;
  std::vector<Contact> contacts_;
  std::vector<std::vector<int>> contacts_of_;  // contact indices per object
  std::vector<std::vector<int>> neighbours_;   // Neighbours(x)
  // The cascade's models, strictest first (see WouldMove); `alone`: for checks alone.
  std::vector<Strictness> CascadeModels(bool alone) const;
  // The model the cascade judges each object by, alone and jointly with its neighbourhood:
  // the strictest that holds it with nothing removed; alone, else the most lenient; jointly,
  // else none ("not checked", see WouldMove). Found on the first WouldMove.
  struct CascadeStrictness {
    std::once_flag found;
    std::vector<Strictness> alone;
    std::vector<std::optional<Strictness>> jointly;
    std::vector<std::vector<int>> joint_loaded;  // the contacts loaded in that joint rest
    std::vector<int> unexplained;                // Unexplained()
  };
  const CascadeStrictness& FindCascadeStrictness() const;
  std::unique_ptr<CascadeStrictness> cascade_strictness_ = std::make_unique<CascadeStrictness>();
};

}  // namespace pilesafe
