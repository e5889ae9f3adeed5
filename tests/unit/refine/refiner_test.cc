#include "core/refine/refiner.h"

#include <random>

#include <gtest/gtest.h>

#include "core/collision/overlapping_pairs.h"
#include "core/sim/pile_generator.h"
#include "tests/common/test_helpers.h"

namespace pilesafe {
namespace {

using test::VectorsNear;
using Algorithm = RefineOptions::Algorithm;
using Actions = RefineOptions::Actions;

constexpr double kTol = 1e-9;  // after exact MTV steps

struct Body {
  Shape shape;
  Eigen::Vector3d p;
  bool is_static = false;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

struct Case {
  Bodies bodies;
  explicit Case(const std::vector<Body>& list) {
    for (const auto& b : list) bodies.Add(ConvexPolyhedron::FromShape(b.shape, Pose{b.p, b.q}), b.is_static);
  }
  RefineResult Run(RefineOptions options, int max_nodes = 5000) const {
    options.max_nodes = max_nodes;
    return Refine(bodies, options);
  }
  // The refined configuration penetrates nowhere by more than 1 µm.
  bool Clean(const RefineResult& r) const {
    Bodies moved = bodies;
    for (int i = 0; i < moved.size(); ++i) moved.Translate(i, r.translations_W[i]);
    return FindOverlappingPairs(moved, 1e-6).empty();
  }
};

const Body kFloor{Box{{4, 4, 0.2}}, {0, 0, -0.1}, true};

// Both searches, each with pilesafe's actions (the deepest pair's and escapes; A* weighted
// by 10), with the deepest pair's alone, and with the thesis' (every pair's; A* unweighted).
RefineOptions Search(Algorithm algorithm, Actions actions) {
  RefineOptions options;
  options.algorithm = algorithm;
  options.actions = actions;
  options.heuristic_weight = actions == Actions::kEveryPair ? 1.0 : 10.0;
  return options;
}

std::string Name(const RefineOptions& options) {
  std::string name = options.algorithm == Algorithm::kAStar ? "AStar" : "DepthLimited";
  switch (options.actions) {
    case Actions::kEveryPair: return name + "EveryPairAsTheThesis";
    case Actions::kDeepestPair: return name + "DeepestPair";
    case Actions::kDeepestPairAndEscapes: return name + "DeepestPairAndEscapes";
  }
  return name;
}

class RefinerTest : public ::testing::TestWithParam<RefineOptions> {};

TEST_P(RefinerTest, CollisionFreeInputIsAGoalAtOnce) {
  const Case c({kFloor, {Box{{0.4, 0.4, 0.4}}, {0, 0, 0.2}}, {Box{{0.4, 0.4, 0.4}}, {0, 0, 0.6}}});
  const auto r = c.Run(GetParam());
  EXPECT_TRUE(r.success) << RefineLimitText(r.stopped_by);
  EXPECT_EQ(r.nodes, 0);
  EXPECT_EQ(r.depth, 0);
  EXPECT_EQ(r.initial_total_dop, 0.0);
  for (const auto& t : r.translations_W) EXPECT_EQ(t, Eigen::Vector3d::Zero());
}

TEST_P(RefinerTest, BoxSunkIntoTheFloorIsPushedUpExactlyToIt) {
  const Case c({kFloor, {Box{{0.4, 0.4, 0.4}}, {0, 0, 0.17}}});
  const auto r = c.Run(GetParam());
  ASSERT_TRUE(r.success) << RefineLimitText(r.stopped_by);
  EXPECT_TRUE(VectorsNear(r.translations_W[1], Eigen::Vector3d(0, 0, 0.03), kTol));
  EXPECT_EQ(r.translations_W[0], Eigen::Vector3d::Zero()) << "the floor never moves";
  EXPECT_NEAR(r.initial_total_dop, 0.03, kTol);
  EXPECT_EQ(r.final_total_dop, 0.0);
  EXPECT_TRUE(c.Clean(r));
}

TEST_P(RefinerTest, ThesisFigure4_2PushesBAndThenC) {
  // A touches a fixed wall; B overlaps A by 5 cm; C touches B. Moving A would push it
  // into the wall, so B must move, and then C.
  const Shape slab = Box{{0.5, 1.0, 1.0}};
  const Case c(
      {{Box{{0.1, 1.0, 1.0}}, {-0.05, 0, 0}, true}, {slab, {0.25, 0, 0}}, {slab, {0.70, 0, 0}}, {slab, {1.20, 0, 0}}});
  const auto r = c.Run(GetParam());
  ASSERT_TRUE(r.success) << RefineLimitText(r.stopped_by);
  EXPECT_TRUE(VectorsNear(r.translations_W[1], Eigen::Vector3d::Zero(), kTol)) << "A stays";
  EXPECT_TRUE(VectorsNear(r.translations_W[2], Eigen::Vector3d(0.05, 0, 0), kTol)) << "B moves out of A";
  EXPECT_TRUE(VectorsNear(r.translations_W[3], Eigen::Vector3d(0.05, 0, 0), kTol)) << "then C out of B";
  EXPECT_TRUE(c.Clean(r));
}

TEST_P(RefinerTest, TwoBoxesOverlappingInACorner) {
  const Case c({kFloor,
                {Box{{0.1, 2, 1}}, {-0.55, 0, 0.5}, true},
                {Box{{2, 0.1, 1}}, {0, -0.55, 0.5}, true},
                {Box{{0.4, 0.4, 0.4}}, {-0.29, -0.29, 0.19}},
                {Box{{0.4, 0.4, 0.4}}, {0.05, -0.25, 0.2}}});
  const auto r = c.Run(GetParam());
  ASSERT_TRUE(r.success) << RefineLimitText(r.stopped_by);
  EXPECT_TRUE(c.Clean(r));
  for (int i : {0, 1, 2}) EXPECT_EQ(r.translations_W[i], Eigen::Vector3d::Zero());
}

TEST_P(RefinerTest, ABoxSqueezedBetweenWallsNarrowerThanItHasNoSolution) {
  const Case c({{Box{{0.1, 1, 1}}, {-0.25, 0, 0}, true},
                {Box{{0.1, 1, 1}}, {0.25, 0, 0}, true},
                {Box{{0.5, 0.5, 0.5}}, {0, 0, 0}}});
  const auto r = c.Run(GetParam(), 200);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.stopped_by, RefineLimit::kNone);
  EXPECT_GT(r.final_total_dop, 0.0) << "the best state found still penetrates";
  EXPECT_LE(r.final_total_dop, r.initial_total_dop + kTol);
}

// A cube sunk 2 cm into a V-groove of two static slabs inclined at 60°. Each slab's MTV
// pushes the cube half as deep into the other, so the pair moves zig-zag up the groove;
// the escape lifts it out to where it rests on both.
struct Groove {
  static constexpr double kSunk = 0.02;
  Case scene;
  Groove() : scene(Bodies()) {}
  static std::vector<Body> Bodies() {
    const double s = std::sin(M_PI / 3), c = std::cos(M_PI / 3);
    const Shape slab = Box{{1.0, 1.0, 0.1}};
    // Each slab's top face is the plane through the groove's axis (the y axis) with
    // normal (±sin 60°, 0, cos 60°); the slab runs 1 m up from the axis.
    const Eigen::Vector3d n_left(s, 0, c), up_left(-c, 0, s), n_right(-s, 0, c), up_right(c, 0, s);
    const Eigen::Quaterniond q_left(Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()));
    const Eigen::Quaterniond q_right(Eigen::AngleAxisd(-M_PI / 3, Eigen::Vector3d::UnitY()));
    // Resting, the cube's lower edges lie on both faces: its bottom at 0.2 · tan 60°.
    const double resting_z = 0.2 * s / c + 0.2;
    return {{slab, 0.5 * up_left - 0.05 * n_left, true, q_left},
            {slab, 0.5 * up_right - 0.05 * n_right, true, q_right},
            {Box{{0.4, 0.4, 0.4}}, {0, 0, resting_z - kSunk}}};
  }
};

// A block of 4 × 4 × 4 cubes, each overlapping its neighbours by 5 cm: far too much work for
// a small budget.
Case CrowdedBlock() {
  std::vector<Body> bodies = {kFloor};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) bodies.push_back({Box{{0.5, 0.5, 0.5}}, {0.45 * i, 0.45 * j, 0.25 + 0.45 * k}});
  return Case(bodies);
}

