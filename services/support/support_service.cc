#include "services/support/support_service.h"

#include <chrono>

#include "core/common/input_error.h"
#include "core/pipeline/pipeline.h"
#include "services/common/convert.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

SupportService::SupportService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger)
    : logger_(logger->clone(logger->name() + "/support")),
      health_(node, "support", std::chrono::duration<double>(config.health_period_s)),
      writer_(node.CreateWriter<msg::SupportGraphPubSubType>(topics::kGraph, profiles::kObjects)),
      worker_([this](Input&& input) { Process(std::move(input)); }) {
  if (config.support.input_refined) {
    objects_ = node.Subscribe<msg::RefinedObjectsPubSubType>(topics::kRefined, profiles::kObjects,
                                                             [this](msg::RefinedObjects&& input) {
                                                               health_.Received();
                                                               worker_.Push(Input(std::move(input)));
                                                             });
  } else {
    objects_ = node.Subscribe<msg::DetectedObjectsPubSubType>(topics::kDetected, profiles::kObjects,
                                                              [this](msg::DetectedObjects&& input) {
                                                                health_.Received();
                                                                worker_.Push(Input(std::move(input)));
                                                              });
  }
  cloud_ = node.Subscribe<sensor_msgs::msg::PointCloud2PubSubType>(
      topics::Points(config.support.reference_sensor), profiles::kSensorData,
      [this](sensor_msgs::msg::PointCloud2&& cloud) {
        std::lock_guard lock(cloud_mutex_);
        cloud_points_ = static_cast<std::uint64_t>(cloud.width()) * cloud.height();
      });
  health_.Ready();
}

std::uint64_t SupportService::latest_cloud_points() const {
  std::lock_guard lock(cloud_mutex_);
  return cloud_points_;
}

void SupportService::Process(Input&& input) {
  const auto start = std::chrono::steady_clock::now();
  const auto [scan_id, header] = std::visit([](const auto& m) { return std::pair(m.scan_id(), m.header()); }, input);
  const std::string scan = ScanName(scan_id);
  SupportGraph graph;
  try {
    if (const auto* refined = std::get_if<msg::RefinedObjects>(&input);
        refined != nullptr && refined->status().code() != msg::Status_Constants::OK) {
      graph.status = FromStatus(refined->status(), scan);  // relayed
      graph.reason = refined->status().reason();
    } else {
      const Scene scene = std::visit(
          [](const auto& m) {
            if constexpr (std::is_same_v<std::decay_t<decltype(m)>, msg::RefinedObjects>) return SceneFromRefined(m);
            else return SceneFromDetected(m);
          },
          input);
      graph = RunSupportStage(scene, scan);
    }
  } catch (const InputError& e) {
    graph = SupportGraph{};
    graph.status = StageStatus::kInvalid;
    graph.reason = e.what();
  } catch (const std::exception& e) {
    graph = SupportGraph{};
    graph.status = StageStatus::kInvalid;
    graph.reason = scan + ": internal error in the support analysis: " + e.what();
    logger_->error("{}", graph.reason);
  }
  writer_.Publish(ToGraphMsg(graph, header, scan_id));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const bool ok = graph.status == StageStatus::kOk;
  if (ok) {
    logger_->info("{}: {} objects, {} contacts, {} ACT, {} SUPP ({} direct), {:.1f} ms; latest cloud {} points", scan,
                  graph.ids.size(), graph.contacts.size(), graph.act.size(), graph.supp.size(),
                  std::count_if(graph.supp.begin(), graph.supp.end(), [](const auto& s) { return s.direct; }), ms,
                  latest_cloud_points());
  } else {
    logger_->warn("{}: {}: {}", scan, StageStatusName(graph.status), graph.reason);
  }
  health_.Answered(scan_id, ms, ok, ok ? std::string() : graph.reason);
}

}  // namespace pilesafe::services
