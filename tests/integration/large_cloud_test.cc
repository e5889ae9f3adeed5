// A Kinect-size cloud (640 × 480, x, y, z, intensity: 4.9 MB) between two processes over the
// loopback profile's shared memory at 30 Hz. Fast DDS's default 512 KiB segment would drop
// every one of them silently. Its own program: the test forks before any DDS entity exists.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/point_cloud.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe::test {
namespace {

constexpr int kDomain = 30;
constexpr std::uint32_t kWidth = 640, kHeight = 480;
constexpr int kClouds = 30;
#if defined(__SANITIZE_THREAD__)
// ThreadSanitizer slows the receiver's unpacking about tenfold, so a best-effort stream at
// 30 Hz loses clouds there by design: the clouds' integrity is what is checked, at 4 Hz.
constexpr auto kPeriod = std::chrono::microseconds(250000);
#else
constexpr auto kPeriod = std::chrono::microseconds(33333);  // 30 Hz
#endif

Eigen::Vector4f Point(std::uint32_t i, std::uint32_t frame) {
  return {static_cast<float>(i % kWidth) * 1e-3f, static_cast<float>(i / kWidth) * 1e-3f,
          1.0f + static_cast<float>(frame), static_cast<float>(i % 251)};
}

// The child: receives clouds for 10 s; exits 0 when it got at least 90 % of them, intact.
[[noreturn]] void Receive() {
  const auto config = LoopbackConfig(kDomain);
  int intact = 0, broken = 0;
  {
    services::DdsNode node(config.dds, "cloud-receiver");
    std::mutex mutex;
    auto subscription = node.Subscribe<sensor_msgs::msg::PointCloud2PubSubType>(
        services::topics::Points("kinect"), services::profiles::kSensorData,
        [&](sensor_msgs::msg::PointCloud2&& cloud) {
          const auto points = services::FromPointCloud2(cloud);
          const auto frame = static_cast<std::uint32_t>(points.empty() ? 0 : points[0].z() - 1.0f);
          bool ok = points.size() == kWidth * kHeight && cloud.width() == kWidth && cloud.height() == kHeight;
          for (std::uint32_t i = 0; ok && i < points.size(); i += 997) ok = points[i] == Point(i, frame);
          std::lock_guard lock(mutex);
          (ok ? intact : broken)++;
        });
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard lock(mutex);
        if (intact >= kClouds * 9 / 10) break;
      }
      std::this_thread::sleep_for(10ms);
    }
  }
  std::printf("receiver: %d intact, %d broken clouds\n", intact, broken);
  std::fflush(stdout);
  _exit(intact >= kClouds * 9 / 10 && broken == 0 ? 0 : 1);
}

TEST(LargeCloudTest, KinectSizeCloudsCrossSharedMemoryAt30Hz) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) Receive();

  const auto config = LoopbackConfig(kDomain);
  services::DdsNode node(config.dds, "cloud-sender");
  auto writer = node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                           services::profiles::kSensorData);
  ASSERT_TRUE(WaitMatched([&] { return writer.matched(); }));
  std::this_thread::sleep_for(200ms);  // let the reader's side of discovery settle too
  std::vector<Eigen::Vector3f> points(kWidth * kHeight);
  std::vector<float> intensity(kWidth * kHeight);
  int status = 0;
  bool exited = false;
  auto next = std::chrono::steady_clock::now();
  for (std::uint32_t frame = 0; frame < 300 && !exited; ++frame) {
    for (std::uint32_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector4f p = Point(i, frame);
      points[i] = p.head<3>();
      intensity[i] = p.w();
    }
    const auto cloud = services::ToPointCloud2(points, intensity, kWidth, kHeight, "kinect", services::Clock::now());
    if (frame == 0) {
      EXPECT_EQ(cloud.data().size(), 640u * 480u * 16u);  // 4.9 MB
    }
    writer.Publish(cloud);
    next += kPeriod;
    std::this_thread::sleep_until(next);
    exited = waitpid(child, &status, WNOHANG) == child;
  }
  if (!exited) {
    ASSERT_EQ(waitpid(child, &status, 0), child);
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the receiver missed clouds (see its line above)";
}

}  // namespace
}  // namespace pilesafe::test
