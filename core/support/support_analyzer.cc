#include "core/support/support_analyzer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <thread>

#include <fmt/format.h>

#include "core/collision/overlapping_pairs.h"
#include "core/support/act.h"

namespace pilesafe {

SupportAnalyzer::SupportAnalyzer(std::vector<ConvexPolyhedron> polyhedra, std::vector<bool> is_static,
                                 SupportOptions options)
    : polyhedra_(std::move(polyhedra)), is_static_(std::move(is_static)), options_(options) {
  assert(is_static_.size() == polyhedra_.size());
  contacts_ = FindContacts(polyhedra_, is_static_, options_.contact_tolerance);
  contacts_of_.resize(polyhedra_.size());
  for (size_t k = 0; k < contacts_.size(); ++k) {
    contacts_of_[contacts_[k].a].push_back(static_cast<int>(k));
    contacts_of_[contacts_[k].b].push_back(static_cast<int>(k));
  }
}

std::vector<int> SupportAnalyzer::Neighbours(int x) const {
  std::vector<int> out;
  for (int k : contacts_of_[x]) out.push_back(contacts_[k].a == x ? contacts_[k].b : contacts_[k].a);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::pair<int, int>> SupportAnalyzer::Act() const { return FindActRelations(contacts_); }

std::optional<Inconsistency> SupportAnalyzer::FindInconsistency() const {
  const auto overlaps = FindOverlappingPairs(polyhedra_, is_static_, options_.contact_tolerance);
  if (!overlaps.empty()) {
    const auto& pair = overlaps.front();
    return Inconsistency{pair.a, pair.b,
                         fmt::format("penetrates another object by {:.4f} m, more than the contact "
                                     "tolerance of {} m (refine the poses first)",
                                     pair.penetration.depth, options_.contact_tolerance)};
  }
  const std::vector<bool> none(polyhedra_.size(), false);
  for (size_t x = 0; x < polyhedra_.size(); ++x) {
    if (is_static_[x]) continue;
    const EquilibriumResult rest = CheckObject(static_cast<int>(x), none);
    if (!rest.at_rest && !rest.marginal) {
      return Inconsistency{static_cast<int>(x), -1,
                           fmt::format("cannot rest on its {} contacts with friction up to {}",
                                       contacts_of_[x].size(), options_.friction_max)};
    }
  }
  return std::nullopt;
}

EquilibriumResult SupportAnalyzer::CheckObject(int x, const std::vector<bool>& gone) const {
  std::vector<ContactPoint> points;
  for (int k : contacts_of_[x]) {
    const Contact& contact = contacts_[k];
    const int other = contact.a == x ? contact.b : contact.a;
    if (gone[other]) continue;
    // n points from a to b: the other object pushes x away from itself.
    const Eigen::Vector3d push = contact.a == x ? Eigen::Vector3d(-contact.n_W) : contact.n_W;
    const bool normal_only = std::abs(contact.n_W.z()) < kVerticalPlaneBound;
    for (const auto& p : contact.points_W) points.push_back({p, push, normal_only});
  }
  const ConvexPolyhedron& body = polyhedra_[x];
  const double length_scale = std::max(body.bounding_box().diagonal().norm() / 2.0, 1e-6);
  return CheckEquilibrium(body.centroid(), length_scale, points, options_.friction_max);
}

std::vector<std::pair<int, int>> SupportAnalyzer::DirectSupport() const {
  const int n = static_cast<int>(polyhedra_.size());
  // Each target X is independent: split the targets over the cores.
  const unsigned workers = std::max(1u, std::min(std::thread::hardware_concurrency(), 8u));
  std::vector<std::vector<std::pair<int, int>>> found(workers);
  const auto work = [&](unsigned worker) {
    std::vector<bool> gone(n, false);
    for (int x = static_cast<int>(worker); x < n; x += static_cast<int>(workers)) {
      if (is_static_[x]) continue;
      for (int z : Neighbours(x)) {
        if (is_static_[z]) continue;  // a static object cannot be removed
        gone[z] = true;
        if (!CheckObject(x, gone).at_rest) found[worker].emplace_back(z, x);
        gone[z] = false;
      }
    }
  };
  std::vector<std::jthread> threads;
  for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work, w);
  work(0);
  threads.clear();  // joins
  std::vector<std::pair<int, int>> supp;
  for (const auto& part : found) supp.insert(supp.end(), part.begin(), part.end());
  std::sort(supp.begin(), supp.end());
  supp.erase(std::unique(supp.begin(), supp.end()), supp.end());
  return supp;
}

std::vector<int> SupportAnalyzer::WouldMove(int z, const std::vector<int>& held) const {
  const int n = static_cast<int>(polyhedra_.size());
  std::vector<bool> gone(n, false), fixed(is_static_);
  for (int h : held) fixed[h] = true;
  gone[z] = true;
  std::vector<int> moved;
  for (bool changed = true; changed;) {
    changed = false;
    for (int x = 0; x < n; ++x) {
      if (gone[x] || fixed[x]) continue;
      const auto neighbours = Neighbours(x);
      const bool touches_gone = std::any_of(neighbours.begin(), neighbours.end(), [&](int y) { return gone[y]; });
      if (touches_gone && !CheckObject(x, gone).at_rest) {
        gone[x] = true;
        moved.push_back(x);
        changed = true;
      }
    }
  }
  std::sort(moved.begin(), moved.end());
  return moved;
}

}  // namespace pilesafe
