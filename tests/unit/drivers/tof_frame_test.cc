// The time-of-flight cameras' vendor-independent part on synthetic frames: decoding each
// vendor's images to SI, the sensor-frame geometry of radial and axial distances, the
// amplitude and confidence filters, mixed-pixel rejection at depth edges; and the run-time
// loading of vendor libraries.
#include "drivers/common/tof_frame.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "drivers/common/vendor_library.h"

namespace pilesafe::drivers {
namespace {

// The SR-4000's nominal camera: 176 × 144, 43° × 34°.
PinholeIntrinsics Sr4000() {
  return IntrinsicsFromFieldOfView(176, 144, 43.0 * std::numbers::pi / 180, 34.0 * std::numbers::pi / 180);
}

// The ray through pixel (u, v) in the sensor frame, with unit optical depth.
Eigen::Vector3d Ray(const PinholeIntrinsics& k, int u, int v) { return {1.0, -(u - k.cx) / k.fx, -(v - k.cy) / k.fy}; }

// A wall at x = `wall` with a box face at x = `box` in front of it over columns [c0, c1):
// radial distances, amplitude 100.
TofImage WallAndBox(const PinholeIntrinsics& k, double wall, double box, int c0, int c1) {
  TofImage image{k.width, k.height, true, {}, std::vector<float>(k.width * k.height, 100.0f), {}};
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double depth = (u >= c0 && u < c1) ? box : wall;
      image.distance_m.push_back(static_cast<float>(depth * Ray(k, u, v).norm()));
    }
  }
  return image;
}

TEST(TofFrameTest, FieldOfViewGivesTheFocalLengths) {
  const PinholeIntrinsics k = Sr4000();
  EXPECT_NEAR(k.fx, 88.0 / std::tan(21.5 * std::numbers::pi / 180), 1e-9);
  EXPECT_NEAR(k.fy, 72.0 / std::tan(17.0 * std::numbers::pi / 180), 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 87.5);
  EXPECT_DOUBLE_EQ(k.cy, 71.5);
}

TEST(TofFrameTest, RadialDistancesOfAWallComeBackOnTheWallInTheSensorFrame) {
  const PinholeIntrinsics k = Sr4000();
  const Frame frame = TofToFrame(WallAndBox(k, 2.0, 2.0, 0, 0), k, {});
  ASSERT_EQ(frame.width, 176);
  ASSERT_EQ(frame.height, 144);
  for (const auto& p : frame.points_S) ASSERT_NEAR(p.x(), 2.0f, 2e-6f);
  // Column 0 is on the left (+y), row 0 on top (+z); the half-widths follow the field of view.
  EXPECT_NEAR(frame.points_S[72 * 176 + 0].y(), 87.5 / k.fx * 2.0, 1e-5);
  EXPECT_NEAR(frame.points_S[0 * 176 + 88].z(), 71.5 / k.fy * 2.0, 1e-5);
  EXPECT_LT(frame.points_S[143 * 176 + 175].y(), 0.0f);
  EXPECT_LT(frame.points_S[143 * 176 + 175].z(), 0.0f);
  EXPECT_FLOAT_EQ(frame.intensity[5], 100.0f);
}

TEST(TofFrameTest, AxialDepthsAreAlongTheOpticalAxis) {
  const PinholeIntrinsics k =
      IntrinsicsFromFieldOfView(160, 120, 70.0 * std::numbers::pi / 180, 50.0 * std::numbers::pi / 180);
  TofImage image{160, 120, false, std::vector<float>(160 * 120, 1.5f), std::vector<float>(160 * 120, 1.0f), {}};
  const Frame frame = TofToFrame(image, k, {});
  for (const auto& p : frame.points_S) ASSERT_FLOAT_EQ(p.x(), 1.5f);
  // 70° wide: the left edge at 1.5 m is 1.5 · tan 35° · (79.5 / 80) out.
  EXPECT_NEAR(frame.points_S[60 * 160].y(), 1.5 * std::tan(35.0 * std::numbers::pi / 180) * 79.5 / 80, 1e-5);
}

TEST(TofFrameTest, WeakAndUnconfidentReturnsAreDropped) {
  const PinholeIntrinsics k = Sr4000();
  TofImage image = WallAndBox(k, 3.0, 3.0, 0, 0);
  image.confidence.assign(image.distance_m.size(), 0.9f);
  image.amplitude[10] = 5.0f;   // weak
  image.confidence[20] = 0.1f;  // unconfident
  image.distance_m[30] = 0.0f;  // no reading
  TofFilterCounts counts;
  const Frame frame = TofToFrame(image, k, {10.0, 0.5, 0.05}, &counts);
  EXPECT_EQ(counts.weak, 1);
  EXPECT_EQ(counts.unconfident, 1);
  EXPECT_EQ(counts.mixed, 0);
  for (const int i : {10, 20, 30}) {
    EXPECT_TRUE(std::isnan(frame.points_S[i].x())) << i;
    EXPECT_EQ(frame.intensity[i], 0.0f) << i;
  }
  EXPECT_NEAR(frame.points_S[11].x(), 3.0f, 1e-5f);
  // With the filters off everything with a reading stays.
  TofFilterCounts none;
  const Frame all = TofToFrame(image, k, {0.0, 0.0, 0.0}, &none);
  EXPECT_EQ(none.weak + none.unconfident + none.mixed, 0);
  EXPECT_FALSE(std::isnan(all.points_S[10].x()));
}

