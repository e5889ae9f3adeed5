#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

#include <spdlog/logger.h>

#include "core/pipeline/pipeline.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "services/common/dds_node.h"
#include "services/common/health_reporter.h"
#include "services/common/latest_input_worker.h"
#include "services/common/service_config.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace pilesafe::services {

/// support/graph → decision/candidates (reliable, transient-local, keep-last 1): the movable
/// objects ranked by expected cost, best first, for the scan the graph was computed from.
/// Each answer is also drawn on decision/markers (ToMarkersMsg, latched), in the same order.
///
/// Safety rules (docs/design.md, "DDS"):
/// - a graph whose scan is older than decision.max_age_s gives STALE_INPUT, one stamped more
///   than decision.max_future_s ahead of this clock INVALID_INPUT (and it is not adopted);
/// - a candidate is safe when its p_safe ≥ decision.p_safe_min; NO_SAFE_OBJECT when none is;
/// - a failure of the decision itself is INTERNAL_ERROR, never blamed on the input;
/// - a graph for a scan older than one already decided (by stamp, see ScanGate) is superseded:
///   logged and counted in health as STALE_INPUT, never published, so that the topic keeps
///   the newest decision;
/// - a non-OK graph status (INCONSISTENT_INPUT, INVALID_INPUT, ...) is relayed without a ranking;
/// - an unreadable graph gives INVALID_INPUT with the reason;
/// - a cell event saying a candidate of the latest ranking was removed (or its grasp failed),
///   naming that ranking's scan, replaces it with STALE_INPUT: the pile has changed. An event
///   that names another scan or an object the ranking does not list is logged, counted and
///   withdraws nothing.
/// - RESCAN_REQUESTED withdraws the latest ranking ("rescan requested"); scans stamped up to
///   the request's stamp are answered STALE_INPUT, and the next ranking is of a scan taken
///   after it.
/// - a ranking ages out: when its scan becomes older than decision.max_age_s before a newer
///   scan is decided (a sensor that stopped, a partitioned network), it is replaced with
///   STALE_INPUT. The age is kept on the steady clock from the moment the scan was admitted,
///   and on this system clock as well, so that a clock step shortens it but never lengthens it.
/// Destroy it before `node`.
class DecisionService {
 public:
  /// The decision stage it runs: RunDecisionStage, or a stand-in that fails on purpose (tests).
  using Stage = std::function<CandidateRanking(const SupportGraph&, const DecisionSettings&)>;

  DecisionService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger,
                  Stage stage = DefaultStage());
  const HealthReporter& health() const { return health_; }
  static Stage DefaultStage() {
    return
        [](const SupportGraph& graph, const DecisionSettings& settings) { return RunDecisionStage(graph, settings); };
  }

 private:
  void Process(pilesafe_msgs::msg::SupportGraph&& graph);
  void OnCellEvent(const pilesafe_msgs::msg::CellEvent& event);
  /// Publishes the answer and its drawing (ToMarkersMsg of `graph` and `ranking`).
  void Publish(pilesafe_msgs::msg::Candidates&& candidates, const SupportGraph& graph, const CandidateRanking& ranking);
  /// Replaces the latest ranking with STALE_INPUT and `reason`. @pre mutex_ held, last_ set.
  void Withdraw(const std::string& reason);
  /// The expiry thread: withdraws the ranking in force when its scan is older than max_age_.
  void Expire(std::stop_token stop);

  std::shared_ptr<spdlog::logger> logger_;
  HealthReporter health_;
  Writer<pilesafe_msgs::msg::CandidatesPubSubType> writer_;
  Writer<visualization_msgs::msg::MarkerArrayPubSubType> markers_;
  std::mutex mutex_;  // gate_, last_, decisions_, unmatched_events_, expiry: held briefly, never during a decision
  ScanGate gate_;
  std::chrono::duration<double> max_age_;
  /// The ranking in force (last_, OK or NO_SAFE_OBJECT) ages out at this steady time, or when its
  /// stamp is max_age_ old on the system clock; nullopt when no ranking is in force.
  std::optional<std::chrono::steady_clock::time_point> expires_;
  std::condition_variable_any expiry_changed_;
  std::chrono::system_clock::duration max_future_;
  std::optional<std::chrono::system_clock::time_point> rescan_after_;  ///< scans stamped up to here are stale
  DecisionSettings settings_;
  Stage stage_;
  std::optional<pilesafe_msgs::msg::Candidates> last_;
  std::uint64_t decisions_ = 0;
  std::uint64_t unmatched_events_ = 0;
  LatestInputWorker<pilesafe_msgs::msg::SupportGraph> worker_;
  std::jthread expiry_;
  std::unique_ptr<Subscription> events_;  // last: stop delivering first
  std::unique_ptr<Subscription> graphs_;
};

}  // namespace pilesafe::services
