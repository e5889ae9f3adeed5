#include "core/detect/detector.h"

#include "core/detect/fpfh_ndt.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/scene/container.h"
#include "core/sim/range_sensor.h"

namespace pilesafe {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The thresholds an estimate must meet (docs/design.md, "Detector").
constexpr double kMaxTranslation = 0.02;
constexpr double kMaxRotation = 5.0 * kDeg;

SceneObject Movable(const std::string& id, const Shape& shape, const Eigen::Vector3d& p, double yaw = 0.0,
                    double roll = 0.0) {
  SceneObject o;
  o.id = id;
  o.shape = shape;
  o.pose.p_WB = p;
  o.pose.q_WB = RollPitchYaw(roll, 0.0, yaw);
  o.surface = std::holds_alternative<Box>(shape) ? "carton" : "metal";
  return o;
}

Scene InContainer(std::vector<SceneObject> objects) {
  Scene scene;
  scene.objects = Container::Walls();
  for (auto& o : objects) scene.objects.push_back(std::move(o));
  return scene;
}

// A Kinect at the container's opening, 1.6 m high, looking in and 35° down.
Pose SensorAtOpening() {
  Pose X_WS;
  X_WS.p_WB = Eigen::Vector3d(0.3, 0.0, 1.6);
  X_WS.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ())) *
              Eigen::Quaterniond(Eigen::AngleAxisd(35 * kDeg, Eigen::Vector3d::UnitY()));
  return X_WS;
}

WorldCloud Scan(const Scene& scene, std::uint64_t seed = 1, const std::string& sensor = "kinect") {
  const Pose X_WS = SensorAtOpening();
  const RangeScan scan = SimulateScan(scene, SensorByName(sensor), X_WS, seed);
  return CloudToWorld(scan.points_S, scan.width, scan.height, X_WS);
}

// The detection of a scan from X_WS with the default settings.
DetectionResult DetectFrom(const Scene& scene, const Pose& X_WS) {
  const RangeScan scan = SimulateScan(scene, SensorByName("kinect"), X_WS, 1);
  return DetectObjects(CloudToWorld(scan.points_S, scan.width, scan.height, X_WS), scene.objects, {});
}

DetectionResult ScanAndDetect(const Scene& scene, const DetectorSettings& settings = {}, std::uint64_t seed = 1,
                              const std::string& sensor = "kinect") {
  return DetectObjects(Scan(scene, seed, sensor), scene.objects, settings);
}

// The detection nearest `truth` and its error.
std::pair<const DetectedObject*, PoseError> Nearest(const DetectionResult& result, const SceneObject& truth) {
  const DetectedObject* best = nullptr;
  PoseError best_error;
  best_error.translation = std::numeric_limits<double>::infinity();
  for (const auto& object : result.objects) {
    const auto error = DetectionError(truth, object.shape, object.pose);
    if (error && error->translation < best_error.translation) {
      best = &object;
      best_error = *error;
    }
  }
  return {best, best_error};
}

void ExpectFound(const DetectionResult& result, const SceneObject& truth, double max_size = 0.03) {
  const auto [found, error] = Nearest(result, truth);
  ASSERT_NE(found, nullptr) << truth.id << " not detected";
  EXPECT_LT(error.translation, kMaxTranslation) << truth.id;
  EXPECT_LT(error.rotation, kMaxRotation) << truth.id;
  EXPECT_LT(error.size, max_size) << truth.id;
  EXPECT_GT(found->confidence, 0.0);
  EXPECT_GT(found->points, 0);
}

const Box kCarton{{0.59, 0.57, 0.55}};  // the thesis' carton boxes

TEST(Detector, FindsASingleBoxAtItsPoseWithoutACatalogue) {
  const Scene scene = InContainer({Movable("box", kCarton, {-1.2, 0.2, 0.275}, 25 * kDeg)});
  const DetectionResult result = ScanAndDetect(scene);
  ASSERT_EQ(result.objects.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<Box>(result.objects[0].shape));
  EXPECT_FALSE(result.objects[0].from_catalogue);
  ExpectFound(result, scene.objects.back());
}

TEST(Detector, SplitsTwoTouchingIdenticalBoxesByTheCatalogue) {
  const Scene scene =
      InContainer({Movable("left", kCarton, {-1.2, 0.285, 0.275}), Movable("right", kCarton, {-1.2, -0.285, 0.275})});
  DetectorSettings settings;
  settings.catalogue = {kCarton};
  const DetectionResult result = ScanAndDetect(scene, settings);
  EXPECT_EQ(result.objects.size(), 2u);
  for (const auto& truth : {scene.objects[scene.objects.size() - 2], scene.objects.back()}) {
    ExpectFound(result, truth, 1e-9);
  }
  // Without the catalogue the two look like one box twice as wide.
  EXPECT_EQ(ScanAndDetect(scene).objects.size(), 1u);
}

