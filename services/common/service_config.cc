#include "services/common/service_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <google/protobuf/util/json_util.h>

#include "core/common/input_error.h"
#include "core/io/json_structure.h"
#include "core/io/scene_io.h"
#include "core/learn/icso_decider.h"
#include "proto/config.pb.h"

namespace pilesafe::services {

namespace config {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the config file", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void ParseJson(std::string_view json, std::string_view source, google::protobuf::Message* message) {
  CheckJsonStructure(json, source);
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(std::string(json), message, options);
  if (!status.ok()) throw InputError(fmt::format("{}: {}", source, status.message().as_string()));
}

DdsSettings Dds(const proto::DdsConfig& dds, std::string_view source, const std::string& base_dir) {
  if (dds.domain_id() > 230) {
    throw InputError(fmt::format("{}: dds.domain_id: {} is above 230", source, dds.domain_id()));
  }
  DdsSettings settings;
  settings.domain_id = dds.domain_id();
  settings.qos_file = dds.has_qos_file() ? dds.qos_file() : DefaultQosFile();
  if (std::filesystem::path(settings.qos_file).is_relative()) {
    settings.qos_file = (std::filesystem::path(base_dir) / settings.qos_file).string();
  }
  if (!std::filesystem::exists(settings.qos_file)) {
    throw InputError(fmt::format("{}: dds.qos_file: {} does not exist", source, settings.qos_file));
  }
  settings.participant_profile = dds.has_participant_profile() ? dds.participant_profile() : "pilesafe_cell";
  if (dds.has_security()) {
    const auto& security = dds.security();
    if (security.dir().empty() || security.identity().empty()) {
      throw InputError(fmt::format("{}: dds.security: needs both dir and identity", source));
    }
    if (!std::all_of(security.identity().begin(), security.identity().end(), [](char c) {
          return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_';
        })) {
      throw InputError(
          fmt::format("{}: dds.security.identity: \"{}\" is not a name of lower-case letters, digits "
                      "and _ (pilesafed, arm, operator, driver_kinect, ...)",
                      source, security.identity()));
    }
    std::filesystem::path dir = security.dir();
    if (dir.is_relative()) dir = std::filesystem::path(base_dir) / dir;
    settings.security = DdsSettings::Security{.dir = dir.string(), .identity = security.identity()};
    for (const auto& file : SecurityFiles(*settings.security).all()) {
      if (!std::filesystem::exists(file)) {
        throw InputError(
            fmt::format("{}: dds.security: {} does not exist (make it with "
                        "deploy/dds/security/make_identities.sh)",
                        source, file));
      }
    }
  }
  return settings;
}

void CheckHealthAndLogLevel(double health_period_s, const std::string& log_level, std::string_view source) {
  if (!(health_period_s > 0.0 && health_period_s <= 3600.0)) {
    throw InputError(fmt::format("{}: health_period_s: {} is not in (0, 3600] s", source, health_period_s));
  }
  static const char* kLevels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  if (std::find(std::begin(kLevels), std::end(kLevels), log_level) == std::end(kLevels)) {
    throw InputError(fmt::format("{}: log_level: \"{}\" is not one of trace, debug, info, warn, error, critical, off",
                                 source, log_level));
  }
}

}  // namespace config

