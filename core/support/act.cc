#include "core/support/act.h"

#include <algorithm>
#include <cmath>

namespace pilesafe {

std::optional<std::pair<int, int>> ActOf(const Contact& contact) {
  // n points from a to b: a is on the upper side when n points down.
  const double n_z = contact.n_W.z();
  if (std::abs(n_z) < kVerticalPlaneBound) return std::nullopt;
  return n_z < 0.0 ? std::pair(contact.a, contact.b) : std::pair(contact.b, contact.a);
}

std::vector<std::pair<int, int>> FindActRelations(const std::vector<Contact>& contacts) {
  std::vector<std::pair<int, int>> act;
  for (const auto& contact : contacts) {
    if (auto relation = ActOf(contact)) act.push_back(*relation);
  }
  std::sort(act.begin(), act.end());
  act.erase(std::unique(act.begin(), act.end()), act.end());
  return act;
}

std::vector<int> ObjectsAbove(int x, const std::vector<std::pair<int, int>>& act, const std::vector<bool>& is_static) {
  std::vector<bool> seen(is_static.size(), false);
  seen[x] = true;
  std::vector<int> above, stack = {x};
  while (!stack.empty()) {
    const int lower = stack.back();
    stack.pop_back();
    for (const auto& [upper, below] : act) {
      if (below != lower || is_static[upper] || seen[upper]) continue;
      seen[upper] = true;
      above.push_back(upper);
      stack.push_back(upper);
    }
  }
  std::sort(above.begin(), above.end());
  return above;
}

}  // namespace pilesafe