TEST(Detector, FindsALyingAndAStandingCylinder) {
  const Scene scene = InContainer({Movable("standing", Cylinder{0.2, 0.6, 36}, {-1.3, 0.5, 0.3}),
                                   Movable("lying", Cylinder{0.15, 0.8, 36}, {-1.1, -0.4, 0.15}, 0.0, 90 * kDeg)});
  const DetectionResult result = ScanAndDetect(scene);
  for (const auto& truth : {scene.objects[scene.objects.size() - 2], scene.objects.back()}) {
    const auto [found, error] = Nearest(result, truth);
    ASSERT_NE(found, nullptr) << truth.id;
    EXPECT_TRUE(std::holds_alternative<Cylinder>(found->shape)) << truth.id;
    ExpectFound(result, truth);
  }
}

// Dark rubber loses many returns: the tires' surfaces grow across the holes.
// A bulge makes a barrel: its radii from the profile of its side, its centre from its middle
// ring.
TEST(Detector, FindsALyingAndAStandingBarrelByTheirBulge) {
  const Barrel lying_shape{0.2, 0.25, 0.7, 36}, standing_shape{0.22, 0.27, 0.6, 36};
  const Scene scene = InContainer({Movable("standing", standing_shape, {-1.3, 0.5, 0.3}),
                                   Movable("lying", lying_shape, {-1.1, -0.45, 0.25}, 0.0, 90 * kDeg)});
  const DetectionResult result = ScanAndDetect(scene);
  for (const auto& [truth, shape] : {std::pair{scene.objects[scene.objects.size() - 2], standing_shape},
                                     std::pair{scene.objects.back(), lying_shape}}) {
    const auto [found, error] = Nearest(result, truth);
    ASSERT_NE(found, nullptr) << truth.id;
    const auto* barrel = std::get_if<Barrel>(&found->shape);
    ASSERT_NE(barrel, nullptr) << truth.id << " is no barrel";
    EXPECT_NEAR(barrel->mid_radius, shape.mid_radius, 0.02) << truth.id;
    EXPECT_NEAR(barrel->end_radius, shape.end_radius, 0.03) << truth.id;
    EXPECT_LT(error.translation, kMaxTranslation + 0.01) << truth.id;
    EXPECT_LT(error.rotation, kMaxRotation) << truth.id;
  }
}

// Seen from above at 1.9 m, a short standing barrel's cap and side blur into one surface at
// the rim, which is neither a cylinder nor two planes: the flat cap is split off, and the
// side found where the barrel stands. (Its axis still comes out tilted, by 22°: the side
// alone is a short band, and the cap then does not join it.)
TEST(Detector, FindsAShortStandingBarrelWhoseCapAndSideBlurTogether) {
  const Barrel shape{0.237, 0.281, 0.30, 36};
  const Scene scene = InContainer({Movable("standing", shape, {-0.914, -0.541, 0.151})});
  Pose X_WS = DefaultSensorPose();
  X_WS.p_WB.x() = 0.9;
  const DetectionResult result = DetectFrom(scene, X_WS);  // held: Nearest points into it
  const auto [found, error] = Nearest(result, scene.objects.back());
  ASSERT_NE(found, nullptr) << "not detected";
  EXPECT_FALSE(std::holds_alternative<Box>(found->shape));
  EXPECT_LT(error.translation, 0.05);
}

// Thin round objects lying at the container's mouth, seen from the default mounting (the last
// objects of two unloadings from clouds, docs/evaluation/detect.md): at the outline of a side of
// radius 0.12 m the normals tilt from the radial direction by 8–11° at the median, over the 6°
// that keeps a carton's crease out, and the side was dropped.
TEST(Detector, FindsThinLyingRoundObjectsAtTheMouth) {
  SceneObject barrel = Movable("barrel", Barrel{0.118, 0.128, 0.774, 36}, {-0.160, -0.203, 0.128});
  barrel.pose.q_WB = Eigen::Quaterniond(0.6441, -0.6596, 0.2281, 0.3131).normalized();
  SceneObject cylinder = Movable("cylinder", Cylinder{0.119, 0.362, 36}, {-0.168, -0.540, 0.119});
  cylinder.pose.q_WB = Eigen::Quaterniond(0.7037, -0.6672, -0.2342, -0.0697).normalized();
  for (const auto& truth : {barrel, cylinder}) {
    const DetectionResult result = DetectFrom(InContainer({truth}), DefaultSensorPose());
    const auto [found, error] = Nearest(result, truth);
    ASSERT_NE(found, nullptr) << truth.id << " not detected";
    EXPECT_FALSE(std::holds_alternative<Box>(found->shape)) << truth.id;
    EXPECT_LT(error.translation, 0.05) << truth.id;
  }
}

