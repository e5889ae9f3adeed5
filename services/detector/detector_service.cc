#include "services/detector/detector_service.h"

#include <chrono>

#include "core/common/input_error.h"
#include "core/detect/detector.h"
#include "core/detect/sensor_noise.h"
#include "services/common/convert.h"
#include "services/common/point_cloud.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

namespace {
DetectorSettings SettingsFor(const ServiceConfig::Detector& config) {
  DetectorSettings settings;
  settings.catalogue = config.catalogue;
  UseSensorNoise(SensorByName(config.sensor), settings);
  return settings;
}
}  // namespace

DetectorService::DetectorService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger)
    : logger_(logger->clone(logger->name() + "/detector")),
      config_(config.detector),
      settings_(SettingsFor(config.detector)),
      health_(node, "detector", std::chrono::duration<double>(config.health_period_s)),
      writer_(node.CreateWriter<msg::DetectedObjectsPubSubType>(topics::kDetected, profiles::kObjects)),
      worker_([this](sensor_msgs::msg::PointCloud2&& cloud) { Process(std::move(cloud)); }) {
  mounting_subscription_ = node.Subscribe<geometry_msgs::msg::PoseStampedPubSubType>(
      topics::Mounting(config_.sensor), profiles::kLatched, [this](geometry_msgs::msg::PoseStamped&& message) {
        try {
          const Pose X_WS = FromPoseStamped(message);
          std::lock_guard lock(mounting_mutex_);
          mounting_ = X_WS;
        } catch (const InputError& e) {
          logger_->warn("{} mounting refused: {}", config_.sensor, EscapeForLog(e.what()));
        }
      });
  cloud_subscription_ = node.Subscribe<sensor_msgs::msg::PointCloud2PubSubType>(
      topics::Points(config_.sensor), profiles::kSensorData, [this](sensor_msgs::msg::PointCloud2&& cloud) {
        health_.Received();
        worker_.Push(std::move(cloud));
      });
  logger_->info("detecting in {} clouds ({}), {} catalogue entries, {} container parts", config_.sensor,
                topics::Points(config_.sensor), settings_.catalogue.size(), config_.container.size());
  health_.Ready();
}

void DetectorService::Process(sensor_msgs::msg::PointCloud2&& cloud) {
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t scan_id = next_scan_id_;
  health_.Working(scan_id);
  const auto refuse = [&](const std::string& reason) {
    logger_->warn("{} cloud refused: {}", config_.sensor, EscapeForLog(reason));
    health_.Answered(scan_id, 0.0, false, reason);
  };
  std::optional<Pose> X_WS;
  {
    std::lock_guard lock(mounting_mutex_);
    X_WS = mounting_;
  }
  if (!X_WS) {
    refuse("no mounting pose received on " + topics::Mounting(config_.sensor));
    return;
  }
  DetectionResult result;
  try {
    std::vector<Eigen::Vector3f> points_S;
    for (const auto& p : FromPointCloud2(cloud)) points_S.push_back(p.head<3>());
    const WorldCloud world =
        CloudToWorld(points_S, static_cast<int>(cloud.width()), static_cast<int>(cloud.height()), *X_WS);
    result = DetectObjects(world, config_.container, settings_);
  } catch (const InputError& e) {
    refuse(e.what());
    return;
  } catch (const std::exception& e) {
    logger_->error("{} cloud: internal error while detecting: {}", config_.sensor, EscapeForLog(e.what()));
    health_.Answered(scan_id, 0.0, false, e.what());
    return;
  }
  ++next_scan_id_;
  Scene scene;
  scene.complete = false;  // only what is seen is detected
  scene.objects = config_.container;
  for (size_t i = 0; i < result.objects.size(); ++i) {
    scene.objects.push_back(ToSceneObject(result.objects[i], "D" + std::to_string(i)));
  }
  writer_.Publish(ToDetectedMsg(scene, scan_id, FromTime(cloud.header().stamp())));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  logger_->info("{}: {} objects in {} cloud of {} returns ({} inside the container), {:.0f} ms", ScanName(scan_id),
                result.objects.size(), config_.sensor, result.returns, result.kept, ms);
  health_.Answered(scan_id, ms, true, std::string());
}

}  // namespace pilesafe::services
