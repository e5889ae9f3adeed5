// PCD files through PCL's own reader and writer (pcl::PCDReader / pcl::PCDWriter on the
// untyped pcl::PCLPointCloud2), so that PCL stays in this one source file.
#include "core/io/pcd_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

constexpr std::uint32_t kPointBytes = 20;  // x, y, z, intensity, label

// The header as the file states it, checked before PCL reads anything: PCL trusts it (a
// COUNT that wraps point_step in 32 bits, sizes that make it allocate gigabytes, a
// compressed body whose size words are 0 and make it read out of bounds).
struct PcdLayout {
  std::uint64_t points = 0;
  std::uint64_t point_step = 0;  // bytes
  std::uint64_t values = 0;      // numbers per point (the sum of COUNT)
  std::string data;              // ascii, binary or binary_compressed
  std::uint64_t data_offset = 0;
};

// The keys of a PCD v0.7 header.
const std::set<std::string> kHeaderKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                           "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

// PCL's reader goes on taking lines after DATA for header lines while their first word starts
// with a header key (by its first letters) or '#', and a later POINTS or FIELDS line then
// overrides the header (found by tests/fuzz/pcd: an allocation of 6.9 EB). The first such key
// among the lines PCL would look at, reading only their first words; none: PCL stops at the
// first line that is not one.
std::optional<std::string> PclHeaderLineAfterData(std::istream& in) {
  static const char* const kPrefixes[] = {"VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE", "COUNT",
                                          "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  const auto start = in.tellg();
  std::optional<std::string> found;
  for (;;) {
    int c = in.get();
    if (c == EOF) break;
    if (c == '\n') continue;  // an empty line: PCL skips it
    while (c != EOF && c != '\n' && std::isspace(c)) c = in.get();
    std::string word;
    while (c != EOF && c != '\n' && !std::isspace(c) && word.size() < 16) {
      word += static_cast<char>(c);
      c = in.get();
    }
    if (c != '\n' && c != EOF) in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    if (!word.empty() && word[0] == '#') continue;  // PCL takes it for a comment and reads on
    for (const char* prefix : kPrefixes) {
      if (word.starts_with(prefix)) found = prefix;
    }
    break;
  }
  in.clear();
  in.seekg(start);
  return found;
}

// The header's layout, or InputError naming what is wrong. Sizes are bounded one by one
// before they are multiplied (in 64 bits).
PcdLayout CheckPcdHeader(std::istream& in, std::uint64_t file_size, const std::string& file) {
  const auto fail = [&](const std::string& what) -> PcdLayout { throw InputError(fmt::format("{}: {}", file, what)); };
  constexpr std::uint64_t kMaxHeaderBytes = 64 << 10;
  constexpr std::size_t kMaxFields = 64;
  constexpr std::uint64_t kMaxCount = 64;  // values per field
  std::map<std::string, std::vector<std::string>> keys;
  std::string line;
  PcdLayout layout;
  while (std::getline(in, line)) {
    if (static_cast<std::uint64_t>(in.tellg()) > kMaxHeaderBytes) return fail("no DATA line in the first 64 KiB");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // PCL splits header lines on spaces and tabs alone and knows its keys by their first
    // letters: only lines that both readers take the same way pass.
    if (std::any_of(line.begin(), line.end(), [](char c) { return c != '\t' && (c < 0x20 || c > 0x7e); })) {
      return fail("a header line holds a control character or a byte outside ASCII");
    }
    if (!line.empty() && (std::isspace(static_cast<unsigned char>(line.front())) ||
                          std::isspace(static_cast<unsigned char>(line.back())))) {
      return fail("a header line starts or ends with a space");
    }
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    if (key.empty() || key[0] == '#') continue;
    if (!kHeaderKeys.contains(key)) return fail(fmt::format("unknown header line {}", key.substr(0, 40)));
    std::vector<std::string> values;
    while (words >> word) values.push_back(word);
    if (keys.contains(key)) return fail(fmt::format("header line {} appears twice", key));
    keys[key] = values;
    if (key == "DATA") {
      layout.data = values.empty() ? "" : values[0];
      layout.data_offset = static_cast<std::uint64_t>(in.tellg());
      break;
    }
  }
  if (!keys.contains("DATA")) return fail("not a PCD file (no DATA line)");
  if (const auto line = PclHeaderLineAfterData(in)) {
    return fail(fmt::format("a {} line after DATA (PCL would read it as part of the header)", *line));
  }
  if (layout.data != "ascii" && layout.data != "binary" && layout.data != "binary_compressed") {
    return fail(fmt::format("DATA \"{}\" is not ascii, binary or binary_compressed", layout.data));
  }
  const auto number = [&](const std::string& key, const std::string& text, std::uint64_t max) {
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || value > max) {
      fail(fmt::format("{} {} is not a whole number within [0, {}]", key, text, max));
    }
    return value;
  };
  const auto& fields = keys["FIELDS"];
  if (fields.empty() || fields.size() > kMaxFields) {
    return fail(fmt::format("FIELDS names {} fields, not 1 to {}", fields.size(), kMaxFields));
  }
  const auto per_field = [&](const std::string& key, bool required) -> std::vector<std::string> {
    const auto it = keys.find(key);
    if (it == keys.end()) {
      if (required) fail(fmt::format("no {} line", key));
      return std::vector<std::string>(fields.size(), "1");
    }
    if (it->second.size() != fields.size()) {
      fail(fmt::format("{} has {} values for {} fields", key, it->second.size(), fields.size()));
    }
    return it->second;
  };
  const auto sizes = per_field("SIZE", true), types = per_field("TYPE", true), counts = per_field("COUNT", false);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::uint64_t size = number("SIZE", sizes[i], 8);
    if (size != 1 && size != 2 && size != 4 && size != 8) return fail(fmt::format("SIZE {} is not 1, 2, 4 or 8", size));
    if (types[i] != "I" && types[i] != "U" && types[i] != "F") {
      return fail(fmt::format("TYPE {} of field {} is not I, U or F", types[i], fields[i]));
    }
    const std::uint64_t count = number("COUNT", counts[i], kMaxCount);
    if (count == 0) return fail(fmt::format("COUNT of field {} is 0", fields[i]));
    layout.point_step += size * count;  // ≤ 64 fields × 8 bytes × 64
    layout.values += count;
  }
  const auto single = [&](const std::string& key) {
    const auto it = keys.find(key);
    if (it == keys.end() || it->second.size() != 1) fail(fmt::format("no {} line with one number", key));
    return number(key, it->second[0], 1u << 31);
  };
  layout.points = single("WIDTH") * single("HEIGHT");  // two factors below 2^31
  if (layout.points == 0) return fail("no points (WIDTH × HEIGHT is 0)");
  if (layout.points > kMaxPcdPoints) {
    return fail(fmt::format("{} points, more than {}", layout.points, kMaxPcdPoints));
  }
  if (keys.contains("POINTS") && single("POINTS") != layout.points) {
    return fail(fmt::format("POINTS {} is not WIDTH × HEIGHT = {}", keys["POINTS"][0], layout.points));
  }
  const std::uint64_t bytes = layout.points * layout.point_step;
  if (bytes > kMaxPcdBytes) {
    return fail(fmt::format("{} points of {} bytes need {} bytes, more than {}", layout.points, layout.point_step,
                            bytes, kMaxPcdBytes));
  }
  const std::uint64_t body = file_size - std::min(file_size, layout.data_offset);
  if (layout.data == "binary" && body < bytes) {
    return fail(fmt::format("truncated: {} of {} data bytes", body, bytes));
  }
  if (layout.data == "ascii" && body < layout.points * layout.values) {  // a value and a separator: ≥ 2 bytes
    return fail(fmt::format("truncated: {} bytes of text cannot hold {} points of {} values", body, layout.points,
                            layout.values));
  }
  if (layout.data == "binary_compressed") {
    std::uint32_t sizes_words[2] = {0, 0};
    in.seekg(static_cast<std::streamoff>(layout.data_offset));
    if (body < 8 || !in.read(reinterpret_cast<char*>(sizes_words), 8)) return fail("truncated: no compressed sizes");
    const auto [compressed, uncompressed] = sizes_words;
    if (compressed == 0 || compressed > body - 8) {
      return fail(fmt::format("compressed body of {} bytes where the file has {}", compressed, body - 8));
    }
    if (uncompressed != bytes) {
      return fail(fmt::format("uncompressed size {} is not {} points × {} bytes", uncompressed, layout.points,
                              layout.point_step));
    }
  }
  return layout;
}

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
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail("cannot open");
    CheckPcdHeader(in, file_size, file);
  }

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
    points = static_cast<size_t>(blob.width) * blob.height;  // checked by CheckPcdHeader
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
