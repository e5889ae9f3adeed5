// Decisions on noisy detections (docs/design.md, "Refinement" and "Support under pose
// uncertainty"): hand-built scenes with known answers, noised as a detector would, must be
// ranked without refusal, the supporting objects never called safe, on several seeds.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/scene_io.h"
#include "core/physics/settle.h"
#include "core/pipeline/pipeline.h"
#include "core/sim/pile_generator.h"
#include "core/sim/pose_noise.h"

namespace pilesafe {
namespace {

const std::filesystem::path kData = PILESAFE_TEST_DATA_DIR;
constexpr double kSigmaT = 0.01;     // metres
constexpr double kSigmaRDeg = 1.0;   // degrees
constexpr std::uint64_t kSeeds = 5;  // noise draws per scene

SceneObject StaticBox(const std::string& id, const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  SceneObject o;
  o.id = id;
  o.is_static = true;
  o.shape = Box{size};
  o.pose.p_WB = centre;
  return o;
}

// Four 0.4 m boxes side by side on a floor, between two walls that leave 1 mm of play: a yaw
// error of 1° makes each 7 mm wider than its slot.
Scene WallToWallRow() {
  Scene scene;
  scene.name = "row";
  scene.objects.push_back(StaticBox("floor", {3.0, 1.0, 0.2}, {0, 0, -0.1}));
  scene.objects.push_back(StaticBox("left", {0.1, 1.0, 0.6}, {-0.8505 - 0.05, 0, 0.3}));
  scene.objects.push_back(StaticBox("right", {0.1, 1.0, 0.6}, {0.8505 + 0.05, 0, 0.3}));
  for (int i = 0; i < 4; ++i) {
    SceneObject box = StaticBox("B" + std::to_string(i + 1), {0.4, 0.4, 0.4}, {-0.6 + 0.4 * i, 0, 0.2});
    box.is_static = false;
    scene.objects.push_back(box);
  }
  return scene;
}

struct Decided {
  RefineStageResult refined;
  SupportGraph graph;
  CandidateRanking ranking;
};

Decided DecideNoisy(Scene scene, std::uint64_t seed) {
  ApplyPoseNoise(&scene, kSigmaT, kSigmaRDeg, seed);
  Decided d;
  d.refined = RunRefineStage(scene, {}, "noisy");
  EXPECT_EQ(d.refined.status, StageStatus::kOk) << d.refined.reason;
  d.graph = RunSupportStage(d.refined.scene, "noisy", {}, {.samples_min = 16, .seed = seed});
  d.ranking = RunDecisionStage(d.graph);
  return d;
}

std::string Id(const Decided& d, int object) { return d.graph.ids[object]; }

// Runs a scene under noise on every seed: never refused, never a supporter called safe.
void ExpectRankedWithoutRefusal(const Scene& scene, const std::vector<std::string>& supporters) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE(scene.name + ", seed " + std::to_string(seed));
    const Decided d = DecideNoisy(scene, seed);
    ASSERT_TRUE(d.ranking.status == StageStatus::kOk || d.ranking.status == StageStatus::kNoSafeObject)
        << StageStatusName(d.ranking.status) << ": " << d.ranking.reason;
    EXPECT_GE(d.graph.samples, 16);
    ASSERT_FALSE(d.ranking.ranking.empty());
    for (const auto& candidate : d.ranking.ranking) {
      EXPECT_EQ(candidate.samples, d.graph.samples);
      const bool supporter =
          std::find(supporters.begin(), supporters.end(), Id(d, candidate.object)) != supporters.end();
      if (supporter) {
        EXPECT_LT(candidate.p_safe, DecisionSettings::kDefaultPSafeMin) << Id(d, candidate.object) << " called safe";
        EXPECT_GT(candidate.expected_cost, 0.5) << Id(d, candidate.object);
      }
    }
    const auto& best = d.ranking.ranking.front();
    EXPECT_EQ(std::find(supporters.begin(), supporters.end(), Id(d, best.object)), supporters.end())
        << Id(d, best.object) << " ranked first";
  }
}