TEST_P(RefinerTest, ASpentTimeBudgetEndsTheSearchWithTheBestStateSoFar) {
  RefineOptions options = GetParam();
  options.max_seconds = 1e-9;
  const RefineResult r = CrowdedBlock().Run(options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.stopped_by, RefineLimit::kTime);
  EXPECT_LE(r.nodes, 1);
  EXPECT_EQ(r.translations_W.size(), 65u);
}

TEST(RefinerBudgetTest, TheMemoryBudgetEndsTheAStarSearch) {
  RefineOptions options;
  options.max_state_bytes = 1 << 20;
  const RefineResult r = CrowdedBlock().Run(options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.stopped_by, RefineLimit::kMemory);
  EXPECT_LT(r.final_total_dop, r.initial_total_dop) << "the best state found is the result";
  options.max_state_bytes = 0;  // unbounded: the node limit is what stops it
  EXPECT_EQ(CrowdedBlock().Run(options, 50).stopped_by, RefineLimit::kNodes);
}

TEST(RefinerEscapeTest, TheEscapeLiftsACubeWedgedInAGrooveToWhereItRests) {
  const Groove groove;
  const auto zigzag = groove.scene.Run(Search(Algorithm::kAStar, Actions::kDeepestPair));
  ASSERT_TRUE(zigzag.success) << RefineLimitText(zigzag.stopped_by);
  EXPECT_GT(zigzag.depth, 10) << "each pair move leaves the other slab half as deep";
  EXPECT_FALSE(VectorsNear(zigzag.translations_W[2], Eigen::Vector3d(0, 0, Groove::kSunk), 1e-7))
      << "the zig-zag stops within the goal tolerance, not at rest on both slabs";
  for (Algorithm algorithm : {Algorithm::kAStar, Algorithm::kDepthLimited}) {
    const auto r = groove.scene.Run(Search(algorithm, Actions::kDeepestPairAndEscapes));
    ASSERT_TRUE(r.success) << RefineLimitText(r.stopped_by);
    EXPECT_LT(r.depth, zigzag.depth);
    EXPECT_TRUE(VectorsNear(r.translations_W[2], Eigen::Vector3d(0, 0, Groove::kSunk), kTol))
        << "the escape touches both slabs";
    EXPECT_TRUE(groove.scene.Clean(r));
  }
}

