// `pilesafe cell`: the simulated cell over DDS. Publishes each detection of the pile on
// rt/pilesafe/objects/detected (with --detections clouds: only the Kinect cloud, which
// pilesafed's detector turns into the detection), waits for pilesafe's candidates for that
// scan, removes the policy's choice in Bullet physics and reports it on rt/pilesafe/cell/events.
// The pile as it truly stands goes on rt/pilesafe/cell/truth before each scan, for simulated
// drivers.
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "core/common/input_error.h"
#include "core/geometry/convex_polyhedron.h"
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

// Keeps the newest messages by key and lets the loop wait for the one of a key; taking it
// forgets the others (older scans' answers).
template <class Key, class Message>
class Inbox {
 public:
  void Put(Key key, Message&& message) {
    std::lock_guard lock(mutex_);
    latest_[key] = std::move(message);
    arrived_.notify_all();
  }
  std::optional<Message> WaitFor(const Key& key, std::chrono::duration<double> timeout) {
    std::unique_lock lock(mutex_);
    if (!arrived_.wait_for(lock, timeout, [&] { return latest_.contains(key); })) return std::nullopt;
    std::optional<Message> out = std::move(latest_.at(key));
    latest_.clear();
    return out;
  }

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<Key, Message> latest_;
};

// Candidates by scan id. The decision service may first withdraw the previous scan's ranking
// (STALE_INPUT for that scan): only the scan's own candidates count.
using CandidatesInbox = Inbox<std::uint64_t, msg::Candidates>;
// The detector service's detections by their cloud's stamp (seconds, nanoseconds).
using StampKey = std::pair<std::int32_t, std::uint32_t>;
using DetectionsInbox = Inbox<StampKey, msg::DetectedObjects>;
StampKey KeyOf(const builtin_interfaces::msg::Time& t) { return {t.sec(), t.nanosec()}; }

// The scan's rays whose points lie on `object`: within 1.5 cm outside its surface or inside it.
std::vector<int> RaysOn(const SceneObject& object, const std::vector<Eigen::Vector3f>& points_W) {
  constexpr double kReach = 0.015;  // metres: the detector's inlier distance, and some
  const ConvexPolyhedron body = ConvexPolyhedron::FromShape(object.shape, object.pose);
  Eigen::AlignedBox3d box = body.bounding_box();
  box.min().array() -= kReach;
  box.max().array() += kReach;
  std::vector<int> rays;
  for (size_t i = 0; i < points_W.size(); ++i) {
    const Eigen::Vector3d p = points_W[i].cast<double>();
    if (!p.allFinite() || !box.contains(p)) continue;
    const bool on = std::all_of(body.faces().begin(), body.faces().end(),
                                [&](const auto& face) { return face.n_W.dot(p) <= face.offset + kReach; });
    if (on) rays.push_back(static_cast<int>(i));
  }
  return rays;
}

}  // namespace

