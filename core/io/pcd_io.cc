#include "core/io/pcd_io.h"

#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/common/input_error.h"

namespace pilesafe {
namespace {

constexpr const char* kFields = "x y z intensity label";
constexpr size_t kPointBytes = 20;

}  // namespace

void WritePcdFile(const PcdCloud& cloud, const std::filesystem::path& path) {
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.points.size() != n || cloud.intensity.size() != n || cloud.label.size() != n) {
    throw InputError(fmt::format("{}: {} × {} cloud with {} points, {} intensities, {} labels", path.string(),
                                 cloud.width, cloud.height, cloud.points.size(), cloud.intensity.size(),
                                 cloud.label.size()));
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(fmt::format("{}: cannot write", path.string()));
  const auto& p = cloud.viewpoint.p_WB;
  const auto& q = cloud.viewpoint.q_WB;
  out << "# .PCD v0.7 - Point Cloud Data file format (written by pilesafe)\n"
      << "VERSION 0.7\nFIELDS " << kFields << "\nSIZE 4 4 4 4 4\nTYPE F F F F I\nCOUNT 1 1 1 1 1\n"
      << "WIDTH " << cloud.width << "\nHEIGHT " << cloud.height << "\n"
      << fmt::format("VIEWPOINT {} {} {} {} {} {} {}\n", p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z())
      << "POINTS " << n << "\nDATA binary\n";
  std::vector<char> data(n * kPointBytes);
  for (size_t i = 0; i < n; ++i) {
    char* at = data.data() + i * kPointBytes;
    std::memcpy(at, cloud.points[i].data(), 12);
    std::memcpy(at + 12, &cloud.intensity[i], 4);
    std::memcpy(at + 16, &cloud.label[i], 4);
  }
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) throw InputError(fmt::format("{}: write failed", path.string()));
}

PcdCloud ReadPcdFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  const auto fail = [&](const std::string& what) -> PcdCloud {
    throw InputError(fmt::format("{}: {}", path.string(), what));
  };
  PcdCloud cloud;
  std::string line;
  size_t points = 0;
  bool data = false;
  while (!data && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    s >> key;
    std::string rest;
    std::getline(s, rest);
    if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
    if (key == "FIELDS" && rest != kFields) return fail(fmt::format("fields \"{}\", expected \"{}\"", rest, kFields));
    if (key == "TYPE" && rest != "F F F F I") return fail(fmt::format("types \"{}\", expected \"F F F F I\"", rest));
    const auto count = [&]() -> std::uint32_t {
      std::istringstream v(rest);
      std::uint32_t value = 0;
      if (!(v >> value)) fail(fmt::format("{} \"{}\" is not a count", key, rest));
      return value;
    };
    if (key == "WIDTH") cloud.width = count();
    if (key == "HEIGHT") cloud.height = count();
    if (key == "POINTS") points = count();
    if (key == "VIEWPOINT") {
      std::istringstream v(rest);
      double w, x, y, z;
      if (!(v >> cloud.viewpoint.p_WB.x() >> cloud.viewpoint.p_WB.y() >> cloud.viewpoint.p_WB.z() >> w >> x >> y >> z)) {
        return fail(fmt::format("VIEWPOINT \"{}\" is not seven numbers", rest));
      }
      cloud.viewpoint.q_WB = Eigen::Quaterniond(w, x, y, z);
    }
    if (key == "DATA") {
      if (rest != "binary") return fail(fmt::format("DATA {}: only binary is read", rest));
      data = true;
    }
  }
  if (!data) return fail("no DATA line");
  if (points != static_cast<size_t>(cloud.width) * cloud.height) {
    return fail(fmt::format("{} points for {} × {}", points, cloud.width, cloud.height));
  }
  if (points > 100'000'000) return fail(fmt::format("{} points is absurd", points));
  std::vector<char> bytes(points * kPointBytes);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (static_cast<size_t>(in.gcount()) != bytes.size()) {
    return fail(fmt::format("truncated: {} of {} data bytes", in.gcount(), bytes.size()));
  }
  cloud.points.resize(points);
  cloud.intensity.resize(points);
  cloud.label.resize(points);
  for (size_t i = 0; i < points; ++i) {
    const char* at = bytes.data() + i * kPointBytes;
    std::memcpy(cloud.points[i].data(), at, 12);
    std::memcpy(&cloud.intensity[i], at + 12, 4);
    std::memcpy(&cloud.label[i], at + 16, 4);
  }
  return cloud;
}

}  // namespace pilesafe
