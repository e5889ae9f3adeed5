#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pilesafe::services {

/// A capture (pilesafe record) as an MCAP file of the ros2 profile (docs/capture.md, "MCAP"),
/// which Foxglove and rosbag2 open: one channel per recorded topic, named as ROS 2 names it
/// ("/pilesafe/objects/detected"), with the type's ros2msg schema, message encoding "cdr" and
/// the topic's QoS as offered_qos_profiles; one message per sample, its CDR bytes (with their
/// encapsulation) untouched, logged and published at its receive time.
struct McapExportResult {
  std::uint64_t messages = 0;
  std::vector<std::string> topics;  ///< the channels written, as ROS 2 names them
  std::string damage;               ///< with salvage: why reading the capture stopped early
};

/// @throws InputError when the capture cannot be read (unless salvaging) or a type's .msg
/// definition is missing; std::runtime_error when the output cannot be written.
McapExportResult ExportMcap(const std::filesystem::path& capture, const std::filesystem::path& output,
                            bool salvage = false);

/// "pilesafe_msgs::msg::dds_::Candidates_" → "pilesafe_msgs/msg/Candidates".
/// @throws InputError for a name not of that form.
std::string Ros2TypeName(std::string_view dds_type_name);

/// The ros2msg schema of a ROS 2 type ("pkg/msg/Type"): its .msg text, then each type it uses,
/// depth first and once each, after a line of 80 '=' and a line "MSG: pkg/Type" (the MCAP
/// registry's ros2msg data format). The .msg twins are read from the data folder's idl/.
/// @throws InputError naming the type whose .msg file cannot be read.
std::string Ros2MsgSchema(std::string_view type);

}  // namespace pilesafe::services
