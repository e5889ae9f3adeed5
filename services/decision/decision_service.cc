#include "services/decision/decision_service.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "services/common/convert.h"
#include "services/common/markers.h"

namespace pilesafe::services {

namespace msg = pilesafe_msgs::msg;

DecisionService::DecisionService(DdsNode& node, const ServiceConfig& config, std::shared_ptr<spdlog::logger> logger,
                                 Stage stage)
    : logger_(logger->clone(logger->name() + "/decision")),
      health_(node, "decision", std::chrono::duration<double>(config.health_period_s)),
      writer_(node.CreateWriter<msg::CandidatesPubSubType>(topics::kCandidates, profiles::kCandidates)),
      markers_(node.CreateWriter<visualization_msgs::msg::MarkerArrayPubSubType>(topics::kMarkers, profiles::kLatched)),
      gate_(std::chrono::duration<double>(config.decision.max_age_s),
            std::chrono::duration<double>(config.decision.max_future_s)),
      max_age_(config.decision.max_age_s),
      max_future_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.decision.max_future_s))),
      settings_{.p_safe_min = config.decision.p_safe_min,
                .time_budget = std::chrono::duration<double>(config.decision.time_budget_s)},
      stage_(std::move(stage)),
      worker_([this](msg::SupportGraph&& graph) { Process(std::move(graph)); }),
      expiry_([this](std::stop_token stop) { Expire(stop); }),
      events_(node.Subscribe<msg::CellEventPubSubType>(topics::kCellEvents, profiles::kObjects,
                                                       [this](msg::CellEvent&& event) { OnCellEvent(event); })),
      graphs_(node.Subscribe<msg::SupportGraphPubSubType>(topics::kGraph, profiles::kObjects,
                                                          [this](msg::SupportGraph&& graph) {
                                                            health_.Received();
                                                            worker_.Push(std::move(graph));
                                                          })) {
  health_.Ready();
}

void DecisionService::Publish(msg::Candidates&& candidates, const SupportGraph& graph,
                              const CandidateRanking& ranking) {
  const visualization_msgs::msg::MarkerArray drawing = ToMarkersMsg(graph, ranking, candidates.header());
  std::lock_guard lock(mutex_);  // drawn before: the lock is held briefly
  candidates.decision_id(++decisions_);
  writer_.Publish(candidates);
  markers_.Publish(drawing);
  expires_.reset();
  if (candidates.status().code() <= msg::Status_Constants::NO_SAFE_OBJECT) {
    const auto age = Clock::now() - FromTime(candidates.header().stamp());
    expires_ = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(max_age_ - age);
  }
  last_ = std::move(candidates);
  expiry_changed_.notify_all();
}

void DecisionService::Expire(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    if (!expires_) {
      expiry_changed_.wait(lock, stop, [&] { return expires_.has_value(); });
      continue;
    }
    // Woken at the expiry, when a new ranking replaces this one, and at least once a second to
    // notice a step of the system clock.
    const auto wake = std::min(*expires_, std::chrono::steady_clock::now() + std::chrono::seconds(1));
    expiry_changed_.wait_until(lock, stop, wake, [&, seen = decisions_] { return decisions_ != seen; });
    if (!expires_ || !last_) continue;
    const std::chrono::duration<double> age = Clock::now() - FromTime(last_->header().stamp());
    if (std::chrono::steady_clock::now() < *expires_ && age <= max_age_) continue;
    const std::string reason =
        fmt::format("{}: the ranking aged out: no newer scan was decided within decision.max_age_s ({:.3f} s)",
                    ScanName(last_->scan_id()), max_age_.count());
    logger_->warn("{}", reason);
    Withdraw(reason);
  }
}

