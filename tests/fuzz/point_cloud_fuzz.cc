// rt/pilesafe/sensors/<sensor>/points as the detector receives it: CDR bytes through
// deserialization, the PointCloud2 reader and the detection (sensor at the origin of W, the
// default catalogue and container walls).
#include "core/common/input_error.h"
#include "core/detect/detector.h"
#include "core/detect/sensor_noise.h"
#include "core/scene/container.h"
#include "core/sensor/sensor_model.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/point_cloud.h"
#include "tests/fuzz/fuzz_cdr.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pilesafe;
  sensor_msgs::msg::PointCloud2 cloud;
  if (!fuzz::Deserialize<sensor_msgs::msg::PointCloud2PubSubType>({data, size}, &cloud)) return 0;
  static const DetectorSettings settings = [] {
    DetectorSettings s;
    UseSensorNoise(SensorByName("kinect"), s);
    return s;
  }();
  static const std::vector<SceneObject> container = Container::Walls();
  try {
    std::vector<Eigen::Vector3f> points_S;
    for (const auto& p : services::FromPointCloud2(cloud)) points_S.push_back(p.head<3>());
    const WorldCloud world =
        CloudToWorld(points_S, static_cast<int>(cloud.width()), static_cast<int>(cloud.height()), Pose{});
    DetectObjects(world, container, settings);
  } catch (const InputError&) {
  }
  return 0;
}