// pilesafe's default search (A*, deepest pair, w = 10) on generated piles with 2 cm of
// position noise: clean output, static objects unmoved.
TEST(RefinerDefaultTest, NoisyGeneratedPilesComeOutClean) {
  for (std::uint64_t seed : {1u, 2u}) {
    PileOptions pile;
    pile.objects = 8;
    pile.seed = seed;
    const Scene scene = GeneratePile(pile).scene;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.02);
    Bodies bodies;
    for (const auto& o : scene.objects) {
      Pose pose = o.pose;
      if (!o.is_static) pose.p_WB += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      bodies.Add(ConvexPolyhedron::FromShape(o.shape, pose), o.is_static);
    }
    const auto r = Refine(bodies, RefineOptions{});
    ASSERT_TRUE(r.success) << "seed " << seed << ": " << RefineLimitText(r.stopped_by);
    for (int i = 0; i < bodies.size(); ++i) {
      if (bodies.is_static()[i]) {
        EXPECT_EQ(r.translations_W[i], Eigen::Vector3d::Zero());
      }
      bodies.Translate(i, r.translations_W[i]);
    }
    EXPECT_TRUE(FindOverlappingPairs(bodies, 1e-6).empty()) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(BothSearches, RefinerTest,
                         ::testing::Values(Search(Algorithm::kDepthLimited, Actions::kDeepestPairAndEscapes),
                                           Search(Algorithm::kAStar, Actions::kDeepestPairAndEscapes),
                                           Search(Algorithm::kDepthLimited, Actions::kDeepestPair),
                                           Search(Algorithm::kAStar, Actions::kDeepestPair),
                                           Search(Algorithm::kDepthLimited, Actions::kEveryPair),
                                           Search(Algorithm::kAStar, Actions::kEveryPair)),
                         [](const auto& info) { return Name(info.param); });

}  // namespace
}  // namespace pilesafe
