#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/pose.h"

namespace pilesafe {

/// An organised point cloud as PCL's PCD v0.7 stores it: fields x, y, z, intensity (float)
/// and label (the index of the object each point lies on, −1 for none), row-major; NaN
/// points mark no return. `viewpoint` is the sensor pose (PCD VIEWPOINT).
struct PcdCloud {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<Eigen::Vector3f> points;
  std::vector<float> intensity;
  std::vector<std::int32_t> label;
  Pose viewpoint;
};

/// Writes a binary PCD file with PCL's writer (the viewpoint in single precision, as PCD has it).
/// @throws InputError when the sizes disagree or the file cannot be written.
void WritePcdFile(const PcdCloud& cloud, const std::filesystem::path& path);

/// Largest cloud a PCD file may hold: 16 million points and 1 GiB of point data.
inline constexpr std::uint64_t kMaxPcdPoints = 16'000'000;
inline constexpr std::uint64_t kMaxPcdBytes = 1ull << 30;

/// Reads a PCD file with PCL's reader, after checking its header without PCL: fields,
/// sizes, types and counts (at most 64 values a field), the number of points and bytes
/// against the limits above, and that the body can hold them (a compressed body's size words
/// included). A file that fails is refused before PCL reads it. Then: ascii, binary or binary_compressed, fields in any
/// order; x, y, z (float) required, intensity (float) and label (int or unsigned) read when
/// present (else 0 and −1). PCL prints its own reasons on stderr.
/// @throws InputError naming the file and what is wrong with it.
PcdCloud ReadPcdFile(const std::filesystem::path& path);

}  // namespace pilesafe