TEST(Detector, FindsRubberTiresLyingAndStandingByTheCatalogue) {
  const Cylinder tire{0.316, 0.205, 36};
  SceneObject lying = Movable("lying", tire, {-1.6, 0.5, 0.1025});
  SceneObject standing = Movable("standing", tire, {-1.5, -0.5, 0.316}, 60 * kDeg, 90 * kDeg);
  lying.surface = standing.surface = "rubber";
  const Scene scene = InContainer({lying, standing});
  DetectorSettings settings;
  settings.catalogue = DefaultCatalogue();
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const DetectionResult result = ScanAndDetect(scene, settings, seed);
    for (const auto& truth : {lying, standing}) {
      const auto [detection, error] = Nearest(result, truth);
      found += detection != nullptr && error.translation < kMaxTranslation && error.rotation < kMaxRotation ? 1 : 0;
    }
    for (const auto& object : result.objects) EXPECT_TRUE(std::holds_alternative<Cylinder>(object.shape)) << seed;
  }
  EXPECT_GE(found, 4) << "of 8";  // 0 of 8 when the surfaces stop at every missing return
}

TEST(Detector, FindsAPartlyOccludedBoxOfTheCatalogue) {
  // A low box in front hides the lower half of the carton's front face.
  const Box low{{0.3, 0.8, 0.3}};
  const Scene scene =
      InContainer({Movable("carton", kCarton, {-1.6, 0.0, 0.275}), Movable("front", low, {-1.0, 0.0, 0.15})});
  DetectorSettings settings;
  settings.catalogue = {kCarton, low};
  const DetectionResult result = ScanAndDetect(scene, settings);
  EXPECT_EQ(result.objects.size(), 2u);
  ExpectFound(result, scene.objects[scene.objects.size() - 2], 1e-9);
  ExpectFound(result, scene.objects.back(), 1e-9);
}

// Two faces of a carton whose crease the normals blurred into one smooth surface: a
// cylinder fitted to them (radius 0.48 m) is no cylinder, since its normals do not point away
// from its axis; the surface is split into the two faces, and the carton found. A pile where
// this happened: 50 generated cartons, the Kinect 1.5 m in front of the open end
// (`eval detect`'s pose).
TEST(Detector, ACreaseBlurredIntoOneSurfaceIsNoCylinder) {
  Scene pile = ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/cartons_50_seed501.json");
  const std::vector<SceneObject> walls = Container::Walls();
  pile.objects.insert(pile.objects.begin(), walls.begin(), walls.end());
  Pose X_WS;
  X_WS.p_WB = Eigen::Vector3d(1.5, 0.0, Container::kHeight / 2.0);
  X_WS.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ())) *
              Eigen::Quaterniond(Eigen::AngleAxisd(15.0 * kDeg, Eigen::Vector3d::UnitY()));
  const RangeScan scan = SimulateScan(pile, SensorByName("kinect"), X_WS, 501015);
  DetectorSettings settings;
  settings.catalogue = DefaultCatalogue();
  const DetectionResult result =
      DetectObjects(CloudToWorld(scan.points_S, scan.width, scan.height, X_WS), pile.objects, settings);
  for (const auto& object : result.objects) EXPECT_TRUE(std::holds_alternative<Box>(object.shape));
  const auto carton =
      std::find_if(pile.objects.begin(), pile.objects.end(), [](const auto& o) { return o.id == "B24"; });
  ASSERT_NE(carton, pile.objects.end());
  const auto [nearest, error] = Nearest(result, *carton);
  ASSERT_NE(nearest, nullptr);
  EXPECT_LT(error.translation, kMaxTranslation + 0.01);
}

TEST(Detector, AnEmptyContainerHasNoObjects) {
  const DetectionResult result = ScanAndDetect(InContainer({}));
  EXPECT_TRUE(result.objects.empty());
  EXPECT_GT(result.returns, 0);
  EXPECT_LT(result.kept, result.returns / 100);  // the walls and floor are cropped
}

TEST(Detector, RefusesACloudWhoseSizesDisagree) {
  WorldCloud cloud;
  cloud.width = 4;
  cloud.height = 4;
  cloud.points_W.assign(15, Eigen::Vector3f::Zero());
  EXPECT_THROW(DetectObjects(cloud, {}), InputError);
  EXPECT_THROW(CloudToWorld(cloud.points_W, 4, 4, Pose{}), InputError);
  cloud.points_W.assign(16, Eigen::Vector3f::Zero());
  cloud.X_WS.p_WB.x() = std::nan("");
  EXPECT_THROW(DetectObjects(cloud, {}), InputError);
}

