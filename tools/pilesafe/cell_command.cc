// `pilesafe cell`: the simulated cell over DDS. Publishes each detection of the pile on
// rt/pilesafe/objects/detected, waits for pilesafe's candidates for that scan, removes the
// policy's choice in Bullet physics and reports it on rt/pilesafe/cell/events. The pile as it
// truly stands goes on rt/pilesafe/cell/truth before each scan, for simulated drivers.
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/io/scene_io.h"
#include "core/sim/range_sensor.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/convert.h"
#include "services/common/dds_node.h"
#include "services/common/point_cloud.h"
#include "services/common/service_config.h"
#include "tools/pilesafe/commands.h"

namespace pilesafe::cli {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;

std::string StatusName(std::uint8_t code) { return std::string(StageStatusName(static_cast<StageStatus>(code))); }

// Keeps the newest candidates and lets the loop wait for those of one scan.
class CandidatesInbox {
 public:
  void Put(msg::Candidates&& candidates) {
    std::lock_guard lock(mutex_);
    latest_[candidates.scan_id()] = std::move(candidates);
    arrived_.notify_all();
  }
  std::optional<msg::Candidates> WaitFor(std::uint64_t scan_id, std::chrono::duration<double> timeout) {
    std::unique_lock lock(mutex_);
    // The decision service may first withdraw the previous scan's ranking (STALE_INPUT for
    // that scan): only this scan's candidates count.
    if (!arrived_.wait_for(lock, timeout, [&] { return latest_.contains(scan_id); })) return std::nullopt;
    auto out = latest_.at(scan_id);
    latest_.clear();
    return out;
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::uint64_t, msg::Candidates> latest_;
};

}  // namespace

int RunCell(const CellCommandOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  SimulatedCell cell(ReadScene(options.unload.scene_path), options.unload.cell);
  services::DdsNode node(config.dds, "pilesafe-cell");
  auto detected =
      node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  auto events =
      node.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents, services::profiles::kObjects);
  auto points = node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                           services::profiles::kSensorData);
  const RangeSensor kinect = SensorByName("kinect");
  // The Kinect's mounting, latched, so the support service can place its clouds (ICSO).
  auto mounting = node.CreateWriter<geometry_msgs::msg::PoseStampedPubSubType>(services::topics::Mounting("kinect"),
                                                                               services::profiles::kLatched);
  mounting.Publish(services::ToPoseStamped(DefaultSensorPose(), "world", Clock::now()));
  // The true scene, latched, for simulated drivers looking at the live cell ("cell": true).
  auto truth =
      node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kCellTruth, services::profiles::kLatched);
  truth.Publish(services::ToDetectedMsg(cell.scene(), 0, Clock::now()));
  CandidatesInbox inbox;
  auto subscription = node.Subscribe<msg::CandidatesPubSubType>(
      services::topics::kCandidates, services::profiles::kCandidates,
      [&](msg::Candidates&& candidates) { inbox.Put(std::move(candidates)); });

  const auto timeout = std::chrono::duration<double>(options.timeout_s);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (detected.matched() == 0 || subscription->matched() == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw InputError(
          fmt::format("no pilesafe services answer on DDS domain {} (profile {}) within {} s: "
                      "start pilesafed with the same config first",
                      config.dds.domain_id, config.dds.participant_profile, options.timeout_s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the other side's discovery
  std::fprintf(stderr, "pilesafe cell: pilesafe services found on DDS domain %u\n", config.dds.domain_id);

  const Decider decide = [&](const Scene& detection, std::uint64_t scan_id) -> std::optional<ScanDecision> {
    // The sensor stand-in: a Kinect cloud of the pile as it stands, then the detection.
    const auto stamp = Clock::now();
    truth.Publish(services::ToDetectedMsg(cell.scene(), scan_id, stamp));
    if (options.publish_cloud) {
      // The scan the detection was drawn from when there is one (incomplete detections).
      const RangeScan scan = cell.last_scan() != nullptr
                                 ? *cell.last_scan()
                                 : SimulateScan(cell.scene(), kinect, DefaultSensorPose(), scan_id);
      // A sensor that advances with the unloading says where it now is, before its cloud.
      if (cell.last_scan() != nullptr && !(cell.last_sensor_pose() == DefaultSensorPose())) {
        mounting.Publish(services::ToPoseStamped(cell.last_sensor_pose(), "world", stamp));
      }
      points.Publish(
          services::ToPointCloud2(scan.points_S, scan.intensity, kinect.width, kinect.height, "kinect", stamp));
    }
    const auto start = std::chrono::steady_clock::now();
    detected.Publish(services::ToDetectedMsg(detection, scan_id, stamp));
    const auto candidates = inbox.WaitFor(scan_id, timeout);
    if (!candidates) {
      std::fprintf(stderr, "pilesafe cell: no candidates for scan %llu within %.1f s\n",
                   static_cast<unsigned long long>(scan_id), options.timeout_s);
      return std::nullopt;
    }
    ScanDecision decision;
    decision.status = StatusName(candidates->status().code());
    decision.reason = candidates->status().reason();
    decision.mode = candidates->mode();
    for (const auto& c : candidates->ranking())
      decision.ranking.push_back(
          {c.id(), c.expected_cost(), c.would_move(), c.p_safe(), static_cast<int>(c.samples())});
    decision.unexplained = candidates->unexplained();
    decision.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return decision;
  };
  const auto on_removed = [&](const std::string& id, std::uint64_t scan_id) {
    msg::CellEvent event;
    event.header().stamp(services::ToTime(Clock::now()));
    event.header().frame_id("world");
    event.kind(msg::CellEvent_Constants::OBJECT_REMOVED);
    event.object_id(id);
    event.scan_id(scan_id);
    events.Publish(event);
  };
  UnloadOptions loop = options.unload.loop;
  loop.print = !options.unload.json;
  const auto result = RunUnloadLoop(cell, decide, loop, on_removed);
  if (options.unload.json) std::cout << result.dump(2) << "\n";
  return 0;
}

Command CellCommand() {
  auto o = std::make_shared<CellCommandOptions>();
  return {"cell", "The simulated cell over DDS: publishes detections, takes pilesafed's candidates, removes in Bullet.",
          [o](Arguments& args) {
            DeclareUnloadOptions(args, &o->unload);
            DeclareServiceConfigOption(args, &o->config_path);
            args.Flag("!--no-cloud", &o->publish_cloud, "Do not publish a simulated Kinect cloud with each scan");
            args.Add({.names = "--timeout-s",
                      .target = &o->timeout_s,
                      .help = "Seconds to wait for the services and for each decision",
                      .check = {.positive = true}});
          },
          [o] {
            ResolveDetections(o->unload);
            return RunCell(*o);
          }};
}

}  // namespace pilesafe::cli
