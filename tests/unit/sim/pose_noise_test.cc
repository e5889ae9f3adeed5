#include "core/sim/pose_noise.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

Scene ManyBoxes(int n) {
  Scene scene;
  for (int i = 0; i < n; ++i) {
    SceneObject o;
    o.id = "B";
    o.id += std::to_string(i);  // (not "B" + ...: a false -Wrestrict in g++ 12)
    o.shape = Box{{0.4, 0.4, 0.4}};
    o.pose.p_WB = Eigen::Vector3d(i, 0, 0.2);
    scene.objects.push_back(o);
  }
  scene.objects[0].is_static = true;
  return scene;
}

TEST(PoseNoiseTest, StatisticsMatchSigmaAndTruthKeepsThePoses) {
  SceneFile file{.scene = ManyBoxes(4001), .generator = GeneratorInfo{.seed = 3}};
  const Scene original = file.scene;
  ApplyPoseNoise(&file, 0.05, 5.0, 42);
  ASSERT_EQ(file.truth, original.objects);
  EXPECT_EQ(file.generator->noise_t, 0.05);
  EXPECT_EQ(file.generator->noise_r_deg, 5.0);
  const Scene& scene = file.scene;
  EXPECT_EQ(scene.objects[0].pose, original.objects[0].pose) << "static objects keep their pose";
  double sum_t = 0, sum_t2 = 0, sum_r2 = 0;
  const int n = 4000;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d d = scene.objects[i].pose.p_WB - original.objects[i].pose.p_WB;
    sum_t += d.sum();
    sum_t2 += d.squaredNorm();
    // Small angles: the rotation angle² ≈ roll² + pitch² + yaw².
    const double a = original.objects[i].pose.q_WB.angularDistance(scene.objects[i].pose.q_WB);
    sum_r2 += a * a;
  }
  EXPECT_NEAR(sum_t / (3 * n), 0.0, 0.003) << "unbiased";
  EXPECT_NEAR(std::sqrt(sum_t2 / (3 * n)), 0.05, 0.0025) << "σ_t within 5 %";
  EXPECT_NEAR(std::sqrt(sum_r2 / (3 * n)) * 180 / std::numbers::pi, 5.0, 0.25) << "σ_r within 5 %";
}

TEST(PoseNoiseTest, SameSeedSameNoiseAndBadSigmaIsRejected) {
  Scene a = ManyBoxes(10), b = ManyBoxes(10);
  ApplyPoseNoise(&a, 0.05, 5.0, 7);
  ApplyPoseNoise(&b, 0.05, 5.0, 7);
  EXPECT_EQ(a, b);
  EXPECT_THROW(ApplyPoseNoise(&a, -0.01, 5.0, 7), InputError);
  EXPECT_THROW(ApplyPoseNoise(&a, 0.01, NAN, 7), InputError);
}

TEST(PoseNoiseTest, NoiseOnNoiseKeepsTheFirstTruth) {
  SceneFile file{.scene = ManyBoxes(10)};
  const std::vector<SceneObject> truth = file.scene.objects;
  ApplyPoseNoise(&file, 0.05, 5.0, 7);
  ApplyPoseNoise(&file, 0.05, 5.0, 8);
  EXPECT_EQ(file.truth, truth);
  EXPECT_NE(file.scene.objects, truth);
}

}  // namespace
}  // namespace pilesafe