TEST(TofFrameTest, MixedPixelsAtADepthEdgeAreRejectedAndTheSurfacesKept) {
  const PinholeIntrinsics k = Sr4000();
  // A box face 1.0 m in front of a 3.0 m wall over columns 60..99; the pixels of column 100 on
  // rows 50..59 saw both and report a distance in between.
  TofImage image = WallAndBox(k, 3.0, 2.0, 60, 100);
  for (int v = 50; v < 60; ++v) {
    const int i = v * 176 + 100;
    image.distance_m[i] = static_cast<float>(2.5 * Ray(k, 100, v).norm());
  }
  TofFilterCounts counts;
  const Frame frame = TofToFrame(image, k, {0.0, 0.0, 0.05}, &counts);
  EXPECT_EQ(counts.mixed, 10);
  for (int v = 0; v < 144; ++v) {
    const bool mixed = v >= 50 && v < 60;
    EXPECT_EQ(std::isnan(frame.points_S[v * 176 + 100].x()), mixed) << v;
    // The box's edge column and the wall's first column stay: each is on one surface.
    EXPECT_NEAR(frame.points_S[v * 176 + 99].x(), 2.0f, 1e-5f);
    EXPECT_NEAR(frame.points_S[v * 176 + 101].x(), 3.0f, 1e-5f);
  }
}

TEST(TofFrameTest, Sr4000DistancesScaleToTheNonAmbiguityRange) {
  const std::vector<std::uint16_t> distance = {0, 0xFFFF, 0x8000, 13107};
  const std::vector<std::uint16_t> amplitude = {1, 2, 3, 4};
  const std::vector<std::uint16_t> confidence = {0, 0xFFFF, 0x8000, 0};
  const TofImage image = DecodeSr4000(distance, amplitude, confidence, 2, 2, 30e6);
  const double full_scale = 299792458.0 / 60e6;  // 4.9965 m at 30 MHz
  EXPECT_FLOAT_EQ(image.distance_m[0], 0.0f);
  EXPECT_NEAR(image.distance_m[1], full_scale, 1e-6);
  EXPECT_NEAR(image.distance_m[2], full_scale * 0x8000 / 65535.0, 1e-6);
  EXPECT_NEAR(image.distance_m[3], 0.9993, 1e-4);  // 13107 / 65535 = 0.2 of full scale
  EXPECT_TRUE(image.radial);
  EXPECT_FLOAT_EQ(image.amplitude[3], 4.0f);
  EXPECT_FLOAT_EQ(image.confidence[1], 1.0f);
  EXPECT_NEAR(image.confidence[2], 0.5, 1e-4);
  // 15 MHz doubles the range.
  EXPECT_NEAR(DecodeSr4000(distance, amplitude, {}, 2, 2, 15e6).distance_m[1], 2 * full_scale, 1e-6);
  EXPECT_TRUE(DecodeSr4000(distance, amplitude, {}, 2, 2, 30e6).confidence.empty());
  EXPECT_THROW(DecodeSr4000(distance, amplitude, confidence, 3, 2, 30e6), DeviceError);
}

TEST(TofFrameTest, FotonicFramesGiveBrightnessAndAxialDepth) {
  // Two pixels of B, Z, X, Y: (500, 1234 mm, …) and (7, no reading).
  const std::vector<std::int16_t> pixels = {500, 1234, -300, 200, 7, 0, 0, 0};
  const TofImage image = DecodeFotonicBzxy(pixels, 2, 1);
  EXPECT_FALSE(image.radial);
  EXPECT_FLOAT_EQ(image.distance_m[0], 1.234f);
  EXPECT_FLOAT_EQ(image.amplitude[0], 500.0f);
  EXPECT_FLOAT_EQ(image.distance_m[1], 0.0f);
  const PinholeIntrinsics k{2, 1, 100.0, 100.0, 0.5, 0.0};
  const Frame frame = TofToFrame(image, k, {});
  EXPECT_FLOAT_EQ(frame.points_S[0].x(), 1.234f);
  EXPECT_GT(frame.points_S[0].y(), 0.0f) << "column 0 is left of the principal point";
  EXPECT_TRUE(std::isnan(frame.points_S[1].x()));
  EXPECT_THROW(DecodeFotonicBzxy(pixels, 3, 1), DeviceError);
  EXPECT_THROW(TofToFrame(image, Sr4000(), {}), DeviceError) << "a frame the camera cannot have made";
}

TEST(VendorLibraryTest, LoadsALibraryAndNamesWhatIsMissing) {
  const VendorLibrary libm("libm.so.6", "this test");
  auto* cosine = libm.Get<double(double)>({"no_such_function", "cos"});
  EXPECT_DOUBLE_EQ(cosine(0.0), 1.0) << "the first name the library exports is used";
  try {
    libm.Get<void()>({"SR_OpenUSB"});
    FAIL() << "libm has no SR_OpenUSB";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("libm.so.6 has no function SR_OpenUSB"), std::string::npos) << e.what();
  }
  try {
    VendorLibrary absent("libmesasr-absent.so", "the SR-4000's device backend");
    FAIL() << "the library does not exist";
  } catch (const DeviceError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("libmesasr-absent.so cannot be loaded"), std::string::npos) << message;
    EXPECT_NE(message.find("the SR-4000's device backend needs it"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace pilesafe::drivers