int RunCell(const CellCommandOptions& options) {
  const services::ServiceConfig config = services::LoadServiceConfig(options.config_path);
  services::DdsNode node(config.dds, "pilesafe-cell");
  auto detected =
      node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  auto events =
      node.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents, services::profiles::kObjects);
  auto points = node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                           services::profiles::kSensorData);
  const RangeSensor kinect = SensorByName("kinect");
  // The Kinect's mounting, latched, so that the detector and the support service can place its
  // clouds.
  auto mounting = node.CreateWriter<geometry_msgs::msg::PoseStampedPubSubType>(services::topics::Mounting("kinect"),
                                                                               services::profiles::kLatched);
  Pose mounted = DefaultSensorPose();
  mounting.Publish(services::ToPoseStamped(mounted, "world", Clock::now()));
  // A sensor that advances with the unloading says where it now is, before its cloud.
  const auto publish_cloud = [&](const RangeScan& scan, const Pose& X_WS, Clock::time_point stamp) {
    if (!(X_WS == mounted)) {
      mounting.Publish(services::ToPoseStamped(X_WS, "world", stamp));
      mounted = X_WS;
      // Another topic: give its reader time to hold the new mounting before the cloud comes.
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    points.Publish(
        services::ToPointCloud2(scan.points_S, scan.intensity, kinect.width, kinect.height, "kinect", stamp));
  };
  const auto timeout = std::chrono::duration<double>(options.timeout_s);

  // --detections clouds: pilesafed's detector turns each cloud into the detection, with its
  // own scan id and ids; the cell learns them from rt/pilesafe/objects/detected.
  CellOptions cell_options = options.unload.cell;
  const bool from_clouds = static_cast<bool>(cell_options.detector);
  DetectionsInbox detections;
  std::unique_ptr<services::Subscription> detections_subscription;
  struct ServiceScan {
    std::uint64_t scan_id = 0;
    std::vector<std::string> ids;  ///< of its movable objects, in order
    std::chrono::steady_clock::time_point cloud_published;
  } service_scan;
  if (from_clouds) {
    detections_subscription = node.Subscribe<msg::DetectedObjectsPubSubType>(
        services::topics::kDetected, services::profiles::kObjects, [&](msg::DetectedObjects&& detection) {
          const StampKey key = KeyOf(detection.header().stamp());
          detections.Put(key, std::move(detection));
        });
    cell_options.detector = [&](const RangeScan& scan, const Pose& X_WS) {
      const auto stamp = Clock::now();
      publish_cloud(scan, X_WS, stamp);
      const auto published = std::chrono::steady_clock::now();
      const auto message = detections.WaitFor(KeyOf(services::ToTime(stamp)), timeout);
      if (!message) {
        throw InputError(
            fmt::format("pilesafed's detector gave no detection of the Kinect cloud within {} s", options.timeout_s));
      }
      const std::vector<Eigen::Vector3f> points_W = ScanPointsInWorld(scan.points_S, X_WS);
      service_scan = {message->scan_id(), {}, published};
      std::vector<CloudDetection> found;
      for (auto& object : services::SceneFromDetected(*message).objects) {
        if (object.is_static) continue;
        service_scan.ids.push_back(object.id);
        std::vector<int> rays = RaysOn(object, points_W);
        found.push_back({std::move(object), std::move(rays)});
      }
      return found;
    };
  }
  SimulatedCell cell(ReadScene(options.unload.scene_path), cell_options);
  // The true scene, latched, for simulated drivers looking at the live cell ("cell": true).
  auto truth =
      node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kCellTruth, services::profiles::kLatched);
  truth.Publish(services::ToDetectedMsg(cell.scene(), 0, Clock::now()));
  CandidatesInbox inbox;
  auto subscription = node.Subscribe<msg::CandidatesPubSubType>(
      services::topics::kCandidates, services::profiles::kCandidates, [&](msg::Candidates&& candidates) {
        const std::uint64_t scan_id = candidates.scan_id();
        inbox.Put(scan_id, std::move(candidates));
      });

  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (detected.matched() == 0 || subscription->matched() == 0 || (from_clouds && points.matched() == 0)) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw InputError(fmt::format(
          "no pilesafe services answer on DDS domain {} (profile {}) within {} s: start pilesafed with the same "
          "config first{}",
          config.dds.domain_id, config.dds.participant_profile, options.timeout_s,
          from_clouds && points.matched() == 0 ? ", its \"detector\" enabled (--detections clouds)" : ""));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the other side's discovery
  std::fprintf(stderr, "pilesafe cell: pilesafe services found on DDS domain %u\n", config.dds.domain_id);

  std::map<std::uint64_t, std::uint64_t> service_scan_of;  // the loop's scan id → the services'
  std::map<std::string, std::string> service_id_of;        // the last scan's: the cell's name → the detector's id
  const Decider decide = [&](const Scene& detection, std::uint64_t scan_id) -> std::optional<ScanDecision> {
    const auto stamp = Clock::now();
    truth.Publish(services::ToDetectedMsg(cell.scene(), scan_id, stamp));
    // From the cloud: the detector's time counts too.
    const auto start = from_clouds ? service_scan.cloud_published : std::chrono::steady_clock::now();
    // The detector's ids, as the cell named the objects they lie on.
    std::map<std::string, std::string> name;
    std::uint64_t wait_for = scan_id;
    if (from_clouds) {
      // cell.Detect() published the cloud and took pilesafed's detection of it.
      wait_for = service_scan.scan_id;
      size_t k = 0;
      service_id_of.clear();
      for (const auto& object : detection.objects) {
        if (object.is_static || k >= service_scan.ids.size()) continue;
        name[service_scan.ids[k]] = object.id;
        service_id_of[object.id] = service_scan.ids[k++];
      }
    } else {
      if (options.publish_cloud) {
        // The sensor stand-in: a Kinect cloud of the pile as it stands (the scan the detection
        // was drawn from when there is one: incomplete detections), then the detection.
        const RangeScan scan = cell.last_scan() != nullptr
                                   ? *cell.last_scan()
                                   : SimulateScan(cell.scene(), kinect, DefaultSensorPose(), scan_id);
        publish_cloud(scan, cell.last_scan() != nullptr ? cell.last_sensor_pose() : DefaultSensorPose(), stamp);
      }
      detected.Publish(services::ToDetectedMsg(detection, scan_id, stamp));
    }
    service_scan_of[scan_id] = wait_for;
    const auto candidates = inbox.WaitFor(wait_for, timeout);
    if (!candidates) {
      std::fprintf(stderr, "pilesafe cell: no candidates for scan %llu within %.1f s\n",
                   static_cast<unsigned long long>(wait_for), options.timeout_s);
      return std::nullopt;
    }
    const auto named = [&](const std::string& id) {
      const auto it = name.find(id);
      return it == name.end() ? id : it->second;
    };
    ScanDecision decision;
    decision.status = StatusName(candidates->status().code());
    decision.reason = candidates->status().reason();
    decision.mode = candidates->mode();
    for (const auto& c : candidates->ranking()) {
      std::vector<std::string> would_move;
      for (const auto& id : c.would_move()) would_move.push_back(named(id));
      decision.ranking.push_back(
          {named(c.id()), c.expected_cost(), std::move(would_move), c.p_safe(), static_cast<int>(c.samples())});
    }
    for (const auto& id : candidates->unexplained()) decision.unexplained.push_back(named(id));
    decision.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return decision;
  };
  const auto on_removed = [&](const std::string& id, std::uint64_t scan_id) {
    msg::CellEvent event;
    event.header().stamp(services::ToTime(Clock::now()));
    event.header().frame_id("world");
    event.kind(msg::CellEvent_Constants::OBJECT_REMOVED);
    // As the services named it: the detector's id when it made the detection.
    event.object_id(service_id_of.contains(id) ? service_id_of.at(id) : id);
    event.scan_id(service_scan_of.contains(scan_id) ? service_scan_of.at(scan_id) : scan_id);
    events.Publish(event);
  };
  UnloadOptions loop = options.unload.loop;
  loop.print = !options.unload.json;
  if (from_clouds) loop.latency_name = "latency from cloud to candidates";
  const auto result = RunUnloadLoop(cell, decide, loop, on_removed);
  if (options.unload.json) std::cout << result.dump(2) << "\n";
  return 0;
}

Command CellCommand() {
  auto o = std::make_shared<CellCommandOptions>();
  return {"cell",
          "The simulated cell over DDS: publishes detections (with --detections clouds, Kinect clouds that pilesafed's "
          "detector turns into them), takes pilesafed's candidates, removes in Bullet.",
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