ServiceConfig ParseServiceConfig(std::string_view json, std::string_view source, const std::string& base_dir) {
  proto::ServiceConfig p;
  config::ParseJson(json, source, &p);
  const auto fail = [&](std::string_view key, std::string_view problem) {
    throw InputError(fmt::format("{}: {}: {}", source, key, problem));
  };

  ServiceConfig c;
  c.dds = config::Dds(p.dds(), source, base_dir);
  if (p.has_health_period_s()) c.health_period_s = p.health_period_s();
  if (p.has_log_level()) c.log_level = p.log_level();
  config::CheckHealthAndLogLevel(c.health_period_s, c.log_level, source);

  const auto& r = p.refiner();
  if (r.has_enabled()) c.refiner.enabled = r.enabled();
  if (r.has_algorithm()) c.refiner.algorithm = r.algorithm();
  if (c.refiner.algorithm == "dls") {
    c.refiner.options.search.algorithm = RefineOptions::Algorithm::kDepthLimited;
  } else if (c.refiner.algorithm == "astar") {
    c.refiner.options.search.algorithm = RefineOptions::Algorithm::kAStar;
  } else {
    fail("refiner.algorithm", fmt::format("\"{}\" is not \"dls\" or \"astar\"", c.refiner.algorithm));
  }
  if (r.has_actions()) {
    if (const auto actions = ParseRefineActions(r.actions())) {
      c.refiner.options.search.actions = *actions;
    } else {
      fail("refiner.actions", fmt::format("\"{}\" is not \"escape\", \"deepest\" or \"every\"", r.actions()));
    }
  }
  if (r.has_heuristic_weight()) c.refiner.options.search.heuristic_weight = r.heuristic_weight();
  if (!(c.refiner.options.search.heuristic_weight > 0.0 && c.refiner.options.search.heuristic_weight <= 1e6)) {
    fail("refiner.heuristic_weight", "must be in (0, 1000000]");
  }
  if (r.has_max_nodes()) c.refiner.options.search.max_nodes = static_cast<int>(r.max_nodes());
  if (r.has_max_depth()) c.refiner.options.search.max_depth = static_cast<int>(r.max_depth());
  if (c.refiner.options.search.max_nodes < 1 || c.refiner.options.search.max_nodes > 10'000'000) {
    fail("refiner.max_nodes", "must be in [1, 10000000]");
  }
  if (c.refiner.options.search.max_depth < 1 || c.refiner.options.search.max_depth > 1'000'000) {
    fail("refiner.max_depth", "must be in [1, 1000000]");
  }
  c.refiner.options.search.max_seconds = r.has_max_seconds() ? r.max_seconds() : 5.0;
  if (!(c.refiner.options.search.max_seconds > 0.0 && c.refiner.options.search.max_seconds <= 3600.0)) {
    fail("refiner.max_seconds",
         fmt::format("{} is not within (0, 3600] seconds", c.refiner.options.search.max_seconds));
  }
  const std::uint32_t memory_mb = r.has_max_memory_mb() ? r.max_memory_mb() : 512;
  if (memory_mb < 1 || memory_mb > 65536)
    fail("refiner.max_memory_mb", fmt::format("{} is not within [1, 65536]", memory_mb));
  c.refiner.options.search.max_state_bytes = static_cast<std::size_t>(memory_mb) << 20;
  double bound_sigma = SettleOptions{}.bound_sigma;
  if (r.has_bound_sigma()) {
    bound_sigma = r.bound_sigma();
    if (!(bound_sigma >= 0.0 && bound_sigma <= 100.0)) {
      fail("refiner.bound_sigma", fmt::format("{} is not within [0, 100] standard deviations", bound_sigma));
    }
  }
  if (r.has_settle() && !r.settle()) {
    c.refiner.options.settle.reset();
  } else {
    c.refiner.options.settle->bound_sigma = bound_sigma;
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

  c.support.model = s.has_model() ? s.model() : DefaultModelFile().string();
  if (c.support.model == "none") {
    c.support.model.clear();
  } else {
    if (std::filesystem::path(c.support.model).is_relative()) {
      c.support.model = (std::filesystem::path(base_dir) / c.support.model).string();
    }
    if (!std::filesystem::exists(c.support.model)) {
      fail("support.model", fmt::format("{} does not exist (\"none\" switches ICSO off)", c.support.model));
    }
  }
  if (s.has_cloud_wait_s()) c.support.cloud_wait_s = s.cloud_wait_s();
  if (!(c.support.cloud_wait_s >= 0.0 && c.support.cloud_wait_s <= 60.0)) {
    fail("support.cloud_wait_s", "must be within [0, 60] seconds");
  }

  if (s.has_wall_friction()) c.support.wall_friction = s.wall_friction();

  const auto& d = p.decision();
  if (d.has_enabled()) c.decision.enabled = d.enabled();
  if (d.has_max_age_s()) c.decision.max_age_s = d.max_age_s();
  if (!(c.decision.max_age_s > 0.0 && std::isfinite(c.decision.max_age_s))) {
    fail("decision.max_age_s", fmt::format("{} is not a positive number of seconds", c.decision.max_age_s));
  }
  if (d.has_max_future_s()) c.decision.max_future_s = d.max_future_s();
  if (!(c.decision.max_future_s >= 0.0 && c.decision.max_future_s <= 3600.0)) {
    fail("decision.max_future_s", fmt::format("{} is not within [0, 3600] seconds", c.decision.max_future_s));
  }
  if (d.has_p_safe_min()) c.decision.p_safe_min = d.p_safe_min();
  if (!(c.decision.p_safe_min >= 0.0 && c.decision.p_safe_min <= 1.0)) {
    fail("decision.p_safe_min", fmt::format("{} is not a probability within [0, 1]", c.decision.p_safe_min));
  }
  if (d.has_time_budget_s()) {
    c.decision.time_budget_s = d.time_budget_s();
    if (!(c.decision.time_budget_s > 0.0 && c.decision.time_budget_s <= 3600.0)) {
      fail("decision.time_budget_s", fmt::format("{} is not within (0, 3600] seconds", c.decision.time_budget_s));
    }
  }
  if (d.has_samples_min()) {
    if (d.samples_min() < 1 || d.samples_min() > 100000) {
      fail("decision.samples_min", fmt::format("{} is not within [1, 100000]", d.samples_min()));
    }
    c.decision.samples_min = static_cast<int>(d.samples_min());
  }
  const auto& t = p.detector();
  if (t.has_enabled()) c.detector.enabled = t.enabled();
  if (t.has_sensor()) c.detector.sensor = t.sensor();
  if (std::find(std::begin(kSensors), std::end(kSensors), c.detector.sensor) == std::end(kSensors)) {
    fail("detector.sensor",
         fmt::format("\"{}\" is not one of kinect, sr4000, fotonic, sick_lms200", c.detector.sensor));
  }
  const auto resolve = [&](const std::string& file) {
    return std::filesystem::path(file).is_relative() ? std::filesystem::path(base_dir) / file
                                                     : std::filesystem::path(file);
  };
  if (t.has_catalogue()) {
    try {
      c.detector.catalogue = ReadCatalogueFile(resolve(t.catalogue()));
    } catch (const InputError& e) {
      fail("detector.catalogue", e.what());
    }
  }
  if (t.has_container()) {
    c.detector.container.clear();
    try {
      for (auto& object : ReadScene(resolve(t.container())).objects) {
        if (object.is_static) c.detector.container.push_back(std::move(object));
      }
    } catch (const InputError& e) {
      fail("detector.container", e.what());
    }
    if (c.detector.container.empty()) fail("detector.container", "the scene has no static objects");
  }
  return c;
}

ServiceConfig LoadServiceConfig(const std::string& path) {
  const std::string text = config::ReadFile(path);
  return ParseServiceConfig(text, path, std::filesystem::absolute(path).parent_path().string());
}

}  // namespace pilesafe::services
