#include "core/learn/support_classifier.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

// A learnable rule on noisy features: X supports Y when X is lower and near (feature 0 < 1).
std::vector<LabelledPair> Synthetic(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<LabelledPair> out(count);
  for (auto& p : out) {
    for (float& f : p.features) f = g(rng);
    p.supports = p.features[0] - p.features[1] + 0.3f * g(rng) < -0.5f;
  }
  return out;
}

class ClassifierTest : public ::testing::TestWithParam<ClassifierKind> {};

TEST_P(ClassifierTest, LearnsARuleAndSurvivesSaveAndLoad) {
  TrainingOptions options;
  options.kind = GetParam();
  options.trees = 50;
  const auto train = Synthetic(1500, 1);
  const auto test = Synthetic(500, 2);
  const SupportClassifier model =
      SupportClassifier::Train(train, FeatureParameters{0.04, 0.25, 3.5}, options, "unit test");
  std::vector<PairFeatureVector> rows;
  for (const auto& p : test) rows.push_back(p.features);
  const std::vector<double> p = model.Predict(rows);
  ASSERT_EQ(p.size(), test.size());
  int right = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p[i], 0.0);
    EXPECT_LE(p[i], 1.0);
    right += (p[i] >= 0.5) == test[i].supports ? 1 : 0;
  }
  EXPECT_GT(right, 0.85 * test.size()) << ClassifierName(GetParam());

  // One file per classifier: ctest runs the three in parallel.
  const auto path =
      std::filesystem::path(::testing::TempDir()) / fmt::format("model_{}.json", ClassifierName(GetParam()));
  model.Save(path);
  const SupportClassifier loaded = SupportClassifier::Load(path);
  EXPECT_EQ(loaded.kind(), GetParam());
  EXPECT_EQ(loaded.features(), (FeatureParameters{0.04, 0.25, 3.5}));
  EXPECT_EQ(loaded.description(), "unit test");
  const std::vector<double> again = loaded.Predict(rows);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(again[i], p[i], 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ClassifierTest,
                         ::testing::Values(ClassifierKind::kRandomForest, ClassifierKind::kBoostedTrees,
                                           ClassifierKind::kSvm),
                         [](const auto& info) { return std::string(ClassifierName(info.param)); });

TEST(SupportClassifierTest, RefusesOneClass) {
  auto pairs = Synthetic(100, 3);
  for (auto& p : pairs) p.supports = false;
  EXPECT_THROW(SupportClassifier::Train(pairs, {}, {}), InputError);
  EXPECT_THROW(SupportClassifier::Train({}, {}, {}), InputError);
}

std::string ExpectLoadError(const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "bad_model.json";
  std::ofstream(path) << text;
  try {
    SupportClassifier::Load(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded: " << text;
  return {};
}

TEST(SupportClassifierTest, BadModelFilesGiveClearErrors) {
  TrainingOptions options;
  options.trees = 5;
  const auto path = std::filesystem::path(::testing::TempDir()) / "good_model.json";
  SupportClassifier::Train(Synthetic(300, 4), {}, options).Save(path);
  std::ifstream in(path);
  const nlohmann::json good = nlohmann::json::parse(in);

  EXPECT_NE(ExpectLoadError("not json").find("not a JSON model file"), std::string::npos);
  EXPECT_NE(ExpectLoadError(R"({"format": "something"})").find("not a pilesafe support model"), std::string::npos);
  auto j = good;
  j["version"] = 7;
  EXPECT_NE(ExpectLoadError(j.dump()).find("version 7"), std::string::npos);
  j = good;
  j["features"]["count"] = 24;
  EXPECT_NE(ExpectLoadError(j.dump()).find("(24 of them)"), std::string::npos);
  j = good;
  j["features"]["definition"] = "thesis-v0";
  EXPECT_NE(ExpectLoadError(j.dump()).find("'thesis-v0'"), std::string::npos);
  j = good;
  j["classifier"] = "neural_network";
  EXPECT_NE(ExpectLoadError(j.dump()).find("unknown classifier 'neural_network'"), std::string::npos);
  j = good;
  j["payload"] = "AAAA";
  EXPECT_NE(ExpectLoadError(j.dump()).find("XGBoost model in it cannot be read"), std::string::npos);
  j = good;
  j["payload"] = "!!!";
  EXPECT_NE(ExpectLoadError(j.dump()).find("not base64"), std::string::npos);
  j = good;
  j.erase("features");
  EXPECT_NE(ExpectLoadError(j.dump()).find("malformed model file"), std::string::npos);
  EXPECT_THROW(SupportClassifier::Load("/nonexistent/model.json"), InputError);
}

}  // namespace
}  // namespace pilesafe
