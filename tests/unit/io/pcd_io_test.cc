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
// A file's text, the header lines given, the body appended as raw bytes.
void WriteFile(const std::filesystem::path& path, const std::string& header, const std::string& body = "") {
  std::ofstream out(path, std::ios::binary);
  out << header;
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

// Refused with a message naming the file and containing `part`, before PCL reads it.
void ExpectRefused(const std::filesystem::path& path, const std::string& part) {
  try {
    ReadPcdFile(path);
    ADD_FAILURE() << "accepted; expected \"" << part << "\"";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(PcdIoTest, HostileHeadersAreRefusedBeforePclReadsThem) {
  const auto path = Temp("hostile");
  const std::string fields = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  // One point, binary_compressed, both size words 0: PCL reads out of bounds (SIGSEGV).
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n", std::string(8, '\0'));
  ExpectRefused(path, "compressed body of 0 bytes");
  // The compressed size is right but the uncompressed one is not the points' bytes.
  std::string sizes(8, '\0');
  sizes[0] = 4;
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n", sizes + "abcd");
  ExpectRefused(path, "uncompressed size 0 is not 1 points × 12 bytes");
  // A 4th field with COUNT 2^30: point_step wraps in 32 bits, PCL spins for days.
  WriteFile(path,
            "VERSION 0.7\nFIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1073741824\nWIDTH 2\nHEIGHT 1\n"
            "DATA binary\n",
            std::string(64, '\0'));
  ExpectRefused(path, "COUNT 1073741824 is not a whole number within [0, 64]");
  // 170 bytes of ASCII that announce 2112 points of a million values: 8 GB resident.
  WriteFile(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2112\nHEIGHT 1\nDATA ascii\n",
            "1 2 3\n");
  ExpectRefused(path, "truncated: 6 bytes of text cannot hold 2112 points of 3 values");
  WriteFile(path,
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1000000 1\nWIDTH 2112\nHEIGHT 1\n"
            "DATA ascii\n1 2 3\n");
  ExpectRefused(path, "COUNT 1000000");
  // Beyond the limits, and inconsistent.
  WriteFile(path, fields + "WIDTH 65536\nHEIGHT 65536\nDATA binary\n");
  ExpectRefused(path, "4294967296 points, more than 16000000");
  WriteFile(path, fields + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n");
  ExpectRefused(path, "POINTS 3 is not WIDTH × HEIGHT = 2");
  WriteFile(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n");
  ExpectRefused(path, "SIZE 3 is not 1, 2, 4 or 8");
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1\nDATA lzma\n");
  ExpectRefused(path, "DATA \"lzma\"");
  // Lines PCL reads by their first letters or splits on spaces and tabs alone: a DATA line
  // run into other words makes PCL throw std::out_of_range (found by tests/fuzz/pcd).
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1\nDATACOLUMNS x\nDATA ascii\n1 2 3\n");
  ExpectRefused(path, "unknown header line DATACOLUMNS");
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1\nDATA\vascii\n1 2 3\n");
  ExpectRefused(path, "control character");
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1 \nDATA ascii\n1 2 3\n");
  ExpectRefused(path, "starts or ends with a space");
  // PCL reads on after DATA while lines look like header lines: a second POINTS line made it
  // allocate 6.9 EB (found by tests/fuzz/pcd). A comment between is read on too.
  WriteFile(path, fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n# x\n\nPOINTS 377777777777777\n1 2 3\n");
  ExpectRefused(path, "a POINTS line after DATA");
  // A sound ASCII file still reads.
  WriteFile(path, fields + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_EQ(ReadPcdFile(path).points.size(), 2u);
  std::filesystem::remove(path);
}

}  // namespace pilesafe
