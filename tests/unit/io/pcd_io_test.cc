#include "core/io/pcd_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + std::to_string(getpid()) + ".pcd");
}

PcdCloud Sample() {
  PcdCloud c;
  c.width = 3;
  c.height = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points = {{1, 2, 3}, {nan, nan, nan}, {0.5f, -1, 2}, {4, 5, 6}, {7, 8, 9}, {-1, -2, -3}};
  c.intensity = {0.1f, 0, 0.3f, 0.4f, 0.5f, 0.6f};
  c.label = {7, -1, 7, 2, 2, 0};
  c.viewpoint.p_WB = {1.5, 0, 1.6};
  c.viewpoint.q_WB = Eigen::Quaterniond(0, 0, 0, 1);
  return c;
}

TEST(PcdIoTest, WhatIsWrittenIsReadBack) {
  const auto path = Temp("roundtrip");
  const PcdCloud written = Sample();
  WritePcdFile(written, path);
  const PcdCloud read = ReadPcdFile(path);
  std::filesystem::remove(path);
  EXPECT_EQ(read.width, 3u);
  EXPECT_EQ(read.height, 2u);
  ASSERT_EQ(read.points.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    if (i == 1) {
      EXPECT_TRUE(std::isnan(read.points[i].x()));
      continue;
    }
    EXPECT_EQ(read.points[i], written.points[i]) << i;
  }
  EXPECT_EQ(read.intensity, written.intensity);
  EXPECT_EQ(read.label, written.label);
  // PCD stores the viewpoint in single precision, printed to six digits.
  EXPECT_TRUE(read.viewpoint.p_WB.isApprox(written.viewpoint.p_WB, 1e-6)) << read.viewpoint.p_WB.transpose();
  EXPECT_TRUE(read.viewpoint.q_WB.coeffs().isApprox(written.viewpoint.q_WB.coeffs(), 1e-6));
}

TEST(PcdIoTest, ForeignAsciiCloudsWithoutIntensityOrLabelAreRead) {
  // As another tool writes them: fields in another order, an rgb field, ascii.
  const auto path = Temp("ascii");
  std::ofstream(path) << "# .PCD v0.7\nVERSION 0.7\nFIELDS rgb x y z\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                         "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 1 2 3\n0 -1 -2 -3.5\n";
  const PcdCloud read = ReadPcdFile(path);
  std::filesystem::remove(path);
  ASSERT_EQ(read.points.size(), 2u);
  EXPECT_EQ(read.points[1], Eigen::Vector3f(-1, -2, -3.5));
  EXPECT_EQ(read.intensity, (std::vector<float>{0, 0}));
  EXPECT_EQ(read.label, (std::vector<std::int32_t>{-1, -1}));
}

TEST(PcdIoTest, TheHeaderIsPclsV07) {
  const auto path = Temp("header");
  WritePcdFile(Sample(), path);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  for (const char* line : {"VERSION 0.7\n", "FIELDS x y z intensity label\n", "SIZE 4 4 4 4 4\n", "TYPE F F F F I\n",
                           "WIDTH 3\n", "HEIGHT 2\n", "VIEWPOINT 1.5 0 1.6 0 0 0 1\n", "POINTS 6\n", "DATA binary\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line;
  }
}

TEST(PcdIoTest, TruncatedOrForeignFilesAreRefusedByName) {
  const auto path = Temp("bad");
  WritePcdFile(Sample(), path);
  // Cut inside the 120 data bytes (PCL pads the file beyond them).
  std::ifstream written(path);
  const std::string text((std::istreambuf_iterator<char>(written)), std::istreambuf_iterator<char>());
  std::filesystem::resize_file(path, text.find("DATA binary\n") + 12 + 60);
  try {
    ReadPcdFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
  std::ofstream(path) << "VERSION 0.7\nFIELDS x y z\nDATA ascii\n";
  EXPECT_THROW(ReadPcdFile(path), InputError);
  std::ofstream(path) << "VERSION 0.7\nWIDTH lots\n";
  EXPECT_THROW(ReadPcdFile(path), InputError);
  std::ofstream(path)
      << "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  EXPECT_THROW(ReadPcdFile(path), InputError);  // no z
  EXPECT_THROW(ReadPcdFile(path.string() + ".missing"), InputError);
  std::filesystem::remove(path);
  PcdCloud mismatched = Sample();
  mismatched.label.pop_back();
  EXPECT_THROW(WritePcdFile(mismatched, path), InputError);
}

}  // namespace
}  // namespace pilesafe
