// The actuated LMS-200's device backend end to end: the driver opens an emulated LMS-200 and
// an emulated tilt actuator on pseudo-terminals (the real LMS2xx telegram protocol and an
// ASCII angle stream), assembles sweeps and publishes them over loopback DDS; when the
// sensor stops answering, health says so and the driver reconnects once it is back.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "drivers/common/sensor_driver.h"
#include "drivers/sick_lms200/lms200_emulator.h"
#include "drivers/sick_lms200/lms200_source.h"
#include "drivers/sick_lms200/tilt_stream.h"
#include "services/common/point_cloud.h"
#include "services/common/process.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe::drivers {
namespace {

using namespace std::chrono_literals;
using test::Inbox;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(TiltStreamTest, ReadsTheActuatorsAnglesAndSkipsLinesThatAreNotNumbers) {
  TiltEmulator actuator(-10.0, 30.0, 400ms);
  TiltStream tilt(actuator.port(), 115200);
  const auto poll_for = [&](std::chrono::milliseconds span) {
    for (const auto end = std::chrono::steady_clock::now() + span; std::chrono::steady_clock::now() < end;) {
      tilt.Poll(10ms);
    }
  };
  poll_for(100ms);
  ASSERT_TRUE(tilt.angle());
  const double first = *tilt.angle();
  EXPECT_GE(first, -10.0 * kDeg - 1e-9);
  EXPECT_LE(first, 30.0 * kDeg + 1e-9);
  poll_for(100ms);
  EXPECT_NE(*tilt.angle(), first) << "the actuator sweeps";
  const auto bad = tilt.bad_lines();
  actuator.SendGarbage();
  poll_for(100ms);
  EXPECT_EQ(tilt.bad_lines(), bad + 1);
  EXPECT_LT(std::chrono::steady_clock::now() - tilt.updated(), 50ms) << "good lines after the bad one still count";
}

DriverConfig DeviceConfig(int domain, const std::string& laser, const std::string& actuator) {
  DriverConfig c;
  c.dds = test::LoopbackConfig(domain).dds;
  c.backend = "device";
  c.frame_id = "alrf";
  c.X_WS = DefaultSensorPose();
  c.rate_hz = 2.0;  // health's expectation; the emulated actuator sweeps 4 times a second
  c.health_period_s = 0.1;
  c.device = laser;
  c.lms200.tilt_port = actuator;
  c.lms200.answer_timeout_s = 0.3;
  c.retry_max_s = 0.5;
  return c;
}

DriverConfig WithAnswerTimeout(DriverConfig c, double seconds) {
  c.lms200.answer_timeout_s = seconds;
  return c;
}

// The emulated laser (200 scans/s) and actuator (−10° to 30° in 0.25 s), a reader of clouds
// and health, and the driver, on `domain`.
struct EmulatedCell {
  EmulatedCell(int domain, double answer_timeout_s)
      : config(WithAnswerTimeout(DeviceConfig(domain, laser.port(), actuator.port()), answer_timeout_s)),
        reader_node(config.dds, "test-reader"),
        clouds(reader_node, services::topics::Points("sick_lms200"), services::profiles::kSensorData),
        health(reader_node, services::topics::kHealth, services::profiles::kHealth),
        node(config.dds, "test-driver"),
        driver(node, config, SensorByName("sick_lms200"), OpenLms200, services::MakeLogger("lms200", "warn")) {}
  Lms200Emulator laser{5ms};
  TiltEmulator actuator{-10.0, 30.0, 250ms};
  DriverConfig config;
  services::DdsNode reader_node;
  Inbox<sensor_msgs::msg::PointCloud2PubSubType> clouds;
  Inbox<pilesafe_msgs::msg::HealthPubSubType> health;
  services::DdsNode node;
  SensorDriver driver;
};

TEST(Lms200DriverTest, PublishesOneOrganisedCloudPerSweepFromTheEmulatedDevices) {
  EmulatedCell cell(27, 1.0);  // 1 s: a loaded machine must not look like a lost sensor
  auto& clouds = cell.clouds;
  EXPECT_EQ(cell.laser.baud(), 38400) << "the driver switched the line from 9600 baud";

  const auto end = std::chrono::steady_clock::now() + 10s;
  while (clouds.messages().size() < 4 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  const auto sweeps = clouds.messages();
  ASSERT_GE(sweeps.size(), 4u);
  std::size_t tallest = 0;
  for (const auto& sweep : sweeps) {
    EXPECT_EQ(sweep.header().frame_id(), "alrf");
    ASSERT_EQ(sweep.width(), 361u) << "180° at 0.5°";
    tallest = std::max<std::size_t>(tallest, sweep.height());
    const auto points = services::FromPointCloud2(sweep);
    ASSERT_EQ(points.size(), sweep.width() * sweep.height());
    // Emulated scan k, beam i: 1000 + 10 i + k mod 100 mm; the laser sends beams right to left
    // and the cloud's columns run left to right, so column c is beam 360 − c.
    for (std::size_t row = 0; row < sweep.height(); ++row) {
      for (std::size_t column = 0; column < sweep.width(); ++column) {
        const auto& p = points[row * sweep.width() + column];
        ASSERT_TRUE(std::isfinite(p.x())) << row << ", " << column;
        const double excess = p.head<3>().norm() - (1.0 + 0.01 * (360 - column));
        ASSERT_GE(excess, -1e-4) << row << ", " << column;
        ASSERT_LT(excess, 0.1) << row << ", " << column;
      }
    }
    // Column 0 is the left end of the field (+y), the middle column looks ahead.
    EXPECT_GT(points[0].y(), 0.9f);
    // Rows run from the least tilted line down, within the −10°..30° stroke.
    const auto elevation = [&](std::size_t row) {
      const auto& p = points[row * sweep.width() + 180];
      return std::atan2(p.z(), p.x()) / kDeg;
    };
    for (std::size_t row = 1; row < sweep.height(); ++row)
      ASSERT_LE(elevation(row), elevation(row - 1) + 1e-4) << row;  // float points: 1e-4°
    EXPECT_LE(elevation(0), 10.0 + 1e-6);
    EXPECT_GE(elevation(sweep.height() - 1), -30.0 - 1e-6);
  }
  // A whole 250 ms stroke at 200 scans/s is about 50 lines (the first sweep may start mid-stroke).
  EXPECT_GE(tallest, 25u);
  EXPECT_LE(tallest, 75u);
}

TEST(Lms200DriverTest, ASensorThatStopsAnsweringIsReportedAndReconnectedWhenItIsBack) {
  EmulatedCell cell(28, 0.3);
  auto& clouds = cell.clouds;
  auto& health = cell.health;
  ASSERT_TRUE(clouds.WaitFor([](const auto&) { return true; }, 10s));

  const auto before = cell.driver.reconnections();  // 0, unless a loaded machine stalled 0.3 s
  cell.laser.SetSilent(true);
  const auto lost = health.WaitFor(
      [](const pilesafe_msgs::msg::Health& m) {
        return m.service() == "driver/sick_lms200" && m.state() == pilesafe_msgs::msg::Health_Constants::DEGRADED &&
               m.detail().find("no scan for 300 ms (the sensor stopped answering)") != std::string::npos;
      },
      5s);
  ASSERT_TRUE(lost);
  // While it is silent, reopening fails (no answer to the baud switch) and is retried.
  const auto retrying = health.WaitFor(
      [](const pilesafe_msgs::msg::Health& m) {
        return m.detail().find("attempt 2 failed") != std::string::npos &&
               m.detail().find("no answer from the sensor") != std::string::npos;
      },
      5s);
  ASSERT_TRUE(retrying);
  EXPECT_EQ(cell.driver.reconnections(), before) << "not while the sensor is silent";

  cell.laser.SetSilent(false);
  clouds.Clear();
  ASSERT_TRUE(clouds.WaitFor([](const auto&) { return true; }, 10s)) << "sweeps again after the sensor came back";
  EXPECT_GT(cell.driver.reconnections(), before);
  const auto ok = health.WaitFor(
      [](const pilesafe_msgs::msg::Health& m) {
        return m.state() == pilesafe_msgs::msg::Health_Constants::OK &&
               m.detail().find("device ok (LMS-200 on") != std::string::npos;
      },
      5s);
  EXPECT_TRUE(ok);
}

TEST(Lms200DriverTest, StartUpFailsFastWithoutTheDevices) {
  const DriverConfig absent = DeviceConfig(29, "/dev/pilesafe-no-such-port", "/dev/pilesafe-no-such-tilt");
  services::DdsNode node(absent.dds, "test-driver");
  const auto logger = services::MakeLogger("lms200", "off");
  try {
    SensorDriver driver(node, absent, SensorByName("sick_lms200"), OpenLms200, logger);
    FAIL() << "no device";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/pilesafe-no-such-port: cannot open"), std::string::npos) << e.what();
  }
  // The laser answers but the actuator prints nothing.
  Lms200Emulator laser(5ms);
  TiltEmulator actuator(0.0, 10.0, 250ms);
  actuator.SetSilent(true);
  try {
    SensorDriver driver(node, DeviceConfig(29, laser.port(), actuator.port()), SensorByName("sick_lms200"), OpenLms200,
                        logger);
    FAIL() << "no tilt angle";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("no tilt angle within 300 ms"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pilesafe::drivers
