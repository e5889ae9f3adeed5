#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "builtin_interfaces/msg/Time.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/scene.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "pilesafe_msgs/msg/Candidates.h"
#include "pilesafe_msgs/msg/DetectedObjects.h"
#include "pilesafe_msgs/msg/RefinedObjects.h"
#include "pilesafe_msgs/msg/SupportGraph.h"

/// Between the DDS messages of idl/pilesafe_msgs and the core types. Every function that reads
/// a message throws InputError naming the scan and what is wrong; none trusts the sender.
namespace pilesafe::services {

using Clock = std::chrono::system_clock;

builtin_interfaces::msg::Time ToTime(Clock::time_point t);
Clock::time_point FromTime(const builtin_interfaces::msg::Time& t);

/// geometry_msgs of a vector (metres) and of a pose X_WB (position, quaternion x y z w).
geometry_msgs::msg::Point ToPoint(const Eigen::Vector3d& p);
geometry_msgs::msg::Vector3 ToVector3(const Eigen::Vector3d& v);
geometry_msgs::msg::Pose ToPoseMsg(const Pose& X_WB);

/// A pose in `frame_id` (a sensor's mounting in "world"), and back.
/// FromPoseStamped @throws InputError when it is not finite or its quaternion is not unit.
geometry_msgs::msg::PoseStamped ToPoseStamped(const Pose& X_FB, const std::string& frame_id, Clock::time_point stamp);
Pose FromPoseStamped(const geometry_msgs::msg::PoseStamped& message);

/// "scan 42": how messages about a scan name it.
std::string ScanName(std::uint64_t scan_id);

/// A string from the wire made safe to log: bytes outside printable ASCII (NUL, newlines,
/// escape sequences, invalid UTF-8) as \xNN, cut to `max_length` characters with "…".
std::string EscapeForLog(std::string_view text, std::size_t max_length = 300);

/// The stage status a message carries. @throws InputError for an unknown code.
StageStatus FromStatus(const pilesafe_msgs::msg::Status& status, const std::string& where);

/// The scene a detection describes. contact_tolerance and friction_max of 0 mean the defaults.
/// @throws InputError for an unknown shape kind or a non-finite tolerance; the scene rules
/// themselves (sizes, ids, quaternions) are checked by the pipeline's stages.
Scene SceneFromDetected(const pilesafe_msgs::msg::DetectedObjects& message);
Scene SceneFromRefined(const pilesafe_msgs::msg::RefinedObjects& message);

/// A detection message of `scene` (the simulated cell's sensor stand-in publishes these).
pilesafe_msgs::msg::DetectedObjects ToDetectedMsg(const Scene& scene, std::uint64_t scan_id, Clock::time_point stamp);

/// The refiner's output for the scan of `input`.
pilesafe_msgs::msg::RefinedObjects ToRefinedMsg(const pilesafe_msgs::msg::DetectedObjects& input,
                                                const RefineStageResult& result, const std::string& algorithm);

pilesafe_msgs::msg::SupportGraph ToGraphMsg(const SupportGraph& graph, const std_msgs::msg::Header& header,
                                            std::uint64_t scan_id);
/// @throws InputError when a contact or relation names an object the graph does not list.
SupportGraph GraphFromMsg(const pilesafe_msgs::msg::SupportGraph& message);

/// The candidates of `ranking`, each with its object's class, shape and pose from `graph`
/// (the graph the ranking was computed from; an empty graph for a status without ranking).
pilesafe_msgs::msg::Candidates ToCandidatesMsg(const CandidateRanking& ranking, const SupportGraph& graph,
                                               const std_msgs::msg::Header& header, std::uint64_t scan_id);

}  // namespace pilesafe::services
