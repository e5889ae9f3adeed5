// The conversions between the DDS messages and the core types keep every field both ways.
#include "services/common/convert.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/io/scene_io.h"
#include "tests/common/test_helpers.h"

namespace pilesafe::services {
namespace {

namespace msg = pilesafe_msgs::msg;

Scene NoisyStack() {
  Scene scene = ReadScene(std::filesystem::path(PILESAFE_TEST_DATA_DIR) / "stack_of_three.json");
  scene.name = "scan 7";
  for (auto& object : scene.objects) {
    if (!object.is_static) object.pose_covariance = DiagonalPoseCovariance(0.01, M_PI / 180.0);
  }
  scene.objects.back().object_class = "tire";
  scene.objects.back().pose_covariance[5] = scene.objects.back().pose_covariance[30] = 1e-6;  // x–yaw
  return scene;
}

TEST(ConvertTest, ADetectionRoundTripsWithItsCovariancesAndClasses) {
  const Scene scene = NoisyStack();
  const Scene again = SceneFromDetected(ToDetectedMsg(scene, 7, Clock::now()));
  ASSERT_EQ(again.objects.size(), scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    SCOPED_TRACE(scene.objects[i].id);
    EXPECT_EQ(again.objects[i].pose_covariance, scene.objects[i].pose_covariance);
    EXPECT_EQ(ObjectClass(again.objects[i]), ObjectClass(scene.objects[i]));
    EXPECT_EQ(again.objects[i].shape, scene.objects[i].shape);
  }
  EXPECT_EQ(again.objects.back().object_class, "tire");
}

TEST(ConvertTest, ABadCovarianceFromTheWireIsRejectedByTheStages) {
  auto message = ToDetectedMsg(NoisyStack(), 8, Clock::now());
  message.objects()[2].pose_covariance()[1] = 0.5;  // not symmetric
  const RefineStageResult refined = RunRefineStage(SceneFromDetected(message), {}, "scan 8");
  EXPECT_EQ(refined.status, StageStatus::kInvalid);
  EXPECT_NE(refined.reason.find("pose_covariance is not symmetric"), std::string::npos) << refined.reason;
  message.objects()[2].pose_covariance()[1] = std::nan("");
  EXPECT_EQ(RunRefineStage(SceneFromDetected(message), {}, "scan 8").status, StageStatus::kInvalid);
}

TEST(ConvertTest, AGraphRoundTripsWithItsObjectsUnexplainedAndTwoArmPairs) {
  SupportGraph graph = RunSupportStage(NoisyStack(), "scan 7");
  ASSERT_EQ(graph.status, StageStatus::kOk) << graph.reason;
  graph.unexplained = {2};
  graph.two_arm = {{2, 3}};
  std_msgs::msg::Header header;
  header.frame_id("world");
  const SupportGraph again = GraphFromMsg(ToGraphMsg(graph, header, 7));
  EXPECT_EQ(again.ids, graph.ids);
  EXPECT_EQ(again.unexplained, graph.unexplained);
  ASSERT_EQ(again.two_arm.size(), 1u);
  EXPECT_EQ(again.two_arm[0].remove, 2);
  EXPECT_EQ(again.two_arm[0].hold, 3);
  ASSERT_EQ(again.objects.size(), graph.objects.size());
  for (size_t i = 0; i < graph.objects.size(); ++i) {
    SCOPED_TRACE(graph.ids[i]);
    EXPECT_EQ(again.objects[i].shape, graph.objects[i].shape);
    EXPECT_EQ(again.objects[i].pose_covariance, graph.objects[i].pose_covariance);
    EXPECT_EQ(ObjectClass(again.objects[i]), ObjectClass(graph.objects[i]));
    EXPECT_TRUE(test::VectorsNear(again.objects[i].pose.p_WB, graph.objects[i].pose.p_WB, 0.0));
  }

  // An unexplained object that the graph does not list is refused by name.
  auto message = ToGraphMsg(graph, header, 7);
  message.unexplained().push_back("ghost");
  EXPECT_TRUE(test::ThrowsInputError([&] { GraphFromMsg(message); }, {"scan 7", "unexplained", "\"ghost\""}));
}

TEST(ConvertTest, CandidatesCarryTheRankedObjectsAndTheStatusCodes) {
  const SupportGraph graph = RunSupportStage(NoisyStack(), "scan 7");
  const CandidateRanking ranking = RunDecisionStage(graph);
  std_msgs::msg::Header header;
  header.frame_id("world");
  const msg::Candidates candidates = ToCandidatesMsg(ranking, graph, header, 7);
  ASSERT_EQ(candidates.ranking().size(), ranking.ranking.size());
  for (size_t i = 0; i < ranking.ranking.size(); ++i) {
    const SceneObject& object = graph.objects[ranking.ranking[i].object];
    EXPECT_EQ(candidates.ranking()[i].id(), object.id);
    EXPECT_EQ(candidates.ranking()[i].pose().covariance(), object.pose_covariance);
    EXPECT_EQ(candidates.ranking()[i].samples(), 1u);
  }
  msg::Status internal;
  internal.code(msg::Status_Constants::INTERNAL_ERROR);
  EXPECT_EQ(FromStatus(internal, "scan 7"), StageStatus::kInternal);
  internal.code(6);
  EXPECT_TRUE(test::ThrowsInputError([&] { FromStatus(internal, "scan 7"); }, {"scan 7", "unknown status code 6"}));
}

}  // namespace
}  // namespace pilesafe::services
