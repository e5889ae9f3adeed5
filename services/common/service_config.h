#pragma once

#include <string>
#include <string_view>

#include <vector>

#include "core/detect/detector.h"
#include "core/pipeline/pipeline.h"
#include "core/scene/container.h"
#include "services/common/dds_node.h"

namespace google::protobuf {
class Message;
}
namespace pilesafe::proto {
class DdsConfig;
}

namespace pilesafe::services {

/// What every pilesafe process config (services, drivers) shares. Each throws InputError
/// whose message starts with `source` and names the key.
namespace config {
/// The text of a config file.
std::string ReadFile(const std::string& path);
/// JSON into a Protobuf message of idl/proto/config.proto; unknown keys are an error.
void ParseJson(std::string_view json, std::string_view source, google::protobuf::Message* message);
/// The "dds" section: domain ≤ 230, qos_file (relative to `base_dir`; default
/// DefaultQosFile()) must exist, participant_profile (default "pilesafe_cell").
DdsSettings Dds(const proto::DdsConfig& dds, std::string_view source, const std::string& base_dir);
/// "health_period_s" in (0, 3600] s and "log_level" a spdlog level name.
void CheckHealthAndLogLevel(double health_period_s, const std::string& log_level, std::string_view source);
}  // namespace config

/// A service's configuration (the schema with every key and default is
/// idl/proto/config.proto; the cell's in deploy/config/, installed in /etc/pilesafe). SI units.
struct ServiceConfig {
  DdsSettings dds;
  double health_period_s = 1.0;
  std::string log_level = "info";
  struct Refiner {
    bool enabled = true;
    std::string algorithm = "astar";  ///< "astar" or "dls"
    RefineStageOptions options;       ///< the search, and the settle (none: refiner.settle false)
  } refiner;
  struct Support {
    bool enabled = true;
    bool input_refined = true;  ///< false: read objects/detected (refinement switched off)
    std::string reference_sensor = "kinect";
    std::string model;          ///< ICSO classifier file; empty: none (incomplete detections refused)
    double cloud_wait_s = 1.0;  ///< an incomplete detection waits this long for its scan's cloud
    bool wall_friction = true;  ///< CsoSettings::wall_friction
  } support;
  struct Decision {
    bool enabled = true;
    double max_age_s = 10.0;
    double max_future_s = 1.0;
    double p_safe_min = DecisionSettings::kDefaultPSafeMin;
    double time_budget_s = 2.0;  ///< DecisionSettings::time_budget
    int samples_min = 16;        ///< CsoSettings::samples_min (the support analysis samples)
  } decision;
  struct Detector {
    bool enabled = false;  ///< pilesafed only
    std::string sensor = "kinect";
    std::vector<Shape> catalogue = DefaultCatalogue();
    std::vector<SceneObject> container = Container::Walls();  ///< static objects, in W
  } detector;
};

/// Reads a JSON config. A relative qos_file is relative to the config file's folder.
/// @throws InputError naming the file and the key (unknown keys included) that is wrong.
ServiceConfig LoadServiceConfig(const std::string& path);

/// The same from text; `source` names it in messages, `base_dir` resolves relative paths.
ServiceConfig ParseServiceConfig(std::string_view json, std::string_view source, const std::string& base_dir);

}  // namespace pilesafe::services
