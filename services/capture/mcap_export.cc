#include "services/capture/mcap_export.h"

#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "core/common/data_dir.h"
#include "core/common/input_error.h"
#include "core/io/mcap_writer.h"
#include "services/capture/capture.h"

namespace pilesafe::services {
namespace {

std::string ReadMsg(const std::string& package, const std::string& name) {
  const std::filesystem::path path = DataDir() / "idl" / package / "msg" / (name + ".msg");
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read the .msg definition {}", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The types a .msg text's fields name ("pkg/Type"; a bare "Type" is of `package`).
std::vector<std::string> FieldTypes(const std::string& text, const std::string& package) {
  static const std::set<std::string> kPrimitives = {"bool",   "byte",  "char",   "float32", "float64",
                                                    "int8",   "uint8", "int16",  "uint16",  "int32",
                                                    "uint32", "int64", "uint64", "string",  "wstring"};
  std::vector<std::string> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line.substr(0, line.find('#')));
    std::string type, name;
    if (!(words >> type >> name) || name.find('=') != std::string::npos) continue;  // blank, or a constant
    type = type.substr(0, type.find_first_of("[<"));                                // arrays, bounded strings
    if (kPrimitives.contains(type)) continue;
    out.push_back(type.find('/') == std::string::npos ? package + "/" + type : type);
  }
  return out;
}

// The offered QoS of a pilesafe profile (deploy/dds/pilesafe_qos.xml) as rosbag2 writes it:
// rmw's enums (history 1 keep last; reliability 1 reliable, 2 best effort; durability
// 1 transient local, 2 volatile; liveliness 1 automatic) and infinite durations.
std::string OfferedQos(const std::string& profile) {
  struct Qos {
    int depth, reliability, durability;
  };
  static const std::map<std::string, Qos> kProfiles = {{"sensor_data", {2, 2, 2}},
                                                       {"latched", {1, 1, 1}},
                                                       {"objects", {10, 1, 2}},
                                                       {"candidates", {1, 1, 1}},
                                                       {"health", {1, 2, 2}}};
  const auto it = kProfiles.find(profile);
  const Qos q = it != kProfiles.end() ? it->second : Qos{10, 1, 2};
  constexpr const char* kInfinite = "\n    sec: 2147483647\n    nsec: 4294967295";
  return fmt::format(
      "- history: 1\n  depth: {}\n  reliability: {}\n  durability: {}\n  deadline:{}\n  lifespan:{}\n"
      "  liveliness: 1\n  liveliness_lease_duration:{}\n  avoid_ros_namespace_conventions: false\n",
      q.depth, q.reliability, q.durability, kInfinite, kInfinite, kInfinite);
}

}  // namespace

std::string Ros2TypeName(std::string_view dds) {
  // package::msg::dds_::Type_
  const auto first = dds.find("::msg::dds_::");
  if (first == std::string_view::npos || !dds.ends_with('_') || first == 0) {
    throw InputError(fmt::format("\"{}\" is not a ROS 2 DDS type name (package::msg::dds_::Type_)", dds));
  }
  const std::string_view type = dds.substr(first + 13, dds.size() - first - 14);
  return fmt::format("{}/msg/{}", dds.substr(0, first), type);
}

std::string Ros2MsgSchema(std::string_view type) {
  const auto slash = type.find("/msg/");
  if (slash == std::string_view::npos) throw InputError(fmt::format("\"{}\" is not a ROS 2 type (pkg/msg/Type)", type));
  const std::string package(type.substr(0, slash)), name(type.substr(slash + 5));
  const std::string top = ReadMsg(package, name);
  std::string out = top;
  std::set<std::string> written = {package + "/" + name};
  const std::function<void(const std::string&, const std::string&)> add = [&](const std::string& text,
                                                                              const std::string& in_package) {
    for (const std::string& dependency : FieldTypes(text, in_package)) {
      if (!written.insert(dependency).second) continue;
      const auto cut = dependency.find('/');
      const std::string dep_package = dependency.substr(0, cut), dep_name = dependency.substr(cut + 1);
      const std::string dep_text = ReadMsg(dep_package, dep_name);
      out += fmt::format("{}\n{}\nMSG: {}\n{}", out.ends_with('\n') ? "" : "\n", std::string(80, '='), dependency,
                         dep_text);
      add(dep_text, dep_package);
    }
  };
  add(top, package);
  return out;
}

McapExportResult ExportMcap(const std::filesystem::path& capture, const std::filesystem::path& output, bool salvage) {
  CaptureReader reader(capture, salvage);
  std::ofstream out(output, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the MCAP file", output.string()));
  McapWriter writer(out, "ros2", "pilesafe");
  McapExportResult result;
  std::map<std::string, std::uint16_t> schemas;  // by ROS 2 type name
  std::vector<std::uint16_t> channels;           // by capture topic index
  std::vector<std::uint32_t> sequence;
  for (const CaptureTopic& topic : reader.topics()) {
    const std::string type = Ros2TypeName(topic.type_name);
    auto [it, added] = schemas.try_emplace(type, 0);
    if (added) it->second = writer.AddSchema(type, "ros2msg", Ros2MsgSchema(type));
    const std::string name = topic.name.starts_with("rt/") ? topic.name.substr(2) : "/" + topic.name;
    channels.push_back(
        writer.AddChannel(it->second, name, "cdr", {{"offered_qos_profiles", OfferedQos(topic.profile)}}));
    sequence.push_back(0);
    result.topics.push_back(name);
  }
  CapturedSample sample;
  while (reader.Next(&sample)) {
    const auto t = static_cast<std::uint64_t>(sample.receive_time_ns);
    const auto k = static_cast<size_t>(sample.topic);
    writer.AddMessage(channels[k], ++sequence[k], t, t, sample.sample.bytes);
  }
  writer.Finish();
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the MCAP file", output.string()));
  result.messages = writer.messages();
  result.damage = reader.damage();
  return result;
}

}  // namespace pilesafe::services
