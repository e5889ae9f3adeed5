// pilesafe-fuzz-seeds OUT_DIR SCENES_DIR: writes a seed corpus for every fuzz target of
// tests/fuzz into OUT_DIR/<target>/, made with the writers the cell itself uses from the
// scene files of SCENES_DIR (tests/data): DDS samples as their writers serialize them, a
// capture, PCD files, LMS2xx telegrams and time-of-flight frames. Deterministic.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <google/protobuf/util/delimited_message_util.h>

#include "core/io/pcd_io.h"
#include "core/io/scene_io.h"
#include "core/pipeline/pipeline.h"
#include "drivers/sick_lms200/lms2xx_protocol.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "proto/capture.pb.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/capture/capture.h"
#include "services/common/convert.h"
#include "services/common/point_cloud.h"

namespace {

using namespace pilesafe;
namespace fs = std::filesystem;
namespace msg = pilesafe_msgs::msg;
using Bytes = std::vector<std::uint8_t>;

const services::Clock::time_point kStamp{std::chrono::seconds(1'800'000'000)};

template <class PubSubType>
Bytes Serialize(typename PubSubType::type message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) throw std::runtime_error("cannot serialize a seed");
  return Bytes(payload.data, payload.data + payload.length);
}

class Corpus {
 public:
  Corpus(const fs::path& root, const std::string& target) : dir_(root / target) { fs::create_directories(dir_); }
  void Add(const std::string& name, const Bytes& bytes) {
    std::ofstream(dir_ / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    ++count_;
  }
  void Add(const std::string& name, const std::string& text) { Add(name, Bytes(text.begin(), text.end())); }
  int count() const { return count_; }

 private:
  fs::path dir_;
  int count_ = 0;
};

Bytes Prefixed(std::uint8_t first, Bytes bytes) {
  bytes.insert(bytes.begin(), first);
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR SCENES_DIR\n", argv[0]);
    return 2;
  }
  const fs::path out = argv[1];
  std::vector<fs::path> scene_files;
  for (const auto& entry : fs::directory_iterator(argv[2])) {
    if (entry.path().extension() == ".json") scene_files.push_back(entry.path());
  }
  std::sort(scene_files.begin(), scene_files.end());

  Corpus scenes(out, "scene_json"), detected(out, "detected_objects"), refined(out, "refined_objects"),
      graphs(out, "support_graph"), messages(out, "messages"), captures(out, "capture");
  std::uint64_t scan = 1;
  std::vector<Bytes> capture_payloads;
  for (const auto& file : scene_files) {
    Scene scene;
    try {
      scene = ReadScene(file);
    } catch (const std::exception&) {
      continue;  // the data folder also holds scenes that are wrong on purpose
    }
    const std::string name = file.stem().string();
    scenes.Add(name, SceneToJson(scene));
    if (scene.objects.size() > 20) continue;  // samples stay small: fast runs, short inputs
    for (const bool noisy : {false, true}) {
      if (noisy) {
        for (auto& o : scene.objects) {
          if (!o.is_static) o.pose_covariance = DiagonalPoseCovariance(0.01, 0.017);
        }
      }
      const std::string seed = name + (noisy ? "_noisy" : "");
      const msg::DetectedObjects detection = services::ToDetectedMsg(scene, scan, kStamp);
      detected.Add(seed, Serialize<msg::DetectedObjectsPubSubType>(detection));
      RefineStageOptions refine;
      refine.search.max_nodes = 200;
      const RefineStageResult result = RunRefineStage(scene, refine, seed);
      const auto refined_message = services::ToRefinedMsg(detection, result, "astar");
      refined.Add(seed, Serialize<msg::RefinedObjectsPubSubType>(refined_message));
      CsoSettings cso;
      cso.samples_min = noisy ? 2 : 0;
      cso.samples_max = 2;
      const SupportGraph graph = RunSupportStage(result.scene, seed, {}, cso);
      const auto graph_message = services::ToGraphMsg(graph, detection.header(), scan);
      graphs.Add(seed, Serialize<msg::SupportGraphPubSubType>(graph_message));
      const auto candidates = services::ToCandidatesMsg(RunDecisionStage(graph), graph, detection.header(), scan);
      messages.Add(seed + "_candidates", Prefixed(2, Serialize<msg::CandidatesPubSubType>(candidates)));
      if (capture_payloads.size() < 6) {
        capture_payloads.push_back(Serialize<msg::DetectedObjectsPubSubType>(detection));
        capture_payloads.push_back(Serialize<msg::SupportGraphPubSubType>(graph_message));
      }
      ++scan;
    }
  }

  msg::CellEvent event;
  event.header().stamp(services::ToTime(kStamp));
  event.scan_id(7);
  event.object_id("B3");
  for (const std::uint8_t kind :
       {msg::CellEvent_Constants::OBJECT_REMOVED, msg::CellEvent_Constants::RESCAN_REQUESTED}) {
    event.kind(kind);
    messages.Add("cell_event_" + std::to_string(kind), Prefixed(0, Serialize<msg::CellEventPubSubType>(event)));
  }
  Pose mounting;
  mounting.p_WB = {-1.5, 0.2, 1.8};
  mounting.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  messages.Add("mounting", Prefixed(1, Serialize<geometry_msgs::msg::PoseStampedPubSubType>(
                                           services::ToPoseStamped(mounting, "world", kStamp))));
  msg::Health health;
  health.service("decision");
  health.state(msg::Health_Constants::OK);
  health.detail("3 refusals in a row");
  messages.Add("health", Prefixed(3, Serialize<msg::HealthPubSubType>(health)));

  // A capture of the samples above, as pilesafe record writes one (idl/proto/capture.proto).
  {
    std::string file;
    google::protobuf::io::StringOutputStream stream(&file);
    proto::CaptureHeader header;
    header.set_format("pilesafe-capture");
    header.set_version(1);
    header.set_start_time_ns(1'800'000'000'000'000'000);
    for (const auto& topic : services::KnownTopics()) {
      if (topic.name != services::topics::kDetected && topic.name != services::topics::kGraph) continue;
      auto* t = header.add_topics();
      t->set_name(topic.name);
      t->set_type_name(topic.type_name);
      t->set_profile(topic.profile);
    }
    google::protobuf::util::SerializeDelimitedToZeroCopyStream(header, &stream);
    for (std::size_t i = 0; i < capture_payloads.size(); ++i) {
      proto::CaptureRecord record;
      record.set_topic(static_cast<std::uint32_t>(i % 2));
      record.set_receive_time_ns(header.start_time_ns() + static_cast<std::int64_t>(i) * 100'000'000);
      record.set_payload(capture_payloads[i].data(), capture_payloads[i].size());
      google::protobuf::util::SerializeDelimitedToZeroCopyStream(record, &stream);
    }
    captures.Add("detections_and_graphs", Bytes(file.begin(), file.end()));
  }

  // A 12 × 8 organised cloud: a floor 1.5 m below the sensor and a box top, some points missing.
  Corpus clouds(out, "point_cloud"), pcd(out, "pcd");
  {
    const std::uint32_t width = 12, height = 8;
    std::vector<Eigen::Vector3f> points;
    std::vector<float> intensity;
    for (std::uint32_t v = 0; v < height; ++v) {
      for (std::uint32_t u = 0; u < width; ++u) {
        const float x = 1.0f + 0.1f * v, y = 0.5f - 0.1f * u;
        const bool on_box = u >= 4 && u < 8 && v >= 2 && v < 6;
        points.emplace_back(x, y, on_box ? -1.1f : -1.5f);
        if ((u + v) % 11 == 0) points.back().setConstant(std::numeric_limits<float>::quiet_NaN());
        intensity.push_back(0.5f);
      }
    }
    clouds.Add("floor_and_box", Serialize<sensor_msgs::msg::PointCloud2PubSubType>(
                                    services::ToPointCloud2(points, intensity, width, height, "kinect", kStamp)));
    PcdCloud cloud{.width = width,
                   .height = height,
                   .points = points,
                   .intensity = intensity,
                   .label = std::vector<std::int32_t>(points.size(), -1),
                   .viewpoint = mounting};
    const fs::path binary = out / "pcd" / "floor_and_box_binary";
    WritePcdFile(cloud, binary);
    pcd.Add("floor_and_box_ascii",
            "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity label\nSIZE 4 4 4 4 4\nTYPE F F F F I\n"
            "COUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
            "1 0 -1.5 0.5 -1\n1.1 0.1 -1.1 0.5 0\nnan nan nan 0 -1\n");
  }

  // LMS2xx: a scan of 181 values in millimetres, a mode answer, and both run together with noise.
  Corpus lms(out, "lms2xx");
  {
    namespace l = drivers::lms2xx;
    std::vector<std::uint16_t> ranges(181);
    for (std::size_t i = 0; i < ranges.size(); ++i) ranges[i] = static_cast<std::uint16_t>(1500 + 7 * i);
    ranges[90] = 0x2000 | 1200;  // dazzled
    const Bytes scan_telegram = l::Encode(
        {.address = l::kSensorAddress, .command = l::kMeasuredValues, .data = l::EncodeMeasuredValues(ranges, 0x10)});
    const Bytes answer =
        l::Encode({.address = l::kSensorAddress, .command = l::kChangeModeAnswer, .data = {0x00, 0x10}});
    lms.Add("scan_whole", Prefixed(255, scan_telegram));
    lms.Add("scan_in_chunks_of_7", Prefixed(6, scan_telegram));
    Bytes stream = {l::kAck, 0x55, 0x02};
    stream.insert(stream.end(), answer.begin(), answer.end());
    stream.insert(stream.end(), scan_telegram.begin(), scan_telegram.end());
    lms.Add("ack_noise_answer_scan", Prefixed(31, stream));
  }

  // Time-of-flight: an 8 × 6 SR-4000 frame with confidence and a Fotonic B70 one (B, Z, X, Y).
  Corpus tof(out, "tof");
  {
    const int width = 8, height = 6;
    const std::uint8_t header_sr[] = {0, width - 1, height - 1, 20, 40, 50};
    Bytes sr(std::begin(header_sr), std::end(header_sr));
    for (int part = 0; part < 3; ++part) {
      for (int i = 0; i < width * height; ++i) {
        const std::uint16_t w = static_cast<std::uint16_t>(part == 0 ? 20000 + 300 * (i % width) : 40000);
        sr.push_back(w & 0xff);
        sr.push_back(w >> 8);
      }
    }
    tof.Add("sr4000_8x6", sr);
    const std::uint8_t header_fo[] = {1, width - 1, height - 1, 10, 0, 50};
    Bytes fo(std::begin(header_fo), std::end(header_fo));
    for (int i = 0; i < width * height; ++i) {
      for (const std::int16_t w : {std::int16_t(900), std::int16_t(1800 + 10 * i), std::int16_t(0), std::int16_t(0)}) {
        fo.push_back(static_cast<std::uint16_t>(w) & 0xff);
        fo.push_back(static_cast<std::uint16_t>(w) >> 8);
      }
    }
    tof.Add("fotonic_8x6", fo);
  }
  std::printf("seeds in %s: %d scenes, %d detections, %d refined, %d graphs, %d small messages\n", out.c_str(),
              scenes.count(), detected.count(), refined.count(), graphs.count(), messages.count());
  return 0;
}
