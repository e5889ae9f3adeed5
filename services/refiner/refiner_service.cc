#include "services/refiner/refiner_service.h"

#include <chrono>

#include "core/common/input_error.h"
#include "core/pipeline/pipeline.h"
#include "services/common/convert.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

RefinerService::RefinerService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger)
    : logger_(logger->clone(logger->name() + "/refiner")),
      config_(config.refiner),
      health_(node, "refiner", std::chrono::duration<double>(config.health_period_s)),
      writer_(node.CreateWriter<msg::RefinedObjectsPubSubType>(topics::kRefined, profiles::kObjects)),
      worker_([this](msg::DetectedObjects&& input) { Process(std::move(input)); }),
      subscription_(node.Subscribe<msg::DetectedObjectsPubSubType>(topics::kDetected, profiles::kObjects,
                                                                   [this](msg::DetectedObjects&& input) {
                                                                     health_.Received();
                                                                     worker_.Push(std::move(input));
                                                                   })) {
  health_.Ready();
}

void RefinerService::Process(msg::DetectedObjects&& input) {
  const auto start = std::chrono::steady_clock::now();
  const std::string scan = ScanName(input.scan_id());
  health_.Working(input.scan_id());
  RefineStageResult result;
  try {
    result = RunRefineStage(SceneFromDetected(input), config_.options, scan);
  } catch (const InputError& e) {
    result.status = StageStatus::kInvalid;
    result.reason = e.what();
  } catch (const std::exception& e) {
    result.status = StageStatus::kInternal;
    result.reason = scan + ": internal error while refining: " + e.what();
    logger_->error("{}", EscapeForLog(result.reason));
  }
  writer_.Publish(ToRefinedMsg(input, result, config_.algorithm));
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const bool ok = result.status == StageStatus::kOk;
  if (ok) {
    logger_->info("{}: {} objects refined with {}: {}, {} nodes, total depth {:.4f} → {:.4f} m, {:.1f} ms", scan,
                  input.objects().size(), config_.algorithm,
                  result.result.success ? "resolved" : RefineLimitText(result.result.stopped_by), result.result.nodes,
                  result.result.initial_total_dop, result.result.final_total_dop, ms);
  } else {
    logger_->warn("{}: {}: {}", scan, StageStatusName(result.status), EscapeForLog(result.reason));
  }
  health_.Answered(input.scan_id(), ms, ok, ok ? std::string() : result.reason);
}

}  // namespace pilesafe::services