// The thesis' baseline: a template of the catalogue, FPFH + SAC-IA, then NDT.
void ExpectWithin(const DetectionResult& result, const SceneObject& truth, double max_translation, double max_size) {
  const auto [found, error] = Nearest(result, truth);
  EXPECT_NE(found, nullptr) << truth.id << " not detected";
  EXPECT_LT(error.translation, max_translation) << truth.id;
  EXPECT_LT(error.rotation, kMaxRotation) << truth.id;
  EXPECT_LT(error.size, max_size) << truth.id;
}

TEST(FpfhNdt, FindsALoneTireAndALoneCartonAtTheirPoses) {
  const Cylinder tire{0.316, 0.205, 36};
  FpfhNdtSettings settings;
  settings.catalogue = {kCarton, tire};
  const SceneObject lone_tire = Movable("tire", tire, {-1.2, -0.2, 0.1025});
  Scene scene = InContainer({lone_tire});
  DetectionResult result = DetectByFpfhNdt(Scan(scene), scene.objects, settings);
  EXPECT_EQ(result.objects.size(), 1u);
  ExpectWithin(result, lone_tire, kMaxTranslation, 1e-9);
  EXPECT_LT(result.unexplained, result.kept / 5);
  // The carton is nearly a cube, and a template cannot tell its sides apart when its bottom is
  // hidden: it may take the 0.59 m side for the 0.55 m one (the centre then 2 cm off).
  const SceneObject carton = Movable("carton", kCarton, {-1.3, 0.3, 0.275}, 20 * kDeg);
  scene = InContainer({carton});
  result = DetectByFpfhNdt(Scan(scene), scene.objects, settings);
  EXPECT_EQ(result.objects.size(), 1u);
  ExpectWithin(result, carton, 0.03, 0.045);
  EXPECT_LT(result.unexplained, result.kept / 5);
}

TEST(FpfhNdt, IsRepeatableForASeedAndFindsNothingInAnEmptyContainer) {
  const Scene scene =
      InContainer({Movable("a", kCarton, {-1.2, 0.3, 0.275}), Movable("b", kCarton, {-1.2, -0.3, 0.275})});
  const WorldCloud cloud = Scan(scene);
  const DetectionResult first = DetectByFpfhNdt(cloud, scene.objects);
  const DetectionResult second = DetectByFpfhNdt(cloud, scene.objects);
  ASSERT_EQ(first.objects.size(), second.objects.size());
  for (size_t i = 0; i < first.objects.size(); ++i) {
    EXPECT_TRUE(first.objects[i].pose.p_WB.isApprox(second.objects[i].pose.p_WB)) << i;
  }
  const Scene empty = InContainer({});
  EXPECT_TRUE(DetectByFpfhNdt(Scan(empty), empty.objects).objects.empty());
}

TEST(FpfhNdt, RefusesATemplateItCannotSampleAndABadCloud) {
  const Scene scene = InContainer({});
  FpfhNdtSettings settings;
  settings.catalogue = {Barrel{0.28, 0.3, 0.88, 36}};
  EXPECT_THROW(DetectByFpfhNdt(Scan(scene), scene.objects, settings), InputError);
  WorldCloud cloud;
  cloud.width = 2;
  cloud.height = 2;
  cloud.points_W.assign(3, Eigen::Vector3f::Zero());
  EXPECT_THROW(DetectByFpfhNdt(cloud, {}), InputError);
}

TEST(DetectionError, AllowsTheSymmetriesOfABoxAndACylinder) {
  SceneObject truth = Movable("b", Box{{0.6, 0.4, 0.3}}, {0, 0, 0});
  // The same box described with its x and y axes swapped and turned 90° about z.
  Pose turned;
  turned.q_WB = RollPitchYaw(0, 0, 90 * kDeg);
  auto error = DetectionError(truth, Box{{0.4, 0.6, 0.3}}, turned);
  ASSERT_TRUE(error);
  EXPECT_NEAR(error->rotation, 0.0, 1e-9);
  EXPECT_NEAR(error->size, 0.0, 1e-9);
  // The same sizes turned 90°: a different box.
  error = DetectionError(truth, Box{{0.6, 0.4, 0.3}}, turned);
  EXPECT_NEAR(error->rotation, 90 * kDeg, 1e-9);

  truth = Movable("c", Cylinder{0.2, 0.5, 36}, {0, 0, 0});
  Pose flipped;
  flipped.q_WB = RollPitchYaw(180 * kDeg, 0, 33 * kDeg);
  error = DetectionError(truth, Cylinder{0.2, 0.5, 36}, flipped);
  ASSERT_TRUE(error);
  EXPECT_NEAR(error->rotation, 0.0, 1e-6);
  EXPECT_FALSE(DetectionError(truth, Box{{0.6, 0.4, 0.3}}, flipped));
}

}  // namespace
}  // namespace pilesafe
