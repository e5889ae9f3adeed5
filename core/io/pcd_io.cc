// PCD files through PCL's own reader and writer (pcl::PCDReader / pcl::PCDWriter on the
// untyped pcl::PCLPointCloud2), so that PCL stays in this one source file.
#include "core/io/pcd_io.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <initializer_list>
#include <optional>

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

constexpr std::uint32_t kPointBytes = 20;  // x, y, z, intensity, label
constexpr size_t kMaxPoints = 100'000'000;

pcl::PCLPointField Field(const char* name, std::uint32_t offset, std::uint8_t datatype) {
  pcl::PCLPointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = datatype;
  field.count = 1;
  return field;
}

// The field called `name` if the file has it as one value of type `datatype`.
std::optional<pcl::PCLPointField> FindField(const pcl::PCLPointCloud2& blob, const std::string& name,
                                            std::initializer_list<std::uint8_t> datatypes) {
  for (const auto& field : blob.fields) {
    if (field.name != name) continue;
    if (field.count != 1 || std::find(datatypes.begin(), datatypes.end(), field.datatype) == datatypes.end()) {
      return std::nullopt;
    }
    return field;
  }
  return std::nullopt;
}

}  // namespace

void WritePcdFile(const PcdCloud& cloud, const std::filesystem::path& path) {
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.points.size() != n || cloud.intensity.size() != n || cloud.label.size() != n) {
    throw InputError(fmt::format("{}: {} × {} cloud with {} points, {} intensities, {} labels", path.string(),
                                 cloud.width, cloud.height, cloud.points.size(), cloud.intensity.size(),
                                 cloud.label.size()));
  }
  pcl::PCLPointCloud2 blob;
  blob.width = cloud.width;
  blob.height = cloud.height;
  blob.is_dense = false;  // NaN points mark no return
  blob.fields = {Field("x", 0, pcl::PCLPointField::FLOAT32), Field("y", 4, pcl::PCLPointField::FLOAT32),
                 Field("z", 8, pcl::PCLPointField::FLOAT32), Field("intensity", 12, pcl::PCLPointField::FLOAT32),
                 Field("label", 16, pcl::PCLPointField::INT32)};
  blob.point_step = kPointBytes;
  blob.row_step = kPointBytes * cloud.width;
  blob.data.resize(n * kPointBytes);
  for (size_t i = 0; i < n; ++i) {
    std::uint8_t* at = blob.data.data() + i * kPointBytes;
    std::memcpy(at, cloud.points[i].data(), 12);
    std::memcpy(at + 12, &cloud.intensity[i], 4);
    std::memcpy(at + 16, &cloud.label[i], 4);
  }
  const Eigen::Vector3f p = cloud.viewpoint.p_WB.cast<float>();
  const Eigen::Quaternionf q = cloud.viewpoint.q_WB.cast<float>();
  int status = -1;
  try {
    status = pcl::PCDWriter().writeBinary(path.string(), blob, Eigen::Vector4f(p.x(), p.y(), p.z(), 0.0f), q);
  } catch (const pcl::PCLException& e) {
    throw InputError(fmt::format("{}: cannot write: {}", path.string(), e.detailedMessage()));
  }
  if (status < 0) throw InputError(fmt::format("{}: cannot write (PCL's PCDWriter failed)", path.string()));
}

PcdCloud ReadPcdFile(const std::filesystem::path& path) {
  const std::string file = path.string();
  const auto fail = [&](const std::string& what) -> PcdCloud { throw InputError(fmt::format("{}: {}", file, what)); };
  std::error_code error;
  const auto file_size = std::filesystem::file_size(path, error);
  if (error) return fail("cannot open");

  pcl::PCDReader reader;
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  size_t points = 0;
  std::array<pcl::PCLPointField, 3> xyz;  // the layout the header gives is the one read
  try {
    if (reader.readHeader(file, blob, origin, orientation, version, data_type, data_index) < 0) {
      return fail("not a PCD file (PCL's reader refused its header)");
    }
    points = static_cast<size_t>(blob.width) * blob.height;
    if (points == 0) return fail("no points (WIDTH × HEIGHT is 0)");
    if (points > kMaxPoints) return fail(fmt::format("{} points is absurd", points));
    for (size_t axis = 0; axis < 3; ++axis) {
      const char* name = std::array{"x", "y", "z"}[axis];
      const auto field = FindField(blob, name, {pcl::PCLPointField::FLOAT32});
      if (!field) return fail(fmt::format("no field {} of one float per point", name));
      xyz[axis] = *field;
    }
    const size_t data_bytes = points * blob.point_step;
    if (data_type == 1 && file_size < data_index + data_bytes) {  // binary: PCL would only say "corrupted"
      return fail(fmt::format("truncated: {} of {} data bytes", file_size - std::min<size_t>(file_size, data_index),
                              data_bytes));
    }
    if (reader.read(file, blob, origin, orientation, version) < 0) return fail("PCL's PCDReader could not read it");
  } catch (const pcl::PCLException& e) {
    return fail(e.detailedMessage());
  }

  const auto intensity = FindField(blob, "intensity", {pcl::PCLPointField::FLOAT32});
  const auto label = FindField(blob, "label", {pcl::PCLPointField::INT32, pcl::PCLPointField::UINT32});
  PcdCloud cloud;
  cloud.width = blob.width;
  cloud.height = blob.height;
  cloud.viewpoint.p_WB = origin.head<3>().cast<double>();
  cloud.viewpoint.q_WB = orientation.cast<double>();
  if (blob.data.size() < points * blob.point_step) return fail("fewer data bytes than points");
  cloud.points.resize(points);
  cloud.intensity.assign(points, 0.0f);  // files without these fields: no intensity, no object
  cloud.label.assign(points, -1);
  for (size_t i = 0; i < points; ++i) {
    const std::uint8_t* at = blob.data.data() + i * blob.point_step;
    for (size_t axis = 0; axis < 3; ++axis) std::memcpy(&cloud.points[i][axis], at + xyz[axis].offset, 4);
    if (intensity) std::memcpy(&cloud.intensity[i], at + intensity->offset, 4);
    if (label) std::memcpy(&cloud.label[i], at + label->offset, 4);
  }
  return cloud;
}

}  // namespace pilesafe
