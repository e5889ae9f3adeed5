#include "core/io/scene_io.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/common/test_helpers.h"

namespace pilesafe {
namespace {

using test::ThrowsInputError;

const std::filesystem::path kData = PILESAFE_TEST_DATA_DIR;

// One object, with `object_fields` spliced into it (after a valid id, shape and pose).
std::string OneObject(const std::string& object_fields, const std::string& shape = R"({"box": {"size": [1, 1, 1]}})",
                      const std::string& pose = R"({"position": [0, 0, 0], "orientation": [1, 0, 0, 0]})") {
  return R"({"objects": [{"id": "B3", "shape": )" + shape + R"(, "pose": )" + pose + object_fields + "}]}";
}

TEST(SceneIoTest, ReadsEveryField) {
  const SceneFile file = ParseSceneFileJson(R"({
    "name": "all", "friction_max": 0.5, "contact_tolerance": 0.001, "complete": false,
    "objects": [{"id": "A", "static": true, "shape": {"cylinder": {"radius": 0.2, "height": 0.5}},
                 "pose": {"position": [1, 2, 3], "orientation": [0, 0, 0, 1]},
                 "mass": 3.5, "friction": 0.4, "surface": "rubber"}],
    "points": "cloud.pcd",
    "truth": {"objects": [{"id": "A", "shape": {"convex": {"vertices": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]}},
                           "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}]},
    "generator": {"seed": 7, "tries": 2, "max_penetration": 0.0004, "kind": "mix", "objects": 1}
  })",
                                            "all.json");
  const Scene& scene = file.scene;
  EXPECT_EQ(scene.name, "all");
  EXPECT_EQ(scene.friction_max, 0.5);
  EXPECT_EQ(scene.contact_tolerance, 0.001);
  EXPECT_FALSE(scene.complete);
  ASSERT_EQ(scene.objects.size(), 1u);
  const SceneObject& a = scene.objects[0];
  EXPECT_TRUE(a.is_static);
  EXPECT_EQ(std::get<Cylinder>(a.shape), (Cylinder{0.2, 0.5, 36})) << "segments default to 36";
  EXPECT_EQ(a.pose.p_WB, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(a.pose.q_WB.z(), 1.0) << "orientation is [w, x, y, z]";
  EXPECT_EQ(a.mass, 3.5);
  EXPECT_EQ(a.friction, 0.4);
  EXPECT_EQ(a.surface, "rubber");
  EXPECT_EQ(file.points, "cloud.pcd");
  ASSERT_EQ(file.truth.size(), 1u);
  EXPECT_EQ(std::get<Convex>(file.truth[0].shape).vertices_B.size(), 4u);
  ASSERT_TRUE(file.generator.has_value());
  EXPECT_EQ(file.generator->seed, 7u);
  EXPECT_EQ(file.generator->tries, 2);
  EXPECT_EQ(file.generator->kind, "mix");
  EXPECT_EQ(ParseSceneFileJson(SceneToJson(file), "again"), file) << "the file's extras are written back";
}

TEST(SceneIoTest, DefaultsApplyWhenFieldsAreAbsent) {
  const SceneFile file = ParseSceneFileJson(OneObject(""), "s.json");
  const Scene& scene = file.scene;
  EXPECT_EQ(scene.friction_max, Scene::kDefaultFrictionMax);
  EXPECT_EQ(scene.contact_tolerance, Scene::kDefaultContactTolerance);
  EXPECT_TRUE(scene.complete);
  EXPECT_FALSE(scene.objects[0].mass.has_value());
  EXPECT_FALSE(file.generator.has_value());
  EXPECT_TRUE(file.truth.empty());
  EXPECT_TRUE(file.points.empty());
}

TEST(SceneIoTest, RoundTripsTheBundledScenes) {
  for (const char* name : {"overlapping_boxes.json", "stack_of_three.json"}) {
    const SceneFile scene = ReadSceneFile(kData / name);
    const std::string json = SceneToJson(scene);
    const SceneFile again = ParseSceneFileJson(json, "again");
    EXPECT_EQ(again, scene) << name;
    EXPECT_EQ(SceneToJson(again), json) << "printing is deterministic";
  }
}

TEST(SceneIoTest, NearlyUnitQuaternionsAreNormalised) {
  const Scene scene = ParseSceneJson(
      OneObject("", R"({"box": {"size": [1, 1, 1]}})", R"({"position": [0, 0, 0], "orientation": [0.9999, 0, 0, 0]})"),
      "s.json");
  EXPECT_NEAR(scene.objects[0].pose.q_WB.norm(), 1.0, 1e-15);
}

TEST(SceneIoTest, BadFilesNameTheFileObjectAndField) {
  const auto parse = [](const std::string& json) { return [json] { ParseSceneJson(json, "scene.json"); }; };
  EXPECT_TRUE(ThrowsInputError(parse(OneObject(R"(, "colour": "red")")), {"scene.json", "colour", "unknown field"}));
  EXPECT_TRUE(
      ThrowsInputError(parse(R"({"objects": [{"id": "B3", "pose": {"position": [0,0,0], "orientation": [1,0,0,0]}}]})"),
                       {"scene.json", "\"B3\"", "shape", "missing"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject("", R"({"box": {"size": [1, 1, 1]}})", "{}")),
                               {"\"B3\"", "pose.position", "expected 3"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"({"objects": [{"id": "B3", "shape": {"box": {"size": [1, 1, 1]}}}]})"),
                               {"\"B3\"", "pose", "missing"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject("", R"({"box": {"size": [0.6, 0, 0.3]}})")),
                               {"scene.json", "\"B3\"", "box size [0.6, 0, 0.3]", "non-positive"}));
  EXPECT_TRUE(
      ThrowsInputError(parse(OneObject("", R"({"barrel": {"end_radius": 0.3, "mid_radius": 0.2, "height": 1}})")),
                       {"\"B3\"", "not be convex"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject("", R"({"box": {"size": [1, 1, 1]}})",
                                               R"({"position": [0, 0, 0], "orientation": [0, 0, 0, 0]})")),
                               {"\"B3\"", "pose.orientation", "zero quaternion"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject("", R"({"box": {"size": [1, 1, 1]}})",
                                               R"({"position": [0, 0, 0], "orientation": [2, 0, 0, 0]})")),
                               {"\"B3\"", "not a unit quaternion"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject("", R"({"box": {"size": [1, 1, 1]}})",
                                               R"({"position": [0, "NaN", 0], "orientation": [1, 0, 0, 0]})")),
                               {"\"B3\"", "pose.position", "not a finite number"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject("", R"({"box": {"size": [1, "Infinity", 1]}})")),
                               {"\"B3\"", "shape.box.size", "not a finite number"}));
  EXPECT_TRUE(ThrowsInputError(parse(OneObject(R"(, "surface": "velvet")")), {"\"B3\"", "velvet"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"({"contact_tolerance": -1})"), {"scene.json", "contact_tolerance"}));
  EXPECT_TRUE(
      ThrowsInputError(parse(R"({"friction_max": 1.4e308})"), {"scene.json", "friction_max", "within [0, 10]"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"({"friction_max": -0.1})"), {"scene.json", "friction_max"}));
  EXPECT_TRUE(ThrowsInputError(parse("{not json"), {"scene.json", "not valid JSON at byte 3"}));
  const std::string two = R"({"objects": [
      {"id": "B3", "shape": {"box": {"size": [1, 1, 1]}}, "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}},
      {"id": "B3", "shape": {"box": {"size": [1, 1, 1]}}, "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}}]})";
  EXPECT_TRUE(ThrowsInputError(parse(two), {"scene.json", "\"B3\"", "duplicate id"}));
  EXPECT_TRUE(
      ThrowsInputError([] { ReadSceneFile("/nonexistent/scene.json"); }, {"/nonexistent/scene.json", "cannot open"}));
}

// A 6×6 covariance as the JSON list of its 36 row-major numbers, with `entries` changed.
std::string CovarianceJson(const std::vector<std::pair<int, std::string>>& entries) {
  std::vector<std::string> values(36, "0");
  for (const auto& [k, v] : entries) values[k] = v;
  std::string out = R"(, "pose_covariance": [)";
  for (size_t k = 0; k < values.size(); ++k) out += (k ? ", " : "") + values[k];
  return out + "]";
}

TEST(SceneIoTest, PoseCovarianceAndObjectClassRoundTrip) {
  const Scene exact = ParseSceneJson(OneObject(""), "s.json");
  EXPECT_EQ(exact.objects[0].pose_covariance, PoseCovariance{}) << "absent: exact";
  EXPECT_EQ(SceneToJson(exact).find("pose_covariance"), std::string::npos) << "an exact pose writes none";

  // σ = 1 cm on x, y, z and 1° on each angle, with a correlation between x and yaw.
  const std::string r2 = "3.0461741978670857e-4";
  const Scene noisy = ParseSceneJson(
      OneObject(CovarianceJson(
                    {{0, "1e-4"}, {7, "1e-4"}, {14, "1e-4"}, {21, r2}, {28, r2}, {35, r2}, {5, "1e-6"}, {30, "1e-6"}}) +
                R"(, "object_class": "tire")"),
      "s.json");
  const PoseCovariance& c = noisy.objects[0].pose_covariance;
  EXPECT_EQ(c[0], 1e-4);
  EXPECT_EQ(c[35], 3.0461741978670857e-4);
  EXPECT_EQ(c[5], 1e-6);
  EXPECT_EQ(c[30], 1e-6);
  EXPECT_EQ(noisy.objects[0].object_class, "tire");
  EXPECT_EQ(ParseSceneJson(SceneToJson(noisy), "again"), noisy);
}

TEST(SceneIoTest, BadPoseCovariancesAreRejectedByName) {
  const auto parse = [](const std::string& fields) {
    return [fields] { ParseSceneJson(OneObject(fields), "s.json"); };
  };
  EXPECT_TRUE(ThrowsInputError(parse(R"(, "pose_covariance": [1, 0, 0])"),
                               {"s.json", "\"B3\"", "pose_covariance", "has 3 numbers, expected 36"}));
  EXPECT_TRUE(ThrowsInputError(parse(CovarianceJson({{0, "1e-4"}, {1, "1e-5"}})),
                               {"s.json", "\"B3\"", "pose_covariance", "not symmetric"}));
  EXPECT_TRUE(ThrowsInputError(parse(CovarianceJson({{0, "1e-4"}, {7, "-1e-4"}})),
                               {"\"B3\"", "pose_covariance", "not positive semi-definite"}));
  // Symmetric with a positive diagonal, yet indefinite: a correlation above 1.
  EXPECT_TRUE(ThrowsInputError(parse(CovarianceJson({{0, "1e-4"}, {7, "1e-4"}, {1, "2e-4"}, {6, "2e-4"}})),
                               {"\"B3\"", "not positive semi-definite"}));
  EXPECT_TRUE(
      ThrowsInputError(parse(CovarianceJson({{0, "\"NaN\""}})), {"\"B3\"", "pose_covariance", "not a finite number"}));
}

TEST(SceneIoTest, DuplicateKeysAndDeepNestingAreRefusedByName) {
  const auto parse = [](const std::string& json) { return [json] { ParseSceneJson(json, "scene.json"); }; };
  const std::string object =
      R"({"id": "B3", "shape": {"box": {"size": [1, 1, 1]}}, "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}})";
  // Protobuf's parser would concatenate the two lists, and keep the last name.
  EXPECT_TRUE(ThrowsInputError(parse(R"({"objects": [)" + object + R"(], "objects": [)" + object + "]}"),
                               {"scene.json", "key \"objects\" appears twice in the top-level object"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"({"name": "a", "name": "b"})"), {"scene.json", "\"name\" appears twice"}));
  EXPECT_TRUE(
      ThrowsInputError(parse(R"({"objects": [{"id": "B3", "id": "B4", "shape": {"box": {"size": [1, 1, 1]}}}]})"),
                       {"\"id\" appears twice in \"objects\""}));
  // A convex vertex list nested 50 deep: Protobuf's own message names nothing.
  std::string deep = "0";
  for (int i = 0; i < 50; ++i) deep = "[" + deep + "]";
  EXPECT_TRUE(ThrowsInputError(parse(R"({"objects": [{"id": "B3", "shape": {"convex": {"vertices": )" + deep + "}}}]}"),
                               {"scene.json", "nested deeper than 16", "\"objects.shape.convex.vertices\""}));
  EXPECT_TRUE(ThrowsInputError(parse(R"({"objects": [)"), {"scene.json", "not valid JSON at byte"}));
}

TEST(SceneIoTest, TooManyObjectsAreRejected) {
  std::string json = R"({"objects": [)";
  for (int i = 0; i <= Scene::kMaxObjects; ++i) {
    if (i > 0) json += ",";
    json += R"({"id": "o)";
    json += std::to_string(i);
    json +=
        R"(", "shape": {"box": {"size": [1, 1, 1]}}, "pose": {"position": [0, 0, 0], "orientation": [1, 0, 0, 0]}})";
  }
  json += "]}";
  EXPECT_TRUE(ThrowsInputError([&] { ParseSceneJson(json, "big.json"); }, {"big.json", "10001 objects", "10000"}));
}

}  // namespace
}  // namespace pilesafe