void DecisionService::Process(msg::SupportGraph&& message) {
  const auto start = std::chrono::steady_clock::now();
  const std::string scan = ScanName(message.scan_id());
  health_.Working(message.scan_id());
  ScanGate::Result admitted;
  {
    std::lock_guard lock(mutex_);
    const Clock::time_point stamp = FromTime(message.header().stamp());
    if (rescan_after_ && stamp <= *rescan_after_) {
      admitted.verdict = ScanGate::Verdict::kTooOld;
      admitted.reason = fmt::format("{} was taken before the rescan the arm requested; waiting for a newer scan", scan);
    } else {
      admitted = gate_.Admit(message.scan_id(), stamp, Clock::now());
    }
  }
  if (admitted.clock_stepped_back_s) {
    logger_->warn(
        "{}: this clock stepped back {:.3f} s since the newest scan was decided; scans are ordered from "
        "this one on",
        scan, *admitted.clock_stepped_back_s);
  }
  // What the answer echoes; an unknown mode is refused by GraphFromMsg below.
  const AnalysisMode mode = ParseAnalysisMode(message.mode()).value_or(AnalysisMode::kCso);
  if (admitted.verdict != ScanGate::Verdict::kAccepted) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const bool superseded = admitted.verdict == ScanGate::Verdict::kSuperseded;
    const StageStatus status =
        admitted.verdict == ScanGate::Verdict::kFromTheFuture ? StageStatus::kInvalid : StageStatus::kStale;
    logger_->warn("{}: {}: {}{}", scan, StageStatusName(status), EscapeForLog(admitted.reason),
                  superseded ? " (not published)" : "");
    if (!superseded) {
      CandidateRanking ranking{.status = status, .reason = admitted.reason, .mode = mode};
      Publish(ToCandidatesMsg(ranking, {}, message.header(), message.scan_id()), {}, ranking);
    }
    health_.Answered(message.scan_id(), ms, false, fmt::format("{}: {}", StageStatusName(status), admitted.reason));
    return;
  }
  CandidateRanking ranking;
  SupportGraph graph;
  try {
    graph = GraphFromMsg(message);
    ranking = stage_(graph, settings_);
  } catch (const InputError& e) {
    graph = {};
    ranking = CandidateRanking{.status = StageStatus::kInvalid, .reason = e.what(), .mode = mode};
  } catch (const std::exception& e) {
    graph = {};
    ranking = CandidateRanking{.status = StageStatus::kInternal,
                               .reason = scan + ": internal error in the decision: " + e.what(),
                               .mode = mode};
    logger_->error("{}", EscapeForLog(ranking.reason));
  }
  Publish(ToCandidatesMsg(ranking, graph, message.header(), message.scan_id()), graph, ranking);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const bool ok = ranking.status == StageStatus::kOk || ranking.status == StageStatus::kNoSafeObject;
  if (ok && !ranking.ranking.empty()) {
    const auto& best = ranking.ranking.front();
    logger_->info("{}: {} candidates, best \"{}\" (expected cost {}, p_safe {}){}", scan, ranking.ranking.size(),
                  EscapeForLog(graph.ids[best.object]), best.expected_cost, best.p_safe,
                  ranking.status == StageStatus::kNoSafeObject ? ": NO_SAFE_OBJECT" : "");
  } else {
    logger_->warn("{}: {}: {}", scan, StageStatusName(ranking.status), EscapeForLog(ranking.reason));
  }
  health_.Answered(message.scan_id(), ms, ok, ok ? std::string() : ranking.reason);
}

void DecisionService::OnCellEvent(const msg::CellEvent& event) {
  std::lock_guard lock(mutex_);
  if (event.kind() == msg::CellEvent_Constants::RESCAN_REQUESTED) {
    const Clock::time_point requested = FromTime(event.header().stamp());
    if (requested > Clock::now() + max_future_) {
      logger_->warn("rescan request stamped in the future ignored");
      return;
    }
    rescan_after_ = std::max(rescan_after_.value_or(requested), requested);
    logger_->info("rescan requested: the ranking is withdrawn until a scan stamped after the request");
    if (last_ && !last_->ranking().empty()) {
      Withdraw(fmt::format("{}: rescan requested", ScanName(last_->scan_id())));
    }
    return;
  }
  if (event.kind() != msg::CellEvent_Constants::OBJECT_REMOVED &&
      event.kind() != msg::CellEvent_Constants::GRASP_FAILED) {
    return;
  }
  // Only an event about the ranking in force withdraws it: its scan, and one of its candidates.
  const auto refers_to_latest = [&] {
    if (!last_ || event.scan_id() != last_->scan_id() || last_->ranking().empty()) return false;
    const auto& ranking = last_->ranking();
    return std::any_of(ranking.begin(), ranking.end(),
                       [&](const msg::Candidate& c) { return c.id() == event.object_id(); });
  };
  if (!refers_to_latest()) {
    ++unmatched_events_;
    logger_->warn("cell event for {} and object \"{}\" does not match the latest ranking ({}): ignored ({} so far)",
                  ScanName(event.scan_id()), EscapeForLog(event.object_id()),
                  last_ ? ScanName(last_->scan_id()) : std::string("none"), unmatched_events_);
    return;
  }
  const std::string what = event.kind() == msg::CellEvent_Constants::OBJECT_REMOVED ? "removed" : "failed to grasp";
  const std::string reason = fmt::format("{}: the arm {} \"{}\"; the pile has changed, waiting for a new scan",
                                         ScanName(last_->scan_id()), what, event.object_id());
  logger_->info("{}", EscapeForLog(reason));
  Withdraw(reason);
}

void DecisionService::Withdraw(const std::string& reason) {
  const CandidateRanking stale{.status = StageStatus::kStale,
                               .reason = reason,
                               .mode = ParseAnalysisMode(last_->mode()).value_or(AnalysisMode::kCso)};
  msg::Candidates withdrawn = ToCandidatesMsg(stale, {}, last_->header(), last_->scan_id());
  withdrawn.decision_id(++decisions_);
  writer_.Publish(withdrawn);
  markers_.Publish(ToMarkersMsg({}, stale, withdrawn.header()));
  last_ = std::move(withdrawn);
  expires_.reset();
  expiry_changed_.notify_all();
}

}  // namespace pilesafe::services
