#pragma once

#include <array>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/convex_polyhedron.h"

namespace pilesafe {

/// The features of an ordered pair (X, Y) of detected objects from which the classifier
/// predicts SUPP(X, Y) (thesis §5.3.2, Eqs. 5.10–5.17). All in the world frame W (z up),
/// metres:
///   0–1    F_H: heights of the centroids of X and Y above the floor
///   2–7    F_BB = BB_X − BB_Y: differences of the axis-aligned bounding boxes
///          (min x, min y, min z, max x, max y, max z)
///   8–13   DBAF(X) at c_X + d·(+x, −x, +y, −y, +z, −z)
///   14–19  DBAF(Y) at the same six points around c_Y
/// where the distance-based activation function of the scene's point cloud Q at a point p is
///   DBAF(p) = Σ_{q ∈ Q} exp(−‖p − q‖² / (2σ²)):
/// how much observed surface lies near p (an undetected object beside or below X shows up
/// there). The sum is truncated beyond cutoff·σ. On a flat surface of uniform point density
/// that drops the fraction exp(−cutoff²/2) of its value (3.4e-4 for the default cutoff 4);
/// in general each dropped point contributes less than exp(−cutoff²/2).
inline constexpr std::string_view kFeatureDefinition = "pilesafe-pair-v1";
inline constexpr int kPairFeatureCount = 20;
using PairFeatureVector = std::array<float, kPairFeatureCount>;

struct FeatureParameters {
  double sigma = 0.05;  ///< σ of the activation kernel, metres
  double offset = 0.3;  ///< d, metres: distance of the six probe points from the centroid
  double cutoff = 4.0;  ///< the kernel is truncated beyond cutoff·σ
  bool operator==(const FeatureParameters&) const = default;
};

/// What the pair features need of one object.
struct ObjectDescriptor {
  double height = 0.0;                 ///< centroid above the floor, metres
  Eigen::AlignedBox3d box_W;           ///< axis-aligned bounding box
  std::array<double, 6> activation{};  ///< DBAF at the six probe points, in the order above
};

/// Descriptors of `objects` (world frame) against the cloud `cloud_W` (world frame; NaN
/// points are skipped), with the floor's top at `floor_z`. One pass over the cloud for all
/// objects: a few milliseconds for 300,000 points.
/// @throws std::invalid_argument when a parameter is not finite and positive.
std::vector<ObjectDescriptor> DescribeObjects(const std::vector<ConvexPolyhedron>& objects,
                                              const std::vector<Eigen::Vector3f>& cloud_W, double floor_z,
                                              const FeatureParameters& parameters);

/// The 20 features of the ordered pair (X, Y).
PairFeatureVector PairFeatures(const ObjectDescriptor& x, const ObjectDescriptor& y);

/// The names of the 20 features, for data files and reports.
const std::array<std::string_view, kPairFeatureCount>& PairFeatureNames();

}  // namespace pilesafe
