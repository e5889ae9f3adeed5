// The service config: the keys of the interface, their defaults, and bad values named.
#include "services/common/service_config.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/common/input_error.h"

#include "tests/common/test_helpers.h"

namespace pilesafe::services {
namespace {

ServiceConfig Parse(const std::string& sections) { return ParseServiceConfig("{" + sections + "}", "cell.json", "."); }

TEST(ServiceConfigTest, TheDefaultsAreTheDocumentedOnes) {
  const ServiceConfig c = Parse("");
  EXPECT_EQ(c.decision.p_safe_min, 0.9);
  EXPECT_EQ(c.decision.max_future_s, 1.0);
  EXPECT_EQ(c.decision.time_budget_s, 2.0);
  EXPECT_EQ(c.decision.samples_min, 16);
  ASSERT_TRUE(c.refiner.options.settle.has_value());
  EXPECT_EQ(c.refiner.options.settle->bound_sigma, 3.0);
  EXPECT_TRUE(c.support.wall_friction);
}

TEST(ServiceConfigTest, EveryKeyIsRead) {
  const ServiceConfig c = Parse(R"("support": {"wall_friction": false},
      "refiner": {"bound_sigma": 2},
      "decision": {"p_safe_min": 0.75, "max_future_s": 0.25, "time_budget_s": 4, "samples_min": 32})");
  EXPECT_FALSE(c.support.wall_friction);
  EXPECT_EQ(c.refiner.options.settle->bound_sigma, 2.0);
  EXPECT_EQ(c.decision.p_safe_min, 0.75);
  EXPECT_EQ(c.decision.max_future_s, 0.25);
  EXPECT_EQ(c.decision.time_budget_s, 4.0);
  EXPECT_EQ(c.decision.samples_min, 32);
  EXPECT_FALSE(Parse(R"("refiner": {"settle": false})").refiner.options.settle.has_value());
}

TEST(ServiceConfigTest, BadValuesAreRejectedByName) {
  using test::ThrowsInputError;
  const auto parse = [](const std::string& sections) { return [sections] { Parse(sections); }; };
  EXPECT_TRUE(ThrowsInputError(parse(R"("refiner": {"bound_sigma": -1})"), {"cell.json", "refiner.bound_sigma", "-1"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("refiner": {"bound_sigma": "NaN"})"), {"refiner.bound_sigma"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("decision": {"p_safe_min": 1.5})"), {"decision.p_safe_min", "1.5", "[0, 1]"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("decision": {"p_safe_min": -0.1})"), {"decision.p_safe_min"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("decision": {"max_future_s": -1})"), {"decision.max_future_s"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("decision": {"time_budget_s": 0})"), {"decision.time_budget_s"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("decision": {"samples_min": 0})"), {"decision.samples_min"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("support": {"wall_friction": 3})"), {"cell.json", "wall_friction"}));
  EXPECT_TRUE(ThrowsInputError(parse(R"("decision": {"p_safe": 0.5})"), {"cell.json", "p_safe"}));
}

}  // namespace
}  // namespace pilesafe::services

namespace pilesafe::services {
namespace {

TEST(ServiceConfigTest, TheDetectorReadsItsCatalogueAndContainerRelativeToTheConfig) {
  const ServiceConfig defaults = Parse("");
  EXPECT_FALSE(defaults.detector.enabled) << "pilesafed's detector is off unless asked for";
  EXPECT_EQ(defaults.detector.sensor, "kinect");
  EXPECT_EQ(defaults.detector.catalogue.size(), 2u) << "the carton and the tire";

  const auto dir = std::filesystem::path(::testing::TempDir()) / "detector_config";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "catalogue.json") << R"([{"box": {"size": [0.4, 0.3, 0.2]}}])";
  std::ofstream(dir / "container.json")
      << R"({"objects": [{"id": "floor", "static": true, "shape": {"box": {"size": [4, 4, 0.2]}},
            "pose": {"position": [0, 0, -0.1], "orientation": [1, 0, 0, 0]}}]})";
  const ServiceConfig c = ParseServiceConfig(
      R"({"detector": {"enabled": true, "sensor": "sr4000", "catalogue": "catalogue.json",
          "container": "container.json"}})",
      "cell.json", dir.string());
  EXPECT_TRUE(c.detector.enabled);
  EXPECT_EQ(c.detector.sensor, "sr4000");
  ASSERT_EQ(c.detector.catalogue.size(), 1u);
  EXPECT_EQ(std::get<Box>(c.detector.catalogue[0]).size, Eigen::Vector3d(0.4, 0.3, 0.2));
  ASSERT_EQ(c.detector.container.size(), 1u);
  EXPECT_EQ(c.detector.container[0].id, "floor");

  for (const auto& [sections, key] : std::vector<std::pair<std::string, std::string>>{
           {R"("detector": {"sensor": "radar"})", "detector.sensor"},
           {R"("detector": {"catalogue": "missing.json"})", "detector.catalogue"},
           {R"("detector": {"container": "missing.json"})", "detector.container"}}) {
    try {
      ParseServiceConfig("{" + sections + "}", "cell.json", dir.string());
      ADD_FAILURE() << sections << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

// The configs the repository ships load as they are; the demo's two differ only in the detector.
TEST(ServiceConfigTest, TheShippedConfigsLoad) {
  const std::string deploy = std::string(PILESAFE_TEST_DATA_DIR) + "/../../deploy";
  EXPECT_TRUE(LoadServiceConfig(deploy + "/config/pilesafed.json").detector.enabled);
  const ServiceConfig poses = LoadServiceConfig(deploy + "/demo/loopback.json");
  const ServiceConfig clouds = LoadServiceConfig(deploy + "/demo/loopback_clouds.json");
  EXPECT_FALSE(poses.detector.enabled) << "the cell's detections would meet the detector's";
  EXPECT_TRUE(clouds.detector.enabled);
  EXPECT_EQ(clouds.dds.domain_id, poses.dds.domain_id);
  EXPECT_EQ(clouds.dds.participant_profile, poses.dds.participant_profile);
  EXPECT_EQ(clouds.dds.qos_file, poses.dds.qos_file);
}

}  // namespace
}  // namespace pilesafe::services
