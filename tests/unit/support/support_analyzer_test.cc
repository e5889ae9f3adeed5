// The cascade of the support analysis on hand-built scenes: joint equilibrium, the friction
// margin, the thesis' point of action, friction on the walls, and independence of the order
// of the objects.
#include "core/support/support_analyzer.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/io/scene_io.h"

namespace pilesafe {
namespace {

const std::filesystem::path kData = PILESAFE_TEST_DATA_DIR;
using Moves = std::map<std::string, std::vector<std::string>>;

SupportAnalyzer Analyse(const Scene& scene, SupportOptions options) {
  Bodies bodies = BuildBodies(scene.objects, scene.name);
  std::vector<double> masses = ObjectMasses(scene.objects, bodies.polyhedra());
  return SupportAnalyzer(std::move(bodies), options, std::move(masses));
}

SupportOptions Defaults(const Scene& scene) {
  return {.contact_tolerance = scene.contact_tolerance, .friction_max = scene.friction_max};
}

// The thesis' statics: each object alone, its neighbours held, no margin.
SupportOptions Thesis(const Scene& scene) {
  return SupportOptions::Thesis(scene.contact_tolerance, scene.friction_max);
}

int Index(const Scene& scene, const std::string& id) { return *scene.FindObject(id); }

// removed id -> sorted ids of its cascade, for every movable object.
Moves Cascades(const Scene& scene, const SupportOptions& options) {
  const SupportAnalyzer analyzer = Analyse(scene, options);
  Moves out;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    if (scene.objects[i].is_static) continue;
    auto& moved = out[scene.objects[i].id];
    for (int x : analyzer.WouldMove(i)) moved.push_back(scene.objects[x].id);
    std::sort(moved.begin(), moved.end());
  }
  return out;
}

TEST(SupportAnalyzerTest, JointEquilibriumSeesALightBoxPushedOver) {
  // A 10 kg board leans on a 1 kg box, braced by a 50 kg one. Alone, each object rests
  // once the brace goes (the board on the held box, the box with nothing pushing it);
  // together the board pushes the light box over (Bullet agrees: removal_oracle_test).
  const Scene scene = ReadScene(kData / "board_on_braced_light_box.json");
  EXPECT_EQ(Cascades(scene, Defaults(scene)),
            (Moves{{"board", {}}, {"light_box", {"board"}}, {"brace", {"board", "light_box"}}}));
  EXPECT_EQ(Cascades(scene, Thesis(scene))["brace"], std::vector<std::string>{})
      << "the thesis' statics calls the brace safe";
}

TEST(SupportAnalyzerTest, JointEquilibriumDependsOnTheMasses) {
  // The same scene with the light box as heavy as the brace: nothing tips.
  Scene scene = ReadScene(kData / "board_on_braced_light_box.json");
  scene.objects[Index(scene, "light_box")].mass = 50.0;
  EXPECT_EQ(Cascades(scene, Defaults(scene))["brace"], std::vector<std::string>{});
}

TEST(SupportAnalyzerTest, FrictionMarginAppliesToContactsWithMovableObjects) {
  // A board leaning at 50° needs friction 0.6 at its foot, on a movable mat, once the
  // stopper at its foot goes. At μ = 0.8 it holds (as in Bullet); with the default margin the
  // cascade asks for 0.4 on movable contacts, since the board needed no more before.
  const Scene scene = ReadScene(kData / "board_on_mat_with_stopper.json");
  const int stopper = Index(scene, "stopper"), board = Index(scene, "board");
  EXPECT_EQ(Analyse(scene, Defaults(scene)).WouldMove(stopper), std::vector<int>{board});
  SupportOptions no_margin = Defaults(scene);
  no_margin.friction_margin = 1.0;
  EXPECT_EQ(Analyse(scene, no_margin).WouldMove(stopper), std::vector<int>{});
  // On a static slope the margin does not apply: the hand-built slope scenes keep their
  // exact friction answers (removal_oracle_test).
}

TEST(SupportAnalyzerTest, SteepContactsCannotHangAnObjectByFriction) {
  // A box on a block, its top edges touching two static slabs that lean in by 6°. With μ
  // on those edges the slabs could hold the box up by a squeeze, so the direct relation
  // (and the cascade without the steep rule) says the block does not support it. Nothing
  // presses the box against the slabs, and Bullet drops it (removal_oracle_test).
  const Scene scene = ReadScene(kData / "box_hung_between_leaning_slabs.json");
  const int block = Index(scene, "block"), box = Index(scene, "box");
  const SupportAnalyzer analyzer = Analyse(scene, Defaults(scene));
  EXPECT_EQ(analyzer.DirectSupport(), (std::vector<std::pair<int, int>>{}));
  EXPECT_EQ(analyzer.WouldMove(block), std::vector<int>{box});
  SupportOptions no_steep_rule = Defaults(scene);
  no_steep_rule.steep_normal_only = 0.0;
  EXPECT_EQ(Analyse(scene, no_steep_rule).WouldMove(block), std::vector<int>{});
}

TEST(SupportAnalyzerTest, CascadesDoNotDependOnTheOrderOfTheObjects) {
  for (const char* file :
       {"stack_of_three.json", "two_planks_leaning.json", "plank_on_tall_box.json", "board_on_braced_light_box.json",
        "board_on_mat_with_stopper.json", "box_hung_between_leaning_slabs.json", "plank_with_stack_on_short_end.json",
        "plank_levered_by_heavy_stack.json", "box_wedged_between_near_vertical_walls.json"}) {
    Scene scene = ReadScene(kData / file);
    SupportOptions pressed = Defaults(scene);
    pressed.unpressed_rest = false;
    const Moves forward = Cascades(scene, Defaults(scene)), forward_pressed = Cascades(scene, pressed);
    std::reverse(scene.objects.begin(), scene.objects.end());
    EXPECT_EQ(Cascades(scene, Defaults(scene)), forward) << file;
    EXPECT_EQ(Cascades(scene, pressed), forward_pressed) << file << ", pressed";
  }
}

TEST(SupportAnalyzerTest, NeitherUnpressedRestNorBoundedPushesLetAStackClampAPlank) {
  // A 10 kg plank lies on a pedestal with its centroid 0.3 m past the pedestal's edge, held
  // by a prop under its long end; three 1 kg boxes stacked on its short end, 0.6 m the other
  // side of the edge, weigh 1.8 N·m against the plank's 3. Without the prop it tips, stack
  // and all (Bullet agrees: removal_oracle_test). The plank's neighbourhood is the plank and
  // the lowest box: the middle box is outside it and pushes without bound, as if held, so
  // without the unpressed rule it can clamp the plank. The rule (default) asks the plank to
  // rest without the stack, as it could before; bounding the middle box's pushes by the
  // weight it carries (its own and the top box's) is the other way out.
  const Scene scene = ReadScene(kData / "plank_with_stack_on_short_end.json");
  const std::vector<std::string> all = {"low", "middle", "plank", "top"};
  SupportOptions pressed = Defaults(scene);
  pressed.unpressed_rest = false;
  EXPECT_EQ(Cascades(scene, pressed)["prop"], std::vector<std::string>{}) << "the clamp";
  SupportOptions bounded = pressed;
  bounded.bound_outside_pushes = true;
  for (const auto& options : {Defaults(scene), bounded}) {
    const Moves moves = Cascades(scene, options);
    EXPECT_EQ(moves.at("prop"), all);
    EXPECT_EQ(moves.at("low"), (std::vector<std::string>{"middle", "top"})) << "and nothing else changes";
    EXPECT_EQ(moves.at("top"), std::vector<std::string>{});
  }
  // Objects that rest on what is below them are untouched by the unpressed rule.
  const Scene stack = ReadScene(kData / "stack_of_three.json");
  SupportOptions stack_pressed = Defaults(stack);
  stack_pressed.unpressed_rest = false;
  EXPECT_EQ(Cascades(stack, Defaults(stack)), Cascades(stack, stack_pressed));
}

TEST(SupportAnalyzerTest, LevelSteepPushesLetNoWedgeHangOnNearVerticalWalls) {
  // A 20 kg box stands on a low support between two 1 kg walls whose inner faces lean 3°
  // out of vertical (|n_z| = 0.05), touching them along its bottom edges; outside each wall
  // stand two 1 kg boxes in a row. Without the support, the steep rule leaves those edges
  // normal force only, and their push has an upward part of 0.05: with the walls held, or
  // in a joint equilibrium with the boxes beyond them held (outside the neighbourhood), the
  // walls can press 10 times the box's weight and hang it. Levelled (default), the walls
  // carry none of it: the box falls, as in Bullet (removal_oracle_test), where the light
  // walls and boxes give way.
  const Scene scene = ReadScene(kData / "box_wedged_between_near_vertical_walls.json");
  SupportOptions sloped = Defaults(scene);
  sloped.level_steep_pushes = false;
  EXPECT_EQ(Cascades(scene, sloped).at("support"), std::vector<std::string>{}) << "the wedge hangs";
  const Moves moves = Cascades(scene, Defaults(scene));
  EXPECT_EQ(moves.at("support"), std::vector<std::string>{"wedge"});
  for (const char* id : {"wedge", "left", "right", "left_out", "right_out", "left_far", "right_far"}) {
    EXPECT_EQ(moves.at(id), std::vector<std::string>{}) << id;
  }
  // The thesis' statics (full friction on every contact, neighbours held) hangs it too.
  EXPECT_EQ(Cascades(scene, Thesis(scene)).at("support"), std::vector<std::string>{});
}

TEST(SupportAnalyzerTest, SinglePointOfActionCannotHoldAnOffsetBox) {
  // The top box (0.4 m) of the stack shifted by 0.1 m on the middle one (0.5 m): its weight
  // acts at x = 0.1, inside the contact rectangle x ∈ [−0.1, 0.25] but not over its centre
  // (0.075), where the thesis puts the one force.
  Scene scene = ReadScene(kData / "stack_of_three.json");
  const int top = Index(scene, "top");
  scene.objects[top].pose.p_WB.x() += 0.1;
  const std::vector<bool> none(scene.objects.size(), false);
  EXPECT_TRUE(Analyse(scene, Defaults(scene)).CheckObject(top, none).at_rest);
  SupportOptions thesis = Defaults(scene);
  thesis.single_point_of_action = true;
  EXPECT_FALSE(Analyse(scene, thesis).CheckObject(top, none).at_rest);
}

TEST(SupportAnalyzerTest, WallFrictionHoldsABoxGrippedBetweenTwoWalls) {
  // A box touching two fixed vertical walls, nothing under it. docs/design.md's statics gives
  // vertical planes normal force only, so without wall friction it cannot rest there: it is
  // unexplained. With friction on the walls' planes (wall_friction), their squeeze holds it.
  const Scene scene = ReadScene(kData / "box_gripped_between_walls.json");
  SupportOptions strict = Defaults(scene);
  strict.wall_friction = false;
  EXPECT_EQ(Analyse(scene, strict).Unexplained(), std::vector<int>{Index(scene, "box")});
  SupportOptions walls = Defaults(scene);
  walls.wall_friction = true;
  EXPECT_TRUE(Analyse(scene, walls).Unexplained().empty());
  // Only a static object's side: between two movable boards (held) the box still falls.
  Scene boards = scene;
  for (auto& o : boards.objects) o.is_static = false;
  const std::vector<bool> none(boards.objects.size(), false);
  EXPECT_FALSE(Analyse(boards, walls).CheckObject(Index(boards, "box"), none).at_rest);
}

TEST(SupportAnalyzerTest, ABoxLeaningOnTheSidesOfMovableBoardsRestsByFrictionThereAndFallsWithEither) {
  // A box gripped between two boards that stand on the floor, nothing under it. The design's
  // statics gives the boards' vertical sides normal force only, so alone it cannot rest
  // (CheckObject). As the last explanation of a rest that was observed, friction on those
  // sides holds it: it is not unexplained, it is safe to take, and taking either board
  // takes its grip.
  const Scene scene = ReadScene(kData / "box_gripped_between_boards.json");
  const SupportAnalyzer analyzer = Analyse(scene, Defaults(scene));
  const int box = Index(scene, "box"), left = Index(scene, "left"), right = Index(scene, "right");
  const std::vector<bool> none(scene.objects.size(), false);
  EXPECT_FALSE(analyzer.CheckObject(box, none).at_rest);
  EXPECT_TRUE(analyzer.Unexplained().empty());
  EXPECT_EQ(analyzer.WouldMove(left), std::vector<int>{box});
  EXPECT_EQ(analyzer.WouldMove(right), std::vector<int>{box});
  EXPECT_TRUE(analyzer.WouldMove(box).empty());
}

}  // namespace
}  // namespace pilesafe
