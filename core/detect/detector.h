#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/convex_polyhedron.h"
#include "core/geometry/pose.h"
#include "core/geometry/shape.h"
#include "core/scene/scene.h"

namespace pilesafe {

/// An organised range scan in the world frame W: row-major, `width` × `height`, NaN where the
/// sensor had no return. Metres.
struct WorldCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_W;
  Pose X_WS;  ///< the sensor's pose (the PCD VIEWPOINT)
};

/// Moves a scan from the sensor frame S into W by X_WS.
/// @throws InputError when the sizes disagree with width × height.
WorldCloud CloudToWorld(const std::vector<Eigen::Vector3f>& points_S, int width, int height, const Pose& X_WS);

/// @throws InputError when the cloud's sizes disagree with width × height or its viewpoint
/// is not finite.
void CheckCloud(const WorldCloud& cloud);

/// The polyhedra of the static objects of `container`: the container's walls, floor and
/// ceiling, in W.
std::vector<ConvexPolyhedron> ContainerWalls(const std::vector<SceneObject>& container);

/// Whether `p` lies farther than `margin` metres outside every wall (a negative margin: no
/// deeper than −margin inside any).
bool OutsideWalls(const Eigen::Vector3d& p, const std::vector<ConvexPolyhedron>& walls, double margin);

/// The finite points of `cloud` outside every wall by more than `margin` metres, or by more
/// than 3σ(r) where that is larger, σ(r) = noise_sigma0 + noise_sigma2·r² at range r from
/// the sensor.
std::vector<Eigen::Vector3d> PointsInsideContainer(const WorldCloud& cloud, const std::vector<ConvexPolyhedron>& walls,
                                                   double margin, double noise_sigma0 = 0.0, double noise_sigma2 = 0.0);

/// The generator's objects of fixed size: the thesis' carton 0.59 × 0.57 × 0.55 m and the
/// P205/55R16 tire (radius 0.316 m, height 0.205 m).
std::vector<Shape> DefaultCatalogue();

/// pilesafe's detector (docs/design.md, "Detector"). Defaults suit the four sensors of the
/// cell at 0.5–3 m.
struct DetectorSettings {
  double crop_margin = 0.03;  ///< metres: points nearer the container's surfaces than this are dropped
  int max_columns = 320;      ///< the grid is subsampled to at most this many columns
  /// The sensor's range noise, σ(r) = noise_sigma0 + noise_sigma2·r² metres at range r
  /// (metres); the default is the Kinect's (axial noise and quantisation). It sizes the
  /// neighbourhood a normal is taken over (radius 8σ within the bounds below) and the
  /// distances that still count as one surface (3σ).
  double noise_sigma0 = 0.001;
  double noise_sigma2 = 0.0027;
  double min_normal_radius = 0.025;  ///< metres
  double max_normal_radius = 0.10;   ///< metres
  double smooth_angle_deg = 10.0;    ///< neighbours whose normals differ by less join a surface
  double max_curvature = 0.06;       ///< points with a larger PCA curvature are edges, in no surface
  /// Metres off a neighbour's tangent plane that still join it: at least this, 3σ(r) where
  /// larger, plus the normal's error (sin smooth_angle) over the step.
  double step_distance = 0.012;
  /// Metres between grid neighbours that make a depth edge: at least this, three times the
  /// grid's ray spacing at that range where larger.
  double gap = 0.03;
  int min_points = 30;           ///< smaller surfaces are ignored
  double min_face_extent = 0.1;  ///< metres: a box seen by one face only needs it this wide both ways
  double max_radius = 1.0;       ///< metres: a curved surface of larger radius is no object
  /// Degrees: on a cylinder's side each normal points away from the axis; a fit whose median
  /// normal deviates more is of something else (two faces of a box meeting at a crease).
  double max_radial_deviation_deg = 6.0;
  /// The same bound for a fit of radius below thin_radius: the normals' neighbourhood spans
  /// more of a thin cylinder's arc, and at its outline, where the neighbourhood is one-sided,
  /// they tilt further from the radial direction (docs/evaluation/detect.md).
  double thin_radius = 0.15;  ///< metres
  double max_radial_deviation_thin_deg = 12.0;
  /// Known shapes (boxes, cylinders). Sizes from the cloud alone when empty. Otherwise a
  /// box takes the size of the entry nearest its measured sizes that none of them exceeds by
  /// more than catalogue_tolerance (a measured size may fall short: something in front can
  /// hide the far side), and a face spanning a whole multiple of an entry is split into that
  /// many boxes (identical boxes side by side). A cylinder takes an entry within the tolerance.
  std::vector<Shape> catalogue;
  double catalogue_tolerance = 0.06;  ///< metres
  /// The depth of a box of which one face alone is seen, when no catalogue entry matches.
  double unseen_depth = 0.4;
};

/// One detected object: the shape and its pose, the pose's covariance and a confidence in
/// [0, 1] (docs/design.md, "Detector"), and the points it explains.
struct DetectedObject {
  Shape shape;
  Pose pose;  ///< X_WB
  PoseCovariance pose_covariance{};
  double confidence = 0.0;
  int points = 0;
  int faces = 0;                 ///< box faces or cylinder caps + side seen
  bool from_catalogue = false;   ///< its size is a catalogue entry's
  std::vector<int> cloud_index;  ///< the grid points it explains, indices into the full cloud
};

/// A smooth surface the detector found, for diagnostics.
struct FoundSurface {
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< of the best plane, towards the sensor
  int points = 0;
  bool curved = false;
  int object = -1;  ///< index into DetectionResult::objects, or −1 when no object took it
};

/// The detected object as an object of a scene: shape, pose and covariance, movable.
SceneObject ToSceneObject(const DetectedObject& detected, std::string id);

struct DetectionResult {
  std::vector<DetectedObject> objects;
  std::vector<FoundSurface> found_surfaces;
  int returns = 0;      ///< finite points of the cloud
  int kept = 0;         ///< on the grid and inside the container
  int surfaces = 0;     ///< smooth surfaces found
  int unexplained = 0;  ///< kept points no object explains
};

/// Finds boxes and cylinders in `cloud`. `container` holds the static objects (the
/// container's walls, floor and ceiling, in W), whose points are cropped first.
/// @throws InputError when the cloud's sizes are wrong or its viewpoint not finite.
DetectionResult DetectObjects(const WorldCloud& cloud, const std::vector<SceneObject>& container,
                              const DetectorSettings& settings = {});

/// How far a detection is from the truth, under the shape's symmetries: a box's 24 axis
/// rotations (those that map its sizes onto the truth's within 5 cm when one does), a
/// cylinder's turns about and flip of its axis.
struct PoseError {
  double translation = 0.0;  ///< metres, between the centres
  double rotation = 0.0;     ///< radians
  double size = 0.0;         ///< metres, the largest size difference along matched axes
};

/// std::nullopt when the two shapes are of different kinds (a barrel counts as a cylinder).
std::optional<PoseError> DetectionError(const SceneObject& truth, const Shape& shape, const Pose& X_WB);

}  // namespace pilesafe
