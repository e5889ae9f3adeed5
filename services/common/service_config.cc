#include "services/common/service_config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>

#include "core/common/input_error.h"
#include "proto/config.pb.h"

namespace pilesafe::services {

ServiceConfig ParseServiceConfig(std::string_view json, std::string_view source, const std::string& base_dir) {
  proto::ServiceConfig p;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(std::string(json), &p, options);
  if (!status.ok()) throw InputError(fmt::format("{}: {}", source, status.message().as_string()));
  const auto fail = [&](std::string_view key, std::string_view problem) {
    throw InputError(fmt::format("{}: {}: {}", source, key, problem));
  };

  ServiceConfig c;
  if (p.dds().domain_id() > 230) fail("dds.domain_id", fmt::format("{} is above 230", p.dds().domain_id()));
  c.dds.domain_id = p.dds().domain_id();
  c.dds.qos_file = p.dds().has_qos_file() ? p.dds().qos_file() : DefaultQosFile();
  if (std::filesystem::path(c.dds.qos_file).is_relative()) {
    c.dds.qos_file = (std::filesystem::path(base_dir) / c.dds.qos_file).string();
  }
  if (!std::filesystem::exists(c.dds.qos_file)) fail("dds.qos_file", fmt::format("{} does not exist", c.dds.qos_file));
  c.dds.participant_profile = p.dds().has_participant_profile() ? p.dds().participant_profile() : "pilesafe_cell";

  if (p.has_health_period_s()) c.health_period_s = p.health_period_s();
  if (!(c.health_period_s > 0.0 && c.health_period_s <= 3600.0)) {
    fail("health_period_s", fmt::format("{} is not in (0, 3600] s", c.health_period_s));
  }
  if (p.has_log_level()) c.log_level = p.log_level();
  static const char* kLevels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  if (std::find(std::begin(kLevels), std::end(kLevels), c.log_level) == std::end(kLevels)) {
    fail("log_level", fmt::format("\"{}\" is not one of trace, debug, info, warn, error, critical, off", c.log_level));
  }

  const auto& r = p.refiner();
  if (r.has_enabled()) c.refiner.enabled = r.enabled();
  if (r.has_algorithm()) c.refiner.algorithm = r.algorithm();
  if (c.refiner.algorithm == "dls") {
    c.refiner.options.algorithm = RefineOptions::Algorithm::kDepthLimited;
  } else if (c.refiner.algorithm == "astar") {
    c.refiner.options.algorithm = RefineOptions::Algorithm::kAStar;
  } else {
    fail("refiner.algorithm", fmt::format("\"{}\" is not \"dls\" or \"astar\"", c.refiner.algorithm));
  }
  if (r.has_max_nodes()) c.refiner.options.max_nodes = static_cast<int>(r.max_nodes());
  if (r.has_max_depth()) c.refiner.options.max_depth = static_cast<int>(r.max_depth());
  if (c.refiner.options.max_nodes < 1 || c.refiner.options.max_nodes > 10'000'000) {
    fail("refiner.max_nodes", "must be in [1, 10000000]");
  }
  if (c.refiner.options.max_depth < 1 || c.refiner.options.max_depth > 1'000'000) {
    fail("refiner.max_depth", "must be in [1, 1000000]");
  }

  const auto& s = p.support();
  if (s.has_enabled()) c.support.enabled = s.enabled();
  if (s.has_input()) {
    if (s.input() != "refined" && s.input() != "detected") {
      fail("support.input", fmt::format("\"{}\" is not \"refined\" or \"detected\"", s.input()));
    }
    c.support.input_refined = s.input() == "refined";
  }
  if (s.has_reference_sensor()) c.support.reference_sensor = s.reference_sensor();
  static const char* kSensors[] = {"kinect", "sr4000", "fotonic", "sick_lms200"};
  if (std::find(std::begin(kSensors), std::end(kSensors), c.support.reference_sensor) == std::end(kSensors)) {
    fail("support.reference_sensor",
         fmt::format("\"{}\" is not one of kinect, sr4000, fotonic, sick_lms200", c.support.reference_sensor));
  }

  const auto& d = p.decision();
  if (d.has_enabled()) c.decision.enabled = d.enabled();
  if (d.has_max_age_s()) c.decision.max_age_s = d.max_age_s();
  if (!(c.decision.max_age_s > 0.0 && std::isfinite(c.decision.max_age_s))) {
    fail("decision.max_age_s", fmt::format("{} is not a positive number of seconds", c.decision.max_age_s));
  }
  return c;
}

ServiceConfig LoadServiceConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the config file", path));
  std::stringstream text;
  text << in.rdbuf();
  const auto dir = std::filesystem::absolute(path).parent_path().string();
  return ParseServiceConfig(text.str(), path, dir);
}

}  // namespace pilesafe::services
