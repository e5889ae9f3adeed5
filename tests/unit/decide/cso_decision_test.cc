// The hand-built scenes of tests/data with their known answers: direct SUPP, the cascade,
// the ranking, the two-arm pairs and the inconsistent scene.
#include "core/decide/cso_decision.h"

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/common/demand.h"
#include "core/io/scene_io.h"

namespace pilesafe {
namespace {

const std::filesystem::path kData = PILESAFE_TEST_DATA_DIR;

using Names = std::set<std::pair<std::string, std::string>>;

struct Analysed {
  Scene scene;
  SupportAnalyzer analyzer;
  std::vector<std::string> ids;

  explicit Analysed(const std::string& file, std::optional<double> friction = std::nullopt)
      : scene(ReadScene(kData / file)),
        analyzer(BuildBodies(scene.objects, file), {.contact_tolerance = scene.contact_tolerance,
                                                    .friction_max = friction.value_or(scene.friction_max)}) {
    for (const auto& o : scene.objects) ids.push_back(o.id);
  }
  int Index(const std::string& id) const { return *scene.FindObject(id); }
  Names Supp() const {
    Names out;
    for (const auto& [z, x] : analyzer.DirectSupport()) out.emplace(ids[z], ids[x]);
    return out;
  }
  Names Act() const {
    Names out;
    for (const auto& [u, l] : analyzer.Act()) out.emplace(ids[u], ids[l]);
    return out;
  }
  std::vector<std::string> WouldMove(const std::string& id) const {
    std::vector<std::string> out;
    for (int x : analyzer.WouldMove(Index(id))) out.push_back(ids[x]);
    return out;
  }
  std::vector<std::string> Ranking() const {
    std::vector<std::string> out;
    for (const auto& r : DecideCso(analyzer, ids).ranking) out.push_back(ids[r.object]);
    return out;
  }
};

using Ids = std::vector<std::string>;

// Preconditions hold in the release build too: mismatched lists throw, naming the rule.
TEST(CsoDecisionTest, RankingListsOfDifferentLengthsBreakTheContract) {
  try {
    RankByWouldMove({{}, {0}}, {0.1, 0.2}, {false}, {"a", "b"});
    FAIL() << "no ContractViolation";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("one entry per object"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("core/decide/cso_decision.cc:"), std::string::npos) << e.what();
  }
}

TEST(CsoDecisionTest, StackOfThree) {
  const Analysed s("stack_of_three.json");
  ASSERT_FALSE(s.analyzer.FindInconsistency().has_value());
  EXPECT_EQ(s.Supp(), (Names{{"bottom", "middle"}, {"middle", "top"}})) << "direct only";
  EXPECT_EQ(s.WouldMove("bottom"), (Ids{"middle", "top"})) << "the cascade";
  EXPECT_EQ(s.WouldMove("top"), Ids{});
  EXPECT_EQ(s.Ranking(), (Ids{"top", "middle", "bottom"}));
  const Decision d = DecideCso(s.analyzer, s.ids);
  EXPECT_TRUE(d.any_safe);
  EXPECT_EQ(d.ranking[0].p_safe, 1.0);
  EXPECT_EQ(d.ranking[2].expected_cost, 2.0);
}

TEST(CsoDecisionTest, PlankWithItsCentreOverTheGapNeedsBothSupports) {
  const Analysed s("plank_across_gap.json");
  EXPECT_EQ(s.Supp(), (Names{{"left", "plank"}, {"right", "plank"}}));
  EXPECT_EQ(s.Ranking().front(), "plank");
}

TEST(CsoDecisionTest, PlankWithItsCentreOverOneSupportNeedsOnlyThatOne) {
  const Analysed s("plank_over_one_support.json");
  EXPECT_EQ(s.Supp(), (Names{{"left", "plank"}}));
  EXPECT_EQ(s.WouldMove("right"), Ids{}) << "the far support can go";
  // Two safe objects: the higher one first.
  EXPECT_EQ(s.Ranking(), (Ids{"plank", "right", "left"}));
}

TEST(CsoDecisionTest, PlankLeaningOnATallBoxIsTheOnlySafeObject) {
  // A counter-example to "the topmost object is safe": the tall box is higher.
  const Analysed s("plank_on_tall_box.json");
  EXPECT_EQ(s.Supp(), (Names{{"tall", "plank"}}));
  EXPECT_EQ(s.Act(), (Names{{"plank", "floor"}, {"tall", "floor"}})) << "vertical plane: no ACT between them";
  const Decision d = DecideCso(s.analyzer, s.ids);
  ASSERT_EQ(d.ranking.size(), 2u);
  EXPECT_EQ(s.ids[d.ranking[0].object], "plank");
  EXPECT_EQ(d.ranking[0].expected_cost, 0.0);
  EXPECT_EQ(d.ranking[1].expected_cost, 1.0);
}

TEST(CsoDecisionTest, TwoPlanksLeaningOnEachOtherLeaveNothingSafe) {
  const Analysed s("two_planks_leaning.json");
  EXPECT_EQ(s.Supp(), (Names{{"A", "B"}, {"B", "A"}})) << "mutual support";
  const Decision d = DecideCso(s.analyzer, s.ids);
  EXPECT_FALSE(d.any_safe);
  ASSERT_EQ(d.two_arm.size(), 2u);
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& p : d.two_arm) pairs.emplace(s.ids[p.remove], s.ids[p.hold]);
  EXPECT_EQ(pairs, (Names{{"A", "B"}, {"B", "A"}})) << "hold one, remove the other";
}

TEST(CsoDecisionTest, StopperSupportsTheBoxOnlyWhenTheSlopeIsSteeperThanFriction) {
  // 30° slope: tan 30° = 0.577.
  const Analysed grippy("slope_stopper_mu08.json");
  EXPECT_EQ(grippy.Supp(), Names{}) << "μ = 0.8 holds the box on the slope by itself";
  const Analysed slippery("slope_stopper_mu05.json");
  EXPECT_EQ(slippery.Supp(), (Names{{"stopper", "box"}})) << "μ = 0.5: without the stopper it slides";
  // The same geometry, friction overridden either side of the limit.
  EXPECT_EQ(Analysed("slope_stopper_mu08.json", 0.56).Supp(), (Names{{"stopper", "box"}}));
  EXPECT_EQ(Analysed("slope_stopper_mu08.json", 0.60).Supp(), Names{});
}

TEST(CsoDecisionTest, AnObjectThatCannotRestIsUnexplainedNotInconsistent) {
  const Analysed s("cannot_rest.json");
  EXPECT_FALSE(s.analyzer.FindInconsistency().has_value()) << "it touches the slope: something unseen may hold it";
  EXPECT_EQ(s.analyzer.Unexplained(), std::vector<int>{s.Index("box")});
}

TEST(CsoDecisionTest, AnObjectTouchingNothingIsInconsistentByName) {
  Analysed s("stack_of_three.json");
  s.scene.objects[s.Index("top")].pose.p_WB.z() += 0.30;
  const SupportAnalyzer lifted(BuildBodies(s.scene.objects, "lifted"),
                               {.contact_tolerance = s.scene.contact_tolerance, .friction_max = s.scene.friction_max});
  const auto problem = lifted.FindInconsistency();
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(s.ids[problem->object], "top");
  EXPECT_NE(problem->reason.find("touches nothing"), std::string::npos) << problem->reason;
}

TEST(CsoDecisionTest, AnUnexplainedObjectMovesWhenAnythingItTouchesIsRemoved) {
  // The top box of the stack, pushed half off the middle one so that it cannot rest: it is
  // held by something unseen, so removing the middle (or the bottom, which takes the middle)
  // moves it, and nothing counts it as support for the others.
  Analysed s("stack_of_three.json");
  const auto& top = std::get<Box>(s.scene.objects[s.Index("top")].shape);
  s.scene.objects[s.Index("top")].pose.p_WB.x() += 0.75 * top.size.x();
  const SupportAnalyzer overhang(
      BuildBodies(s.scene.objects, "overhang"),
      {.contact_tolerance = s.scene.contact_tolerance, .friction_max = s.scene.friction_max});
  ASSERT_FALSE(overhang.FindInconsistency().has_value());
  ASSERT_EQ(overhang.Unexplained(), std::vector<int>{s.Index("top")});
  EXPECT_EQ(overhang.WouldMove(s.Index("middle")), std::vector<int>{s.Index("top")});
  EXPECT_EQ(overhang.WouldMove(s.Index("bottom")), (std::vector<int>{s.Index("middle"), s.Index("top")}));
  EXPECT_TRUE(overhang.WouldMove(s.Index("top")).empty());
}

TEST(CsoDecisionTest, PenetrationBeyondTheToleranceIsInconsistent) {
  const Analysed s("overlapping_boxes.json");
  const auto problem = s.analyzer.FindInconsistency();
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->reason.find("penetrates"), std::string::npos) << problem->reason;
}

}  // namespace
}  // namespace pilesafe
