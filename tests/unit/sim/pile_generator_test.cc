// Generated piles: determinism, containment, rest, contacts and penetrations (small piles,
// to keep the suite fast; `pilesafe eval` covers the sizes of the thesis).
#include "core/sim/pile_generator.h"

#include <gtest/gtest.h>

#include "core/collision/overlapping_pairs.h"
#include "core/common/input_error.h"
#include "core/contact/contact.h"
#include "core/io/scene_io.h"
#include "core/physics/physics_world.h"
#include "core/scene/container.h"
#include "core/sim/removal_oracle.h"

namespace pilesafe {
namespace {

PileOptions Options(const std::string& kind, int objects, std::uint64_t seed) {
  PileOptions options;
  options.kind = kind;
  options.objects = objects;
  options.seed = seed;
  return options;
}

TEST(PileGeneratorTest, SameSeedSameFileOtherSeedOtherPile) {
  const SceneFile a = GeneratePile(Options("mix", 8, 5));
  const SceneFile b = GeneratePile(Options("mix", 8, 5));
  EXPECT_EQ(SceneToJson(a), SceneToJson(b)) << "byte for byte";
  EXPECT_NE(SceneToJson(a), SceneToJson(GeneratePile(Options("mix", 8, 6))));
}

TEST(PileGeneratorTest, PilesRestInsideTheContainerTouchingAndBarelyPenetrating) {
  for (const char* kind : {"box", "cylinder", "barrel", "mix"}) {
    for (std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE(::testing::Message() << kind << " seed " << seed);
      const SceneFile file = GeneratePile(Options(kind, 10, seed));
      ASSERT_TRUE(file.generator.has_value());
      EXPECT_GE(file.generator->tries, 1);
      const Scene& scene = file.scene;
      int movable = 0;
      std::vector<bool> is_static;
      for (const auto& o : scene.objects) {
        is_static.push_back(o.is_static);
        if (o.is_static) continue;
        ++movable;
        EXPECT_TRUE(Container::Contains(o.pose.p_WB)) << o.id;
        EXPECT_TRUE(o.mass && *o.mass > 0) << o.id;
        EXPECT_TRUE(o.friction && *o.friction <= scene.friction_max) << o.id;
        if (std::string(kind) != "mix") {
          EXPECT_EQ(ShapeKindName(o.shape), kind);
        }
      }
      EXPECT_EQ(movable, 10);
      const Bodies bodies(BuildPolyhedra(scene.objects, "pile"), is_static);
      // Penetrations below ε/2 (exact SAT), recorded in the file.
      double worst = 0.0;
      for (const auto& pair : FindOverlappingPairs(bodies, 0.0)) worst = std::max(worst, pair.penetration.depth);
      EXPECT_LT(worst, scene.contact_tolerance / 2);
      EXPECT_DOUBLE_EQ(worst, file.generator->max_penetration);
      // Every object rests on something: in contact within ε.
      std::vector<int> contacts(scene.objects.size(), 0);
      for (const auto& c : FindContacts(bodies, scene.contact_tolerance)) {
        ++contacts[c.a];
        ++contacts[c.b];
      }
      for (size_t i = 0; i < scene.objects.size(); ++i) {
        if (!is_static[i]) {
          EXPECT_GT(contacts[i], 0) << scene.objects[i].id << " touches nothing";
        }
      }
    }
  }
}

// At rest means at every moment: an object that rocks past the oracle's thresholds and back
// must not pass the rest check because it is back when the check ends. The mixed pile of 20
// of seed 5011 held such an object before the check looked every 10 ms.
TEST(PileGeneratorTest, NothingMovesAtAnyMomentOfTheRestCheck) {
  const SceneFile file = GeneratePile(Options("mix", 20, 5011));
  const OracleOptions oracle;
  PhysicsWorld world(file.scene.objects, oracle.physics);
  for (int look = 1; look <= 200; ++look) {
    world.Step(0.01);
    const std::vector<int> moved = MovedObjects(file.scene.objects, world, -1, oracle);
    ASSERT_TRUE(moved.empty()) << file.scene.objects[moved.front()].id << " has moved after " << look * 10 << " ms";
  }
}

TEST(PileGeneratorTest, BadOptionsAreRejected) {
  EXPECT_THROW(GeneratePile(Options("tyre", 10, 1)), InputError);
  EXPECT_THROW(GeneratePile(Options("box", 0, 1)), InputError);
  EXPECT_THROW(GeneratePile(Options("box", 101, 1)), InputError);
}

}  // namespace
}  // namespace pilesafe
