#include "core/pipeline/pipeline.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/decide/cso_decision.h"
#include "core/io/scene_io.h"
#include "tests/common/learn_helpers.h"

namespace pilesafe {
namespace {

using namespace std::chrono_literals;

Scene Stack() { return ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/stack_of_three.json"); }

std::vector<std::string> Ranked(const CandidateRanking& r, const std::vector<std::string>& ids) {
  std::vector<std::string> out;
  for (const auto& c : r.ranking) out.push_back(ids[c.object]);
  return out;
}

TEST(PipelineTest, TheThreeStagesRankAStackTopFirst) {
  const RefineStageResult refined = RunRefineStage(Stack(), {}, "stack");
  ASSERT_EQ(refined.status, StageStatus::kOk);
  EXPECT_TRUE(refined.result.success);
  EXPECT_EQ(refined.result.nodes, 0);  // nothing penetrates
  const SupportGraph graph = RunSupportStage(refined.scene, "stack");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  // Cascade SUPP: bottom holds middle and top, middle holds top; the direct ones are marked.
  const std::vector<SupportRelation> expected = {{1, 2, 1.0, true}, {1, 3, 1.0, false}, {2, 3, 1.0, true}};
  EXPECT_EQ(graph.supp, expected);
  const CandidateRanking ranking = RunDecisionStage(graph);
  EXPECT_EQ(ranking.status, StageStatus::kOk);
  EXPECT_EQ(Ranked(ranking, graph.ids), (std::vector<std::string>{"top", "middle", "bottom"}));
}

TEST(PipelineTest, TheTranslationSearchMovesASunkObjectOutAndKeepsItsOrientation) {
  Scene scene = Stack();
  scene.objects[3].pose.p_WB.z() -= 0.03;  // top sinks 3 cm into middle
  const RefineStageResult refined = RunRefineStage(scene, {.settle = std::nullopt}, "stack");
  ASSERT_TRUE(refined.result.success);
  EXPECT_NEAR(refined.scene.objects[3].pose.p_WB.z(), 0.8, 1e-6);
  EXPECT_EQ(refined.scene.objects[3].pose.q_WB.coeffs(), scene.objects[3].pose.q_WB.coeffs());
  EXPECT_EQ(RunSupportStage(refined.scene, "stack").status, StageStatus::kOk);
  EXPECT_EQ(RunSupportStage(scene, "stack").status, StageStatus::kInconsistent);
}

TEST(PipelineTest, WallFrictionIsOnByDefaultAndWithoutItTheGrippedBoxIsUnexplained) {
  // A box gripped between two walls rests with friction on the walls (SupportAnalyzerTest has
  // the mechanism); under docs/design.md's strict statics it is held by nothing seen.
  const Scene scene = ReadScene(std::filesystem::path(PILESAFE_TEST_DATA_DIR) / "box_gripped_between_walls.json");
  const SupportGraph walls = RunSupportStage(scene, "gripped");
  ASSERT_EQ(walls.status, StageStatus::kOk) << walls.reason;
  EXPECT_TRUE(walls.unexplained.empty());
  const SupportGraph strict = RunSupportStage(scene, "gripped", {}, {.wall_friction = false});
  ASSERT_EQ(strict.status, StageStatus::kOk) << strict.reason;
  ASSERT_EQ(strict.unexplained.size(), 1u);
  EXPECT_EQ(strict.ids[strict.unexplained[0]], "box");
  const CandidateRanking ranking = RunDecisionStage(strict);
  EXPECT_EQ(ranking.status, StageStatus::kNoSafeObject) << "an unexplained object is never safe";
}

TEST(PipelineTest, InvalidAndIncompleteScenesGetTheirStatusAndReason) {
  Scene nan = Stack();
  nan.objects[2].pose.p_WB.y() = std::nan("");
  const auto refined = RunRefineStage(nan, {}, "scan 3");
  EXPECT_EQ(refined.status, StageStatus::kInvalid);
  EXPECT_NE(refined.reason.find("scan 3: object \"middle\""), std::string::npos) << refined.reason;
  EXPECT_EQ(RunSupportStage(nan, "scan 3").status, StageStatus::kInvalid);

  Scene incomplete = Stack();
  incomplete.complete = false;
  const SupportGraph graph = RunSupportStage(incomplete, "scan 4");  // no classifier given
  EXPECT_EQ(graph.status, StageStatus::kInvalid);
  EXPECT_EQ(graph.mode, AnalysisMode::kIcso);
  EXPECT_NE(graph.reason.find("support classifier"), std::string::npos) << graph.reason;
  const CandidateRanking ranking = RunDecisionStage(graph);
  EXPECT_EQ(ranking.status, StageStatus::kInvalid);  // relayed
  EXPECT_EQ(ranking.reason, graph.reason);
  EXPECT_TRUE(ranking.ranking.empty());
}

// The stack as an incomplete detection, analysed by a classifier that says lower objects
// support higher ones.
SupportGraph IncompleteStackGraph() {
  Scene incomplete = Stack();
  incomplete.complete = false;
  const SupportClassifier classifier = test::LowerSupportsHigherClassifier();
  const std::vector<Eigen::Vector3f> cloud = {{0.0f, 0.0f, 0.0f}};
  return RunSupportStage(incomplete, "scan 5", {&classifier, &cloud});
}

TEST(PipelineTest, IncompleteDetectionGoesThroughTheWorlds) {
  Scene incomplete = Stack();
  incomplete.complete = false;
  const SupportClassifier classifier = test::LowerSupportsHigherClassifier();
  const SupportGraph graph = IncompleteStackGraph();
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  EXPECT_EQ(graph.mode, AnalysisMode::kIcso);
  EXPECT_EQ(graph.supp.size(), 6u);  // 3 movable objects, every ordered pair
  for (const auto& r : graph.supp) {
    EXPECT_GE(r.probability, 0.0);
    EXPECT_LE(r.probability, 1.0);
    EXPECT_FALSE(r.direct);
  }
  const CandidateRanking ranking = RunDecisionStage(graph, {.p_safe_min = 0.5});  // more likely safe than not
  EXPECT_EQ(ranking.mode, AnalysisMode::kIcso);
  EXPECT_EQ(ranking.status, StageStatus::kOk) << ranking.reason;
  EXPECT_EQ(Ranked(ranking, graph.ids), (std::vector<std::string>{"top", "middle", "bottom"}));
  EXPECT_GT(ranking.ranking.front().p_safe, 0.5);
  EXPECT_LT(ranking.ranking.back().p_safe, 0.5);

  // No cloud: invalid, saying what is missing.
  const SupportGraph no_cloud = RunSupportStage(incomplete, "scan 6", {&classifier, nullptr});
  EXPECT_EQ(no_cloud.status, StageStatus::kInvalid);
  EXPECT_NE(no_cloud.reason.find("point cloud"), std::string::npos) << no_cloud.reason;

  // A probability outside [0, 1] from the wire is refused by name.
  SupportGraph bad = graph;
  bad.supp[0].probability = 1.5;
  EXPECT_THROW(RunDecisionStage(bad), InputError);
}

TEST(PipelineTest, NothingSafeIsSaidSoWithTheRankingKept) {
  const Scene scene = ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/two_planks_leaning.json");
  const SupportGraph graph = RunSupportStage(scene, "planks");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  const CandidateRanking ranking = RunDecisionStage(graph);
  EXPECT_EQ(ranking.status, StageStatus::kNoSafeObject);
  EXPECT_FALSE(ranking.ranking.empty());
  EXPECT_GT(ranking.ranking.front().expected_cost, 0.0);
}

TEST(PipelineTest, NothingSafeOffersTheTwoArmPairsOfTheGraph) {
  const Scene scene = ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/two_planks_leaning.json");
  const SupportGraph graph = RunSupportStage(scene, "planks");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  // The CLI's decision computes its pairs from the same analysis.
  const SupportAnalyzer analyzer(BuildBodies(scene.objects, "planks"),
                                 {.contact_tolerance = scene.contact_tolerance, .friction_max = scene.friction_max});
  const Decision cli = DecideCso(analyzer, graph.ids);
  ASSERT_FALSE(cli.two_arm.empty());
  ASSERT_EQ(graph.two_arm.size(), cli.two_arm.size());
  for (size_t i = 0; i < cli.two_arm.size(); ++i) {
    EXPECT_EQ(graph.two_arm[i].remove, cli.two_arm[i].remove);
    EXPECT_EQ(graph.two_arm[i].hold, cli.two_arm[i].hold);
  }
  const CandidateRanking ranking = RunDecisionStage(graph);
  EXPECT_EQ(ranking.status, StageStatus::kNoSafeObject);
  EXPECT_EQ(ranking.two_arm.size(), graph.two_arm.size());
  // A pile with a safe removal offers none.
  EXPECT_TRUE(RunSupportStage(Stack(), "stack").two_arm.empty());
}

TEST(PipelineTest, TheGraphCarriesTheObjectsTheArmNeeds) {
  Scene scene = Stack();
  scene.objects[3].pose_covariance = DiagonalPoseCovariance(0.01, 0.02);
  const SupportGraph graph = RunSupportStage(scene, "stack");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  ASSERT_EQ(graph.objects.size(), scene.objects.size());
  EXPECT_EQ(graph.objects[3], scene.objects[3]);
}

TEST(PipelineTest, SafeMeansPSafeAtLeastTheThreshold) {
  const SupportGraph graph = IncompleteStackGraph();
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  const double best = RunDecisionStage(graph, {.p_safe_min = 0.0}).ranking.front().p_safe;
  ASSERT_GT(best, 0.0);
  ASSERT_LT(best, 1.0);
  EXPECT_EQ(RunDecisionStage(graph, {.p_safe_min = best}).status, StageStatus::kOk);
  const CandidateRanking strict = RunDecisionStage(graph, {.p_safe_min = std::nextafter(best, 2.0)});
  EXPECT_EQ(strict.status, StageStatus::kNoSafeObject);
  EXPECT_FALSE(strict.ranking.empty());  // kept, for an operator or a two-arm plan
  try {
    RunDecisionStage(graph, {.p_safe_min = 1.5});
    FAIL() << "p_safe_min 1.5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p_safe_min 1.5 is not within [0, 1]"), std::string::npos) << e.what();
  }
}

// 40 detected objects, every support probability 0.5: the worlds are estimated, and the time
// budget ends the estimate instead of blocking the decision service for tens of seconds.
TEST(PipelineTest, TheTimeBudgetBoundsALargeIncompleteDecision) {
  SupportGraph graph;
  graph.mode = AnalysisMode::kIcso;
  constexpr int kObjects = 40;
  for (int i = 0; i < kObjects; ++i) {
    graph.ids.push_back("o" + std::to_string(i));
    graph.is_static.push_back(false);
    graph.centroids_W.emplace_back(0.0, 0.0, 0.1 * i);
  }
  for (int a = 0; a < kObjects; ++a)
    for (int b = 0; b < kObjects; ++b)
      if (a != b) graph.supp.push_back({a, b, 0.5, false});
  // A budget spent at once: the estimate stops at its minimum of samples (possible_worlds_test
  // counts them) and the ranking still covers every object.
  const CandidateRanking ranking = RunDecisionStage(graph, {.time_budget = std::chrono::nanoseconds(1)});
  EXPECT_EQ(ranking.ranking.size(), static_cast<size_t>(kObjects));
  EXPECT_EQ(ranking.status, StageStatus::kNoSafeObject) << "with every p = 0.5 nothing is 90 % safe";
}

// Under incomplete detection the safe candidates go highest first, the others by expected
// cost (docs/decisions/0006): "low" is safe with the least expected cost, "high" safe and
// higher, "base" unsafe. A complete detection keeps the order of expected cost.
TEST(PipelineTest, IncompleteDetectionTakesTheSafeCandidatesFromTheTop) {
  SupportGraph graph;
  graph.mode = AnalysisMode::kIcso;
  graph.ids = {"base", "low", "high"};
  graph.is_static = {false, false, false};
  graph.centroids_W = {{0.0, 0.0, 0.2}, {1.0, 0.0, 0.3}, {2.0, 0.0, 0.9}};
  graph.supp = {{0, 1, 0.9, false}, {0, 2, 0.9, false}, {2, 0, 0.05, false}};
  const CandidateRanking ranking = RunDecisionStage(graph);
  ASSERT_EQ(ranking.status, StageStatus::kOk) << ranking.reason;
  ASSERT_EQ(ranking.ranking.size(), 3u);
  std::vector<std::string> order;
  for (const auto& r : ranking.ranking) order.push_back(graph.ids[r.object]);
  EXPECT_EQ(order, (std::vector<std::string>{"high", "low", "base"}));
  EXPECT_LT(ranking.ranking[1].expected_cost, ranking.ranking[0].expected_cost) << "low is the cheaper of the two";
  EXPECT_GE(ranking.ranking[1].p_safe, DecisionSettings::kDefaultPSafeMin);
  EXPECT_LT(ranking.ranking[2].p_safe, DecisionSettings::kDefaultPSafeMin);
}

TEST(PipelineTest, AnUnexplainedObjectIsNeverSafe) {
  SupportGraph graph = RunSupportStage(Stack(), "stack");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  ASSERT_EQ(RunDecisionStage(graph).status, StageStatus::kOk);
  const int top = 3;  // the only object whose removal moves nothing
  graph.unexplained = {top};
  const CandidateRanking ranking = RunDecisionStage(graph);
  EXPECT_EQ(ranking.status, StageStatus::kNoSafeObject) << ranking.reason;
  EXPECT_EQ(ranking.unexplained, std::vector<int>{top});
  for (const auto& r : ranking.ranking) EXPECT_EQ(r.p_safe, r.object == top ? 0.0 : r.p_safe);
  graph.unexplained = {17};
  EXPECT_THROW(RunDecisionStage(graph), InputError);
}

// Over pose samples: the lower expected cost first; at equal cost the higher p_safe; then
// the higher object. An unexplained object's p_safe is 0 whatever its samples said.
TEST(PipelineTest, SampledCandidatesAreRankedByCostThenPSafeThenHeight) {
  SupportGraph graph = RunSupportStage(Stack(), "stack");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  ASSERT_TRUE(graph.is_static[0]);
  const int bottom = 1, middle = 2, top = 3;
  graph.samples = 10;
  // bottom moves both others in 2 of 10 samples (cost 0.4, p_safe 0.8); middle moves top in
  // 3 (cost 0.3, p_safe 0.7).
  graph.supp = {{bottom, middle, 0.2, true}, {bottom, top, 0.2, false}, {middle, top, 0.3, true}};
  graph.p_safe = {0.0, 0.8, 0.7, 1.0};
  EXPECT_EQ(Ranked(RunDecisionStage(graph, {.p_safe_min = 0.0}), graph.ids),
            (std::vector<std::string>{"top", "middle", "bottom"}));
  // Equal cost (0.4): the higher p_safe first (bottom's two objects move together).
  graph.supp = {{bottom, middle, 0.2, true}, {bottom, top, 0.2, false}, {middle, top, 0.4, true}};
  graph.p_safe = {0.0, 0.8, 0.6, 1.0};
  EXPECT_EQ(Ranked(RunDecisionStage(graph, {.p_safe_min = 0.0}), graph.ids),
            (std::vector<std::string>{"top", "bottom", "middle"}));
  // Equal cost and p_safe: the higher object first.
  graph.supp = {};
  graph.p_safe = {0.0, 1.0, 1.0, 1.0};
  EXPECT_EQ(Ranked(RunDecisionStage(graph), graph.ids), (std::vector<std::string>{"top", "middle", "bottom"}));
  // An unexplained object is ranked as never safe.
  graph.unexplained = {top};
  EXPECT_EQ(Ranked(RunDecisionStage(graph, {.p_safe_min = 0.0}), graph.ids),
            (std::vector<std::string>{"middle", "bottom", "top"}));
}

TEST(PipelineTest, AGraphWhoseRelationsNameNoObjectIsRefused) {
  SupportGraph graph = RunSupportStage(Stack(), "stack");
  graph.supp.push_back({1, 7, 1.0, true});
  EXPECT_THROW(RunDecisionStage(graph), InputError);
  graph.supp.back() = {2, 2, 1.0, true};
  EXPECT_THROW(RunDecisionStage(graph), InputError);
  graph.supp.pop_back();
  graph.centroids_W.pop_back();
  EXPECT_THROW(RunDecisionStage(graph), InputError);
}

TEST(PipelineTest, ModeNamesReadBackAndOthersAreRefused) {
  for (const AnalysisMode mode : {AnalysisMode::kCso, AnalysisMode::kIcso}) {
    EXPECT_EQ(ParseAnalysisMode(AnalysisModeName(mode)), mode);
  }
  EXPECT_EQ(AnalysisModeName(AnalysisMode::kIcso), "icso");
  EXPECT_EQ(ParseAnalysisMode("CSO"), std::nullopt);
  EXPECT_EQ(ParseAnalysisMode(""), std::nullopt);
}

TEST(ScanGateTest, AScanFromTheFutureIsRefusedAndNotAdopted) {
  ScanGate gate(10s, 1s);
  const auto now = ScanGate::Clock::now();
  EXPECT_EQ(gate.Admit(1, now + 500ms, now).verdict, ScanGate::Verdict::kAccepted);  // within the skew allowed
  const auto future = gate.Admit(99, now + 24h * 365, now);
  EXPECT_EQ(future.verdict, ScanGate::Verdict::kFromTheFuture);
  EXPECT_NE(future.reason.find("scan 99 is stamped"), std::string::npos) << future.reason;
  EXPECT_NE(future.reason.find("ahead of this clock, more than the allowed 1.000 s"), std::string::npos)
      << future.reason;
  // The genuine scans after it are still decided: the forged stamp was never the newest.
  EXPECT_EQ(gate.Admit(2, now + 600ms, now + 100ms).verdict, ScanGate::Verdict::kAccepted);
}

TEST(ScanGateTest, OldScansAreTooOldAndEarlierScansAreSuperseded) {
  ScanGate gate(2s, 1s);
  const auto now = ScanGate::Clock::now();
  EXPECT_EQ(gate.Admit(5, now - 3s, now).verdict, ScanGate::Verdict::kTooOld);
  EXPECT_EQ(gate.Admit(5, now - 1s, now).verdict, ScanGate::Verdict::kAccepted);
  EXPECT_EQ(gate.Admit(5, now - 1s, now).verdict, ScanGate::Verdict::kSuperseded);  // the same scan again
  EXPECT_EQ(gate.Admit(4, now - 1500ms, now).verdict, ScanGate::Verdict::kSuperseded);
  EXPECT_EQ(gate.Admit(6, now, now).verdict, ScanGate::Verdict::kAccepted);
  // A restarted sensor: ids from 1 again, but later stamps.
  const auto later = now + 100ms;
  EXPECT_EQ(gate.Admit(1, later, later).verdict, ScanGate::Verdict::kAccepted);
  const auto too_old = gate.Admit(2, later - 5s, later);
  EXPECT_NE(too_old.reason.find("scan 2 is 5.000 s old, more than the allowed 2.000 s"), std::string::npos)
      << too_old.reason;
}

TEST(ScanGateTest, AClockSteppedBackDoesNotSupersedeTheScansTakenAfterTheStep) {
  ScanGate gate(10s, 1s);
  const auto before = ScanGate::Clock::now();
  EXPECT_EQ(gate.Admit(7, before, before).verdict, ScanGate::Verdict::kAccepted);
  EXPECT_FALSE(gate.Admit(8, before + 100ms, before + 100ms).clock_stepped_back_s);
  // The clock steps back an hour: the next scan is stamped an hour before the newest one.
  const auto after = before - 1h;
  const auto stepped = gate.Admit(9, after, after);
  EXPECT_EQ(stepped.verdict, ScanGate::Verdict::kAccepted) << stepped.reason;
  ASSERT_TRUE(stepped.clock_stepped_back_s);
  EXPECT_NEAR(*stepped.clock_stepped_back_s, 3600.1, 1e-6);
  // From then on the order is that of the new clock again.
  EXPECT_EQ(gate.Admit(10, after + 100ms, after + 100ms).verdict, ScanGate::Verdict::kAccepted);
  EXPECT_EQ(gate.Admit(9, after, after + 200ms).verdict, ScanGate::Verdict::kSuperseded);
  // A step back within the allowed skew changes nothing: scans are still ordered by stamp.
  EXPECT_EQ(gate.Admit(11, after - 500ms, after - 500ms).verdict, ScanGate::Verdict::kSuperseded);
}

}  // namespace
}  // namespace pilesafe
