// A simulated driver looking at the live simulated cell: it waits for the cell's true scene
// (rt/pilesafe/cell/truth, latched), ray-casts it, and follows it when it changes.
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "drivers/common/sensor_driver.h"
#include "drivers/common/sim_source.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "services/common/convert.h"
#include "services/common/point_cloud.h"
#include "services/common/process.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe::drivers {
namespace {

using namespace std::chrono_literals;

TEST(SimDriverTest, FollowsTheLiveCellsTrueScene) {
  constexpr int kDomain = 76;
  DriverConfig config;
  config.dds = test::LoopbackConfig(kDomain).dds;
  config.frame_id = "sr4000";
  config.cell = true;
  config.rate_hz = 10.0;
  config.health_period_s = 0.2;
  config.X_WS = {Eigen::Vector3d(3.0, 0.0, 0.6), RollPitchYaw(0.0, 0.0, 3.14159265358979)};  // looking at the stack
  const DeviceOpener none = [](const DriverConfig&, const RangeSensor&) -> std::unique_ptr<FrameSource> {
    throw DeviceError("no device in this test");
  };

  services::DdsNode cell(config.dds, "test-cell");
  auto truth = cell.CreateWriter<pilesafe_msgs::msg::DetectedObjectsPubSubType>(services::topics::kCellTruth,
                                                                                services::profiles::kLatched);
  test::Inbox<sensor_msgs::msg::PointCloud2PubSubType> clouds(cell, services::topics::Points("sr4000"),
                                                              services::profiles::kSensorData);
  services::DdsNode node(config.dds, "test-driver");
  SensorDriver driver(node, config, SensorByName("sr4000"), none, services::MakeLogger("sim", "warn"), OpenSimSource);
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(driver.frames(), 0u) << "nothing to look at before the cell says what it holds";

  // Points above the floor, in the world frame.
  const auto above_floor = [&](const sensor_msgs::msg::PointCloud2& cloud) {
    int n = 0;
    for (const auto& p : services::FromPointCloud2(cloud)) {
      if (std::isfinite(p.x()) && (config.X_WS.ToIsometry() * p.head<3>().cast<double>()).z() > 0.05) ++n;
    }
    return n;
  };
  Scene scene = test::ReadTestScene("stack_of_three.json");
  truth.Publish(services::ToDetectedMsg(scene, 1, services::Clock::now()));
  const auto with_stack = clouds.WaitFor([&](const auto& c) { return above_floor(c) > 500; }, 10s);
  ASSERT_TRUE(with_stack) << "the stack is in view";

  // The arm took the stack away: only the floor is left.
  std::erase_if(scene.objects, [](const SceneObject& o) { return !o.is_static; });
  ASSERT_EQ(scene.objects.size(), 1u);
  truth.Publish(services::ToDetectedMsg(scene, 2, services::Clock::now()));
  const auto without = clouds.WaitFor([&](const auto& c) { return above_floor(c) == 0 && c.width() == 176u; }, 10s);
  EXPECT_TRUE(without) << "the driver follows the cell";

  // A hostile truth (an unknown shape kind, a zero edge) is refused; the driver goes on with
  // the last good scene and follows the next good one.
  auto bad_kind = services::ToDetectedMsg(test::ReadTestScene("stack_of_three.json"), 3, services::Clock::now());
  bad_kind.objects()[1].shape().kind(42);
  truth.Publish(bad_kind);
  auto zero_edge = services::ToDetectedMsg(test::ReadTestScene("stack_of_three.json"), 4, services::Clock::now());
  zero_edge.objects()[2].shape().size().y(0.0);
  truth.Publish(zero_edge);
  std::this_thread::sleep_for(300ms);
  clouds.Clear();
  const auto still_floor = clouds.WaitFor([&](const auto& c) { return above_floor(c) == 0; }, 10s);
  EXPECT_TRUE(still_floor) << "the driver still ray-casts the last good scene";
  truth.Publish(services::ToDetectedMsg(test::ReadTestScene("stack_of_three.json"), 5, services::Clock::now()));
  EXPECT_TRUE(clouds.WaitFor([&](const auto& c) { return above_floor(c) > 500; }, 10s)) << "and the next good one";
}

}  // namespace
}  // namespace pilesafe::drivers
