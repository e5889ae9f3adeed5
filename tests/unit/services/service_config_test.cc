// The service config: the keys of the interface, their defaults, and bad values named.
#include "services/common/service_config.h"

#include <gtest/gtest.h>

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
