#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/decide/icso_decision.h"
#include "core/geometry/convex_polyhedron.h"
#include "core/learn/support_classifier.h"

namespace pilesafe {

/// The model that ships with pilesafe (DataDir()/models), used when no model is named.
std::filesystem::path DefaultModelFile();

/// The classifier in `path`, or the shipped default when `path` is empty.
/// @throws InputError as SupportClassifier::Load, or saying how to get a model when the
/// default is missing.
SupportClassifier LoadClassifierOrDefault(const std::string& path);

/// P(SUPP(X_i, X_j)) for every ordered pair of `objects` (world frame), from the cloud
/// `cloud_W`, with the classifier's own feature parameters. The diagonal is 0.
Eigen::MatrixXd PredictSupport(const SupportClassifier& classifier, const std::vector<ConvexPolyhedron>& objects,
                               const std::vector<Eigen::Vector3f>& cloud_W, double floor_z);

/// P(SUPP) between the movable objects of a detection (`bodies`, world frame), from its
/// cloud: `objects` are their indices, `probabilities` in that order.
struct MovableSupport {
  std::vector<int> objects;
  Eigen::MatrixXd probabilities;
};
MovableSupport PredictMovableSupport(const SupportClassifier& classifier, const Bodies& bodies,
                                     const std::vector<Eigen::Vector3f>& cloud_W, double floor_z);

struct IcsoDecision {
  std::vector<int> objects;       ///< the movable objects decided, indices into the detection
  Eigen::MatrixXd probabilities;  ///< the classifier's P(SUPP) between them, in that order
  WorldSummary worlds;
  std::vector<RankedObject> ranking;  ///< best first (RankByWorlds)
};

/// The decision under incomplete detection (thesis §5.4): the classifier's probabilities
/// between the detected movable objects, the consistent worlds (exact up to
/// kMaxExactObjects, estimated beyond), and the ranking by expected cost. `bodies` and
/// `ids` describe the whole detection; static objects are not decided.
/// `cloud_W` is the scene's point cloud in the world frame, `floor_z` the floor's top.
IcsoDecision DecideIcso(const SupportClassifier& classifier, const Bodies& bodies, const std::vector<std::string>& ids,
                        const std::vector<Eigen::Vector3f>& cloud_W, double floor_z);

}  // namespace pilesafe
