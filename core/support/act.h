#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "core/contact/contact.h"

namespace pilesafe {

/// A contact whose separating plane has |n_z| below this is (near-)vertical: which object
/// acts on which is left unidentified, and the statics lets it carry normal force only.
/// 0.01 is a plane within 0.57° of vertical.
constexpr double kVerticalPlaneBound = 0.01;

/// ACT(upper, lower) of thesis Proposition 5.1 for one contact: the object on the upper
/// side of the separating plane presses on the one below. Returns (upper, lower) as the
/// contact's indices, or std::nullopt when the plane is (near-)vertical.
std::optional<std::pair<int, int>> ActOf(const Contact& contact);

/// ACT over a contact network: each identified (upper, lower) pair once, sorted.
std::vector<std::pair<int, int>> FindActRelations(const std::vector<Contact>& contacts);

/// The movable objects above x in the ACT relation, transitively (ACT-only reasoning's
/// "x supports them"), sorted, x itself left out. Static objects are neither counted nor
/// walked through: a ceiling x touches from below is not carried by x.
std::vector<int> ObjectsAbove(int x, const std::vector<std::pair<int, int>>& act, const std::vector<bool>& is_static);

}  // namespace pilesafe
