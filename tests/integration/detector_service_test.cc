// The detector service over real Fast DDS (loopback profile, a domain per test): a sensor's
// cloud and mounting go in, a detection comes out with the next scan id and the cloud's stamp;
// bad clouds are refused and the service goes on.
#include "services/detector/detector_service.h"

#include <numbers>

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "core/scene/container.h"
#include "core/sim/range_sensor.h"
#include "services/common/point_cloud.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;
using namespace std::chrono_literals;

// A carton on the container's floor, turned 25°, and a Kinect at the opening looking at it.
struct CartonScene {
  Scene scene;
  SceneObject carton;
  Pose X_WS;
  CartonScene() {
    scene.objects = Container::Walls();
    carton.id = "carton";
    carton.shape = Box{{0.59, 0.57, 0.55}};
    carton.pose.p_WB = Eigen::Vector3d(-1.2, 0.2, 0.275);
    carton.pose.q_WB = RollPitchYaw(0, 0, 25 * std::numbers::pi / 180);
    carton.surface = "carton";
    scene.objects.push_back(carton);
    X_WS.p_WB = Eigen::Vector3d(0.3, 0.0, 1.6);
    X_WS.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ())) *
                Eigen::Quaterniond(Eigen::AngleAxisd(35 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()));
  }
  sensor_msgs::msg::PointCloud2 Cloud(Clock::time_point stamp, std::uint64_t seed = 1) const {
    const RangeSensor kinect = SensorByName("kinect");
    const RangeScan scan = SimulateScan(scene, kinect, X_WS, seed);
    return services::ToPointCloud2(scan.points_S, scan.intensity, kinect.width, kinect.height, "kinect", stamp);
  }
};

// A detector service and a stand-in for the Kinect's driver on one domain.
class DetectorHarness {
 public:
  explicit DetectorHarness(int domain)
      : config_(test::LoopbackConfig(domain)),
        node_(config_.dds, "test-detector"),
        service_(node_, config_, spdlog::default_logger()),
        sensor_node_(config_.dds, "test-kinect"),
        mounting_(sensor_node_.CreateWriter<geometry_msgs::msg::PoseStampedPubSubType>(
            services::topics::Mounting("kinect"), services::profiles::kLatched)),
        points_(sensor_node_.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                                   services::profiles::kSensorData)),
        detections_(sensor_node_, services::topics::kDetected, services::profiles::kObjects) {
    EXPECT_TRUE(test::WaitMatched([&] { return mounting_.matched(); }));
    EXPECT_TRUE(test::WaitMatched([&] { return points_.matched(); }));
    EXPECT_TRUE(test::WaitMatched([&] { return detections_.matched(); }));
  }
  void PublishMounting(const Pose& X_WS) {
    ASSERT_TRUE(mounting_.Publish(services::ToPoseStamped(X_WS, "world", Clock::now())));
  }
  void PublishCloud(const sensor_msgs::msg::PointCloud2& cloud) { ASSERT_TRUE(points_.Publish(cloud)); }
  std::optional<msg::DetectedObjects> DetectionFor(std::uint64_t scan_id, std::chrono::milliseconds timeout = 10s) {
    return detections_.WaitFor([&](const msg::DetectedObjects& d) { return d.scan_id() == scan_id; }, timeout);
  }
  std::size_t detections() const { return detections_.messages().size(); }

 private:
  services::ServiceConfig config_;
  services::DdsNode node_;
  services::DetectorService service_;
  services::DdsNode sensor_node_;
  services::Writer<geometry_msgs::msg::PoseStampedPubSubType> mounting_;
  services::Writer<sensor_msgs::msg::PointCloud2PubSubType> points_;
  test::Inbox<msg::DetectedObjectsPubSubType> detections_;
};

TEST(DetectorServiceTest, ACloudBecomesADetectionWithTheNextScanIdAndTheCloudsStamp) {
  const CartonScene world;
  DetectorHarness harness(33);
  harness.PublishMounting(world.X_WS);
  std::this_thread::sleep_for(200ms);  // the latched mounting arrives before the first cloud
  const auto stamp = Clock::now() - 50ms;
  harness.PublishCloud(world.Cloud(stamp));
  const auto detection = harness.DetectionFor(1);
  ASSERT_TRUE(detection);
  EXPECT_FALSE(detection->complete()) << "only what is seen is detected";
  EXPECT_EQ(services::FromTime(detection->header().stamp()), services::FromTime(services::ToTime(stamp)));
  const Scene scene = services::SceneFromDetected(*detection);
  std::vector<SceneObject> movable;
  int statics = 0;
  for (const auto& object : scene.objects) {
    if (object.is_static) {
      ++statics;
    } else {
      movable.push_back(object);
    }
  }
  EXPECT_EQ(statics, static_cast<int>(Container::Walls().size())) << "the container goes with the detection";
  ASSERT_EQ(movable.size(), 1u);
  const auto error = DetectionError(world.carton, movable[0].shape, movable[0].pose);
  ASSERT_TRUE(error);
  EXPECT_LT(error->translation, 0.02);
  EXPECT_LT(error->rotation, 5 * std::numbers::pi / 180);
  EXPECT_GT(movable[0].pose_covariance[0], 0.0) << "a detection carries its uncertainty";

  harness.PublishCloud(world.Cloud(Clock::now(), 2));
  ASSERT_TRUE(harness.DetectionFor(2)) << "the next cloud is the next scan";
}

TEST(DetectorServiceTest, BadCloudsAndCloudsBeforeAnyMountingAreRefusedAndTheServiceGoesOn) {
  const CartonScene world;
  DetectorHarness harness(34);
  // No mounting yet: the cloud cannot be placed in the world.
  harness.PublishCloud(world.Cloud(Clock::now()));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(harness.detections(), 0u);

  harness.PublishMounting(world.X_WS);
  std::this_thread::sleep_for(200ms);
  // Sizes that do not match the data, then a cloud without its z field.
  auto lying = world.Cloud(Clock::now());
  lying.width(lying.width() * 2);
  harness.PublishCloud(lying);
  std::this_thread::sleep_for(300ms);
  auto no_z = world.Cloud(Clock::now());
  no_z.fields().erase(no_z.fields().begin() + 2);
  harness.PublishCloud(no_z);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(harness.detections(), 0u) << "no detection from a cloud that cannot be read";

  harness.PublishCloud(world.Cloud(Clock::now()));
  const auto detection = harness.DetectionFor(1);
  ASSERT_TRUE(detection) << "the service goes on, and refused clouds take no scan id";
  EXPECT_EQ(harness.detections(), 1u);
}

}  // namespace
}  // namespace pilesafe
