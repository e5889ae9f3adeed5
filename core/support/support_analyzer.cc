#include "core/support/support_analyzer.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/collision/overlapping_pairs.h"
#include "core/common/demand.h"
#include "core/common/parallel_for.h"
#include "core/support/act.h"

namespace pilesafe {

namespace {

double LengthScale(const ConvexPolyhedron& body) { return std::max(body.bounding_box().diagonal().norm() / 2.0, 1e-6); }

bool AnyOf(const std::vector<int>& objects, const std::vector<bool>& flag) {
  return std::any_of(objects.begin(), objects.end(), [&](int y) { return flag[y]; });
}

}  // namespace

SupportAnalyzer::SupportAnalyzer(Bodies bodies, SupportOptions options, std::vector<double> masses)
    : bodies_(std::move(bodies)), options_(options), masses_(std::move(masses)) {
  PILESAFE_DEMAND(masses_.empty() || masses_.size() == polyhedra().size(), "no masses, or one per polyhedron");
  if (masses_.empty()) {
    for (const auto& body : polyhedra()) masses_.push_back(body.volume());
  }
  contacts_ = FindContacts(bodies_, options_.contact_tolerance);
  contacts_of_.resize(polyhedra().size());
  for (size_t k = 0; k < contacts_.size(); ++k) {
    contacts_of_[contacts_[k].a].push_back(static_cast<int>(k));
    contacts_of_[contacts_[k].b].push_back(static_cast<int>(k));
  }
  // What each object carries (with nothing removed), for the bounds on outside pushes: its
  // own weight and that of the movable objects above it.
  if (options_.bound_outside_pushes) {
    const auto act = FindActRelations(contacts_);
    for (size_t x = 0; x < polyhedra().size(); ++x) {
      double carried = masses_[x];
      for (int upper : ObjectsAbove(static_cast<int>(x), act, is_static())) carried += masses_[upper];
      carried_.push_back(carried);
    }
  }
  neighbours_.resize(polyhedra().size());
  for (size_t x = 0; x < polyhedra().size(); ++x) {
    auto& out = neighbours_[x];
    for (int k : contacts_of_[x])
      out.push_back(contacts_[k].a == static_cast<int>(x) ? contacts_[k].b : contacts_[k].a);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
}

Eigen::Vector3d SupportAnalyzer::Strictness::Push(const Eigen::Vector3d& n) const {
  // A normal-only push with its vertical part dropped (level_steep_pushes); |n_z| < 1 there.
  if (level_normal_only && NormalOnly(n)) return Eigen::Vector3d(n.x(), n.y(), 0.0).normalized();
  return n;
}

std::vector<SupportAnalyzer::Strictness> SupportAnalyzer::CascadeModels(bool alone) const {
  const double margin = options_.friction_margin;
  std::vector<Strictness> models;
  const double steep = std::max(options_.steep_normal_only, kVerticalPlaneBound);
  const bool level = options_.level_steep_pushes && steep > kVerticalPlaneBound;
  if (alone && options_.unpressed_rest) models.push_back({margin, steep, false, level});
  if (steep > kVerticalPlaneBound) models.push_back({margin, steep, true, level});
  models.push_back({margin, kVerticalPlaneBound});
  if (margin < 1.0) models.push_back({1.0, kVerticalPlaneBound});
  return models;
}

const SupportAnalyzer::CascadeStrictness& SupportAnalyzer::FindCascadeStrictness() const {
  CascadeStrictness& strictness = *cascade_strictness_;
  std::call_once(strictness.found, [&] {
    // What each object needs with nothing removed: the model its cascade checks use.
    const std::vector<Strictness> models = CascadeModels(false), alone_models = CascadeModels(true);
    strictness.alone.assign(polyhedra().size(), alone_models.back());
    strictness.jointly.assign(polyhedra().size(), std::nullopt);
    strictness.joint_loaded.assign(polyhedra().size(), {});
    const std::vector<bool> none(polyhedra().size(), false);
    for (int x = 0; x < static_cast<int>(polyhedra().size()); ++x) {
      if (is_static()[x]) continue;
      bool rests = false, marginal = false;
      for (const Strictness& model : alone_models) {
        const EquilibriumResult rest = Alone(x, none, model);
        marginal = rest.marginal;
        if (rest.at_rest) {
          strictness.alone[x] = model;
          rests = true;
          break;
        }
      }
      if (!rests && !marginal) {
        // One leaning on a movable neighbour's side may rest by friction there.
        const Strictness leaning{.vertical_friction = true};
        if (!Alone(x, none, leaning).at_rest) {
          strictness.unexplained.push_back(x);
          continue;  // held until a neighbour moves: never judged
        }
        strictness.alone[x] = leaning;
      }
      if (options_.joint_hops == 0) continue;
      const std::vector<int> members = NeighbourhoodOf(x, none, is_static());
      for (const Strictness& model : models) {
        if (Jointly(members, none, is_static(), model, &strictness.joint_loaded[x]).at_rest) {
          strictness.jointly[x] = model;
          break;
        }
      }
    }
  });
  return strictness;
}

bool SupportAnalyzer::NormalOnly(const Contact& contact, const Strictness& strictness) const {
  if (!strictness.NormalOnly(contact.n_W)) return false;
  // A wall's friction, but not where the steep rule makes the contact normal-only.
  const bool wall = is_static()[contact.a] || is_static()[contact.b];
  if (strictness.vertical_friction && !wall) return false;
  return !(options_.wall_friction && wall && strictness.vertical_bound <= kVerticalPlaneBound);
}

std::vector<Eigen::Vector3d> SupportAnalyzer::PointsOfAction(const Contact& contact) const {
  if (!options_.single_point_of_action) return contact.points_W;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : contact.points_W) centroid += p;
  return {centroid / static_cast<double>(contact.points_W.size())};
}

std::vector<std::pair<int, int>> SupportAnalyzer::Act() const { return FindActRelations(contacts_); }

std::optional<Inconsistency> SupportAnalyzer::FindInconsistency() const {
  const auto overlaps = FindOverlappingPairs(bodies_, options_.contact_tolerance);
  if (!overlaps.empty()) {
    const auto& pair = overlaps.front();
    return Inconsistency{pair.a, pair.b,
                         fmt::format("penetrates another object by {:.4f} m, more than the contact "
                                     "tolerance of {} m (refine the poses first)",
                                     pair.penetration.depth, options_.contact_tolerance)};
  }
  for (size_t x = 0; x < polyhedra().size(); ++x) {
    if (!is_static()[x] && contacts_of_[x].empty()) {
      return Inconsistency{static_cast<int>(x), -1,
                           fmt::format("touches nothing: no object within the contact tolerance of {} m holds it",
                                       options_.contact_tolerance)};
    }
  }
  return std::nullopt;
}

const std::vector<int>& SupportAnalyzer::Unexplained() const { return FindCascadeStrictness().unexplained; }

EquilibriumResult SupportAnalyzer::CheckObject(int x, const std::vector<bool>& gone) const {
  return Alone(x, gone, Strictness{});
}

EquilibriumResult SupportAnalyzer::Alone(int x, const std::vector<bool>& gone, const Strictness& strictness) const {
  std::vector<ContactPoint> points;
  for (int k : contacts_of_[x]) {
    const Contact& contact = contacts_[k];
    const int other = contact.a == x ? contact.b : contact.a;
    if (gone[other]) continue;
    if (!strictness.pressed_from_above && !is_static()[other]) {
      const auto act = ActOf(contact);
      if (act && act->first == other) continue;
    }
    // n points from a to b: the other object pushes x away from itself.
    const Eigen::Vector3d push = strictness.Push(contact.a == x ? Eigen::Vector3d(-contact.n_W) : contact.n_W);
    const bool normal_only = NormalOnly(contact, strictness);
    const double scale = is_static()[other] ? 1.0 : strictness.movable_friction;
    for (const auto& p : PointsOfAction(contact)) points.push_back({p, push, normal_only, 0, -1, scale});
  }
  return CheckEquilibrium(polyhedra()[x].centroid(), LengthScale(polyhedra()[x]), points, options_.friction_max);
}

std::vector<int> SupportAnalyzer::NeighbourhoodOf(int x, const std::vector<bool>& gone,
                                                  const std::vector<bool>& fixed) const {
  std::vector<int> members = {x};
  for (size_t begin = 0, hop = 0; hop < static_cast<size_t>(options_.joint_hops); ++hop) {
    const size_t end = members.size();
    for (size_t m = begin; m < end; ++m) {
      for (int y : Neighbours(members[m])) {
        if (!gone[y] && !fixed[y] && std::find(members.begin(), members.end(), y) == members.end()) {
          members.push_back(y);
        }
      }
    }
    begin = end;
  }
  return members;
}

EquilibriumResult SupportAnalyzer::Jointly(const std::vector<int>& members, const std::vector<bool>& gone,
                                           const std::vector<bool>& fixed, const Strictness& strictness,
                                           std::vector<int>* loaded) const {
  std::vector<int> body_of(polyhedra().size(), -1);
  std::vector<Body> bodies;
  for (int m : members) {
    body_of[m] = static_cast<int>(bodies.size());
    bodies.push_back({polyhedra()[m].centroid(), LengthScale(polyhedra()[m]), masses_[m]});
  }
  std::vector<ContactPoint> points;
  std::vector<int> contact_of_point;
  std::vector<bool> seen(contacts_.size(), false);
  // One bound per movable outside object, on all its pushes (bound_outside_pushes).
  std::vector<int> bound_of(polyhedra().size(), -1);
  std::vector<double> bounds;
  const auto bound = [&](int outside) {
    if (!options_.bound_outside_pushes || fixed[outside]) return -1;
    if (bound_of[outside] < 0) {
      bound_of[outside] = static_cast<int>(bounds.size());
      bounds.push_back(carried_[outside]);
    }
    return bound_of[outside];
  };
  for (int m : members) {
    for (int k : contacts_of_[m]) {
      const Contact& contact = contacts_[k];
      if (seen[k] || gone[contact.a] || gone[contact.b]) continue;
      seen[k] = true;
      // n points from a to b: a pushes b along n, and b pushes a back.
      const bool normal_only = NormalOnly(contact, strictness);
      const Eigen::Vector3d push = strictness.Push(contact.n_W);
      const int on_b = body_of[contact.b], on_a = body_of[contact.a];
      const double scale = is_static()[contact.a] || is_static()[contact.b] ? 1.0 : strictness.movable_friction;
      for (const auto& p : PointsOfAction(contact)) {
        if (on_b >= 0) {
          points.push_back({p, push, normal_only, on_b, on_a, scale, on_a >= 0 ? -1 : bound(contact.a)});
        } else {
          points.push_back({p, -push, normal_only, on_a, -1, scale, bound(contact.b)});
        }
        contact_of_point.push_back(k);
      }
    }
  }
  EquilibriumResult result = CheckJointEquilibrium(bodies, points, options_.friction_max, bounds);
  if (loaded && result.at_rest) {
    loaded->clear();
    for (size_t i = 0; i < points.size(); ++i) {
      if (!result.forces_W[i].isZero(0.0)) loaded->push_back(contact_of_point[i]);
    }
    loaded->erase(std::unique(loaded->begin(), loaded->end()), loaded->end());
  }
  return result;
}

std::vector<std::pair<int, int>> SupportAnalyzer::DirectSupport() const {
  const int n = static_cast<int>(polyhedra().size());
  // Each target X is independent: split the targets over the cores.
  std::vector<std::vector<std::pair<int, int>>> found(ParallelWorkers(n));
  ParallelFor(n, [&](unsigned worker, int x) {
    if (is_static()[x]) return;
    std::vector<bool> gone(n, false);
    for (int z : Neighbours(x)) {
      if (is_static()[z]) continue;  // a static object cannot be removed
      gone[z] = true;
      if (!CheckObject(x, gone).at_rest) found[worker].emplace_back(z, x);
      gone[z] = false;
    }
  });
  std::vector<std::pair<int, int>> supp;
  for (const auto& part : found) supp.insert(supp.end(), part.begin(), part.end());
  std::sort(supp.begin(), supp.end());
  supp.erase(std::unique(supp.begin(), supp.end()), supp.end());
  return supp;
}

std::vector<std::vector<int>> SupportAnalyzer::WouldMoveAll() const {
  FindCascadeStrictness();  // once, before the threads share it
  std::vector<std::vector<int>> would_move(polyhedra().size());
  ParallelFor(static_cast<int>(polyhedra().size()), [&](unsigned, int z) {
    if (!is_static()[z]) would_move[z] = WouldMove(z);
  });
  return would_move;
}

std::vector<int> SupportAnalyzer::WouldMove(int z, const std::vector<int>& held) const {
  const CascadeStrictness& strictness = FindCascadeStrictness();
  const int n = static_cast<int>(polyhedra().size());
  std::vector<bool> gone(n, false), fixed(is_static()), unexplained(n, false);
  for (int h : held) fixed[h] = true;
  for (int u : strictness.unexplained) {
    if (!fixed[u]) unexplained[u] = fixed[u] = true;  // held by the unseen until a neighbour moves
  }
  // An object's check depends only on which objects near it are gone: alone, its
  // neighbours; jointly, those up to joint_hops + 1 contacts away. So an object is checked
  // again only when something that near has gone since (gone only grows).
  std::vector<bool> alone_stale(n, false), joint_stale(n, false);
  std::vector<int> moved;
  const auto take_out = [&](int x) {
    gone[x] = true;
    for (int y : Neighbours(x)) alone_stale[y] = true;
    std::vector<int> ring = {x};
    for (int hop = 0; hop <= options_.joint_hops && !ring.empty(); ++hop) {
      std::vector<int> next;
      for (int m : ring) {
        for (int y : Neighbours(m)) {
          joint_stale[y] = true;
          next.push_back(y);
        }
      }
      ring = std::move(next);
    }
  };
  // What the unseen holds lets go when anything it touches moves, and so on.
  const auto release = [&](int x) {
    std::vector<int> let_go = {x};
    while (!let_go.empty()) {
      const int y = let_go.back();
      let_go.pop_back();
      for (int w : Neighbours(y)) {
        if (!unexplained[w] || gone[w]) continue;
        take_out(w);
        moved.push_back(w);
        let_go.push_back(w);
      }
    }
  };
  const auto move = [&](int x) {
    take_out(x);
    moved.push_back(x);
    release(x);
  };
  take_out(z);
  release(z);
  for (bool changed = true; changed;) {
    changed = false;
    for (int x = 0; x < n; ++x) {
      if (gone[x] || fixed[x] || !alone_stale[x]) continue;
      alone_stale[x] = false;
      if (!Alone(x, gone, strictness.alone[x]).at_rest) {
        move(x);
        changed = true;
      }
    }
    if (changed || options_.joint_hops == 0) continue;
    // Every object can rest alone: now each with its neighbourhood. All are judged on the
    // same objects gone, so the answer does not depend on the order of the objects.
    std::vector<int> failed;
    for (int x = 0; x < n; ++x) {
      if (gone[x] || fixed[x] || !joint_stale[x] || !strictness.jointly[x]) continue;
      joint_stale[x] = false;
      // The forces that held the neighbourhood with nothing removed still do when none of
      // them came from an object now gone (a member gone took its loaded contacts with it).
      const auto& loaded = strictness.joint_loaded[x];
      if (std::none_of(loaded.begin(), loaded.end(),
                       [&](int k) { return gone[contacts_[k].a] || gone[contacts_[k].b]; })) {
        continue;
      }
      const std::vector<int> members = NeighbourhoodOf(x, gone, fixed);
      const bool near_gone =
          std::any_of(members.begin(), members.end(), [&](int m) { return AnyOf(Neighbours(m), gone); });
      if (near_gone && !Jointly(members, gone, fixed, *strictness.jointly[x]).at_rest) failed.push_back(x);
    }
    for (int x : failed) move(x);
    changed = !failed.empty();
  }
  std::sort(moved.begin(), moved.end());
  return moved;
}

}  // namespace pilesafe
