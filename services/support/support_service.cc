#include "services/support/support_service.h"

#include <chrono>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/pipeline/pipeline.h"
#include "core/sensor/sensor_model.h"
#include "services/common/convert.h"
#include "services/common/point_cloud.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

SupportService::SupportService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger)
    : logger_(logger->clone(logger->name() + "/support")),
      health_(node, "support", std::chrono::duration<double>(config.health_period_s)),
      writer_(node.CreateWriter<msg::SupportGraphPubSubType>(topics::kGraph, profiles::kObjects)),
      reference_sensor_(config.support.reference_sensor),
      cloud_wait_(config.support.cloud_wait_s),
      cso_{.wall_friction = config.support.wall_friction,
           .samples_min = config.decision.samples_min,
           .time_budget = std::chrono::duration<double>(config.decision.time_budget_s) / 2,
           .refine = {.settle = config.refiner.options.settle ? std::optional(SampleSettleOptions()) : std::nullopt}},
      worker_([this](Input&& input) { Process(std::move(input)); }) {
  if (cso_.refine.settle) cso_.refine.settle->bound_sigma = config.refiner.options.settle->bound_sigma;
  if (!config.support.model.empty()) {
    classifier_ = SupportClassifier::Load(config.support.model);
    logger_->info("ICSO classifier {}: {}", config.support.model, classifier_->description());
  } else {
    logger_->warn("no ICSO classifier configured (support.model \"none\"): incomplete detections will be refused");
  }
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
      [this](sensor_msgs::msg::PointCloud2&& message) {
        // Kept as received: decoded only if an incomplete detection of its scan comes.
        Cloud cloud{FromTime(message.header().stamp()), std::move(message)};
        {
          std::lock_guard lock(cloud_mutex_);
          clouds_.push_back(std::move(cloud));
          while (clouds_.size() > 3) clouds_.pop_front();
        }
        cloud_arrived_.notify_all();
      });
  mounting_subscription_ = node.Subscribe<geometry_msgs::msg::PoseStampedPubSubType>(
      topics::Mounting(config.support.reference_sensor), profiles::kLatched,
      [this](geometry_msgs::msg::PoseStamped&& message) {
        Pose X_WS;
        try {
          X_WS = FromPoseStamped(message);
        } catch (const InputError& e) {
          logger_->warn("{} mounting refused: {}", reference_sensor_, e.what());
          return;
        }
        std::lock_guard lock(cloud_mutex_);
        mounting_ = X_WS;
      });
  health_.Ready();
}

bool SupportService::has_mounting() const {
  std::lock_guard lock(cloud_mutex_);
  return mounting_.has_value();
}

std::uint64_t SupportService::latest_cloud_points() const {
  std::lock_guard lock(cloud_mutex_);
  return clouds_.empty() ? 0
                         : static_cast<std::uint64_t>(clouds_.back().message.width()) * clouds_.back().message.height();
}

std::variant<std::vector<Eigen::Vector3f>, std::string> SupportService::CloudFor(Clock::time_point stamp) {
  constexpr auto kNear = std::chrono::milliseconds(500);
  std::unique_lock lock(cloud_mutex_);
  const auto find = [&]() -> const Cloud* {
    const Cloud* near = nullptr;
    for (const auto& c : clouds_) {
      if (c.stamp == stamp) return &c;
      if (c.stamp - stamp < kNear && stamp - c.stamp < kNear) near = &c;
    }
    return near;
  };
  const Cloud* cloud = nullptr;
  cloud_arrived_.wait_for(lock, cloud_wait_, [&] { return (cloud = find()) != nullptr && cloud->stamp == stamp; });
  if (cloud == nullptr) cloud = find();
  if (cloud == nullptr)
    return fmt::format("no {} point cloud within 0.5 s of the detection's stamp", reference_sensor_);
  if (!mounting_)
    return fmt::format("no mounting pose received for {} ({})", reference_sensor_, topics::Mounting(reference_sensor_));
  std::vector<Eigen::Vector3f> points_W;
  try {
    std::vector<Eigen::Vector3f> points_S;
    for (const auto& p : FromPointCloud2(cloud->message)) points_S.push_back(p.head<3>());
    points_W = ScanPointsInWorld(points_S, *mounting_);
  } catch (const InputError& e) {
    return fmt::format("the {} cloud cannot be read: {}", reference_sensor_, e.what());
  }
  return points_W;
}

void SupportService::Process(Input&& input) {
  const auto start = std::chrono::steady_clock::now();
  const auto [scan_id, header] = std::visit([](const auto& m) { return std::pair(m.scan_id(), m.header()); }, input);
  const std::string scan = ScanName(scan_id);
  health_.Working(scan_id);
  SupportGraph graph;
  try {
    if (const auto* refined = std::get_if<msg::RefinedObjects>(&input);
        refined != nullptr && refined->status().code() != msg::Status_Constants::OK) {
      graph.status = FromStatus(refined->status(), scan);  // relayed
      graph.reason = refined->status().reason();
    } else {
      const Scene scene = std::visit(
          [](const auto& m) {
            if constexpr (std::is_same_v<std::decay_t<decltype(m)>, msg::RefinedObjects>)
              return SceneFromRefined(m);
            else
              return SceneFromDetected(m);
          },
          input);
      CsoSettings cso = cso_;
      cso.seed = scan_id;  // the same scan draws the same poses
      if (scene.complete) {
        graph = RunSupportStage(scene, scan, {}, cso);
      } else if (!classifier_) {
        graph = RunSupportStage(scene, scan);  // says that no classifier is configured
      } else {
        auto cloud = CloudFor(FromTime(header.stamp()));
        if (const auto* missing = std::get_if<std::string>(&cloud)) {
          graph.mode = AnalysisMode::kIcso;
          graph.status = StageStatus::kInvalid;
          graph.reason = fmt::format("{}: incomplete detection: {}", scan, *missing);
        } else {
          const auto& points_W = std::get<std::vector<Eigen::Vector3f>>(cloud);
          graph = RunSupportStage(scene, scan, {&*classifier_, &points_W}, cso);
        }
      }
    }
  } catch (const InputError& e) {
    graph = SupportGraph{};
    graph.status = StageStatus::kInvalid;
    graph.reason = e.what();
  } catch (const std::exception& e) {
    graph = SupportGraph{};
    graph.status = StageStatus::kInternal;
    graph.reason = scan + ": internal error in the support analysis: " + e.what();
    logger_->error("{}", EscapeForLog(graph.reason));
  }
  writer_.Publish(ToGraphMsg(graph, header, scan_id));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const bool ok = graph.status == StageStatus::kOk;
  if (ok && graph.mode == AnalysisMode::kIcso) {
    logger_->info("{}: incomplete detection, {} objects, {} support probabilities from the {} cloud, {:.1f} ms", scan,
                  graph.ids.size(), graph.supp.size(), reference_sensor_, ms);
  } else if (ok) {
    logger_->info("{}: {} objects, {} contacts, {} ACT, {} SUPP ({} direct), {:.1f} ms; latest cloud {} points", scan,
                  graph.ids.size(), graph.contacts.size(), graph.act.size(), graph.supp.size(),
                  std::count_if(graph.supp.begin(), graph.supp.end(), [](const auto& s) { return s.direct; }), ms,
                  latest_cloud_points());
  } else {
    logger_->warn("{}: {}: {}", scan, StageStatusName(graph.status), EscapeForLog(graph.reason));
  }
  health_.Answered(scan_id, ms, ok, ok ? std::string() : graph.reason);
}

}  // namespace pilesafe::services