TEST(NoisyDetectionTest, AStackOfThreeIsRankedTopFirstAndTheBottomNeverSafe) {
  ExpectRankedWithoutRefusal(ReadScene(kData / "stack_of_three.json"), {"bottom", "middle"});
}

TEST(NoisyDetectionTest, ABridgeWithItsWeightOverTheGapIsNeverRemovedFromBelow) {
  ExpectRankedWithoutRefusal(ReadScene(kData / "plank_across_gap.json"), {"left", "right"});
}

TEST(NoisyDetectionTest, APlankLeaningOnABoxKeepsTheBoxUnsafe) {
  ExpectRankedWithoutRefusal(ReadScene(kData / "plank_on_tall_box.json"), {"tall"});
}

TEST(NoisyDetectionTest, AWallToWallRowTurnedByTheNoiseIsTurnedBackNotRefused) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Decided d = DecideNoisy(WallToWallRow(), seed);
    EXPECT_EQ(d.ranking.status, StageStatus::kOk) << d.ranking.reason;
    EXPECT_TRUE(d.graph.unexplained.empty());
  }
}

TEST(NoisyDetectionTest, RefinementStaysWithinEachBoundOrNamesTheObject) {
  for (const char* file : {"stack_of_three.json", "plank_across_gap.json", "plank_on_tall_box.json"}) {
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      Scene scene = ReadScene(kData / file);
      ApplyPoseNoise(&scene, kSigmaT, kSigmaRDeg, seed);
      const RefineStageResult refined = RunRefineStage(scene, {}, file);
      ASSERT_EQ(refined.moves.size(), scene.objects.size());
      for (size_t i = 0; i < scene.objects.size(); ++i) {
        const auto& id = scene.objects[i].id;
        const bool named =
            std::find(refined.left_bound.begin(), refined.left_bound.end(), id) != refined.left_bound.end();
        const bool within = WithinBound(OffsetOf(refined.scene.objects[i].pose, scene.objects[i].pose),
                                        BoundOf(scene.objects[i].pose_covariance, 3.0), 1e-6);
        EXPECT_TRUE(within || named) << file << " seed " << seed << ": " << id << " left its bound unnamed";
        EXPECT_EQ(refined.moves[i].within_bound, !named) << id;
      }
    }
  }
}

TEST(NoisyDetectionTest, TheSettleClosesTheGapNoiseOpenedUnderARestingBox) {
  Scene scene = ReadScene(kData / "stack_of_three.json");
  for (auto& o : scene.objects) {
    if (!o.is_static) o.pose_covariance = DiagonalPoseCovariance(kSigmaT, 0.01);
  }
  scene.objects[3].pose.p_WB.z() += 0.02;  // top floats 2 cm above middle: 2 σ
  EXPECT_EQ(RunSupportStage(scene, "gap").status, StageStatus::kInconsistent) << "before the settle it touches nothing";
  const RefineStageResult refined = RunRefineStage(scene, {}, "gap");
  ASSERT_EQ(refined.status, StageStatus::kOk);
  EXPECT_NEAR(refined.scene.objects[3].pose.p_WB.z(), 0.8, 0.002) << "dropped back onto the middle box";
  EXPECT_TRUE(refined.left_bound.empty());
  EXPECT_NEAR(refined.moves[3].translation_m, 0.02, 0.003);
  EXPECT_EQ(RunSupportStage(refined.scene, "gap").status, StageStatus::kOk);
}

// A lying cylinder detected 1 cm up the side of the groove between two others rolls down and
// past the bottom before it comes back. Its rest (1 cm from its detection) is within its bound
// (3 σ = 1.2 cm), but the roll overshoots the bound on the way: the bound must stop it without
// holding it there, or it is left hanging on one side and named.
TEST(NoisyDetectionTest, AnObjectThatOvershootsItsBoundOnTheWayComesBackToRestWithinIt) {
  constexpr double r = 0.2;
  Scene scene;
  scene.name = "groove";
  scene.objects.push_back(StaticBox("floor", {4.0, 4.0, 0.1}, {0, 0, -0.05}));
  const Eigen::Quaterniond lying(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  for (const auto& [id, x] : {std::pair{"L", -r}, std::pair{"R", r}, std::pair{"T", 0.01}}) {
    SceneObject o;
    o.id = id;
    o.shape = Cylinder{r, 0.8, 36};
    o.pose.q_WB = lying;
    o.pose.p_WB = {x, 0, r};
    o.is_static = o.id != "T";
    scene.objects.push_back(o);
  }
  SceneObject& top = scene.objects.back();
  top.pose.p_WB.z() = r + std::sqrt(4 * r * r - (0.01 - r) * (0.01 - r)) + 0.003;  // on R's side, 3 mm above
  top.pose_covariance = DiagonalPoseCovariance(0.004, 2.0 * M_PI / 180.0);
  const RefineStageResult refined = RunRefineStage(scene, {}, "groove");
  ASSERT_EQ(refined.status, StageStatus::kOk) << refined.reason;
  EXPECT_TRUE(refined.left_bound.empty()) << "named: " << refined.left_bound.front();
  EXPECT_NEAR(refined.scene.objects[3].pose.p_WB.x(), 0.0, 0.001) << "at the bottom of the groove";
  EXPECT_EQ(RunSupportStage(refined.scene, "groove").status, StageStatus::kOk);
}

TEST(NoisyDetectionTest, AnObjectFloatingFarBeyondItsBoundIsInconsistentByName) {
  Scene scene = ReadScene(kData / "stack_of_three.json");
  ApplyPoseNoise(&scene, kSigmaT, kSigmaRDeg, 1);
  scene.objects[3].pose.p_WB.z() += 0.30;  // 30 cm above everything: 30 σ
  const RefineStageResult refined = RunRefineStage(scene, {}, "scan 9");
  ASSERT_EQ(refined.status, StageStatus::kOk);
  EXPECT_EQ(refined.left_bound, std::vector<std::string>{"top"}) << "held at its bound, and named";
  const CandidateRanking ranking = RunDecisionStage(RunSupportStage(refined.scene, "scan 9", {}, {.samples_min = 16}));
  EXPECT_EQ(ranking.status, StageStatus::kInconsistent);
  EXPECT_NE(ranking.reason.find("\"top\""), std::string::npos) << ranking.reason;
  EXPECT_NE(ranking.reason.find("touches nothing"), std::string::npos) << ranking.reason;
}

// The last object of a pile, alone on the floor: its removal moves nothing, whatever the
// draws say of its own rest (a lying barrel's rest on its middle ring and one cone's side is
// lost in many draws). Safe, unless its detected pose cannot rest: then it is unexplained,
// and never safe.
TEST(NoisyDetectionTest, ALoneObjectIsSafeUnlessItsDetectionCannotRest) {
  int explained = 0;
  for (const char* kind : {"barrel", "cylinder"}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      SCOPED_TRACE(std::string(kind) + ", seed " + std::to_string(seed));
      const Decided d = DecideNoisy(GeneratePile({.kind = kind, .objects = 1, .seed = seed}).scene, seed);
      ASSERT_EQ(d.ranking.ranking.size(), 1u);
      const bool unexplained = !d.graph.unexplained.empty();
      explained += !unexplained;
      EXPECT_EQ(d.ranking.ranking.front().p_safe, unexplained ? 0.0 : 1.0);
      EXPECT_EQ(d.ranking.ranking.front().expected_cost, 0.0);
    }
  }
  EXPECT_GE(explained, 6);
}

TEST(NoisyDetectionTest, TheSamePoseSamplesGiveTheSameAnswer) {
  const Decided a = DecideNoisy(ReadScene(kData / "plank_across_gap.json"), 3);
  const Decided b = DecideNoisy(ReadScene(kData / "plank_across_gap.json"), 3);
  ASSERT_EQ(a.ranking.ranking.size(), b.ranking.ranking.size());
  for (size_t i = 0; i < a.ranking.ranking.size(); ++i) {
    EXPECT_EQ(a.ranking.ranking[i].object, b.ranking.ranking[i].object);
    EXPECT_EQ(a.ranking.ranking[i].p_safe, b.ranking.ranking[i].p_safe);
  }
}

}  // namespace
}  // namespace pilesafe
