#include "services/capture/capture.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include <cstdio>

#include <fmt/format.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/scene_io.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "proto/capture.pb.h"
#include "services/capture/mcap_export.h"
#include "services/common/convert.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".capture");
}

// Three detections and a cell event on one domain, recorded.
void RecordSome(int domain, const std::filesystem::path& file) {
  const auto config = test::LoopbackConfig(domain);
  services::DdsNode recorder_node(config.dds, "test-recorder");
  services::CaptureRecorder recorder(recorder_node, file, {services::topics::kDetected, services::topics::kCellEvents});
  services::DdsNode cell(config.dds, "test-cell");
  auto detected =
      cell.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected, services::profiles::kObjects);
  auto events =
      cell.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents, services::profiles::kObjects);
  ASSERT_TRUE(test::WaitMatched([&] { return detected.matched(); }));
  ASSERT_TRUE(test::WaitMatched([&] { return events.matched(); }));
  const Scene scene = ReadScene(std::string(PILESAFE_TEST_DATA_DIR) + "/stack_of_three.json");
  for (std::uint64_t scan = 1; scan <= 3; ++scan) {
    ASSERT_TRUE(detected.Publish(services::ToDetectedMsg(scene, scan, Clock::now())));
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  msg::CellEvent event;
  event.kind(msg::CellEvent_Constants::OBJECT_REMOVED);
  event.object_id("top");
  event.scan_id(3);
  ASSERT_TRUE(events.Publish(event));
  for (int i = 0; i < 200 && recorder.samples() < 4; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(recorder.samples(), 4);
}

// A player and a second recorder on `domain`, discovered by each other: what a replay
// publishes there is captured into `file` (complete once the recorder is stopped).
struct ReplayRig {
  ReplayRig(int domain, const std::filesystem::path& file)
      : config(test::LoopbackConfig(domain)),
        recorder_node(config.dds, "test-recorder-2"),
        recorder(std::make_unique<services::CaptureRecorder>(
            recorder_node, file, std::vector<std::string>{services::topics::kDetected, services::topics::kCellEvents})),
        player(config.dds, "test-player") {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // discovery before the first sample
  }
  // Waits up to 2 s for `n` samples recorded; returns how many were.
  std::int64_t WaitFor(std::int64_t n) const {
    for (int i = 0; i < 200 && recorder->samples() < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return recorder->samples();
  }
  services::ServiceConfig config;
  services::DdsNode recorder_node;
  std::unique_ptr<services::CaptureRecorder> recorder;
  services::DdsNode player;
};

TEST(CaptureTest, RecordReplayRecordGivesByteIdenticalPayloads) {
  const auto first = Temp("first"), second = Temp("second");
  RecordSome(40, first);
  const services::Capture capture = services::ReadCapture(first);
  ASSERT_EQ(capture.samples.size(), 4u);
  ASSERT_EQ(capture.topics.size(), 2u);
  EXPECT_EQ(capture.topics[0].name, services::topics::kDetected);
  EXPECT_NE(capture.topics[0].idl.find("struct DetectedObjects"), std::string::npos);
  EXPECT_TRUE(capture.damage.empty());

  // Replay on another domain while a second recorder listens there.
  ReplayRig rig(41, second);
  services::ReplayOptions options;
  options.rate = 4.0;
  EXPECT_EQ(services::ReplayCapture(rig.player, first, options), 4);
  rig.WaitFor(4);
  rig.recorder.reset();
  const services::Capture again = services::ReadCapture(second);
  ASSERT_EQ(again.samples.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(again.samples[i].topic, capture.samples[i].topic);
    EXPECT_EQ(again.samples[i].sample.bytes, capture.samples[i].sample.bytes) << "sample " << i;
  }
  // Replayed at 4× speed: the spacing of the detections shrinks accordingly.
  const double recorded = (capture.samples[2].receive_time_ns - capture.samples[0].receive_time_ns) * 1e-9;
  const double replayed = (again.samples[2].receive_time_ns - again.samples[0].receive_time_ns) * 1e-9;
  EXPECT_LT(replayed, recorded);
  std::filesystem::remove(first);
  std::filesystem::remove(second);
}

TEST(CaptureTest, TruncatedAndCorruptCapturesSayWhereAndSalvageWhatPrecedes) {
  const auto file = Temp("cut");
  RecordSome(86, file);
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size - 10);  // the last record loses its end
  try {
    services::ReadCapture(file);
    ADD_FAILURE() << "a truncated capture was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at byte"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("after 3 good records"), std::string::npos) << e.what();
  }
  const services::Capture salvaged = services::ReadCapture(file, /*salvage=*/true);
  EXPECT_EQ(salvaged.samples.size(), 3u);
  EXPECT_FALSE(salvaged.damage.empty());

  // A flipped byte in the header is not taken for a capture.
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(3);
    f.put('\xff');
  }
  EXPECT_THROW(services::ReadCapture(file, true), InputError);
  std::filesystem::remove(file);
  EXPECT_THROW(services::ReadCapture(file), InputError);
}

TEST(CaptureTest, ARecordFromOutsideTheRecordingIsCorrupt) {
  const auto file = Temp("forged_time");
  RecordSome(20, file);
  {  // append a record stamped at INT64_MAX: replay would wait 292 years
    std::ofstream out(file, std::ios::binary | std::ios::app);
    google::protobuf::io::OstreamOutputStream stream(&out);
    proto::CaptureRecord record;
    record.set_topic(0);
    record.set_receive_time_ns(std::numeric_limits<std::int64_t>::max());
    record.set_payload(std::string(8, '\0'));
    ASSERT_TRUE(google::protobuf::util::SerializeDelimitedToZeroCopyStream(record, &stream));
  }
  try {
    services::ReadCapture(file);
    ADD_FAILURE() << "a record from outside the recording was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the recording"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("9223372036854775807"), std::string::npos) << e.what();
  }
  const services::Capture salvaged = services::ReadCapture(file, /*salvage=*/true);
  EXPECT_EQ(salvaged.samples.size(), 4u) << "every genuine record is kept";
  for (const auto& s : salvaged.samples) EXPECT_GE(s.receive_time_ns, salvaged.start_time_ns - 1'000'000'000);
  std::filesystem::remove(file);
}

TEST(CaptureTest, UnknownTopicsAreRefusedByName) {
  const auto config = test::LoopbackConfig(43);
  services::DdsNode node(config.dds, "test-recorder");
  try {
    services::CaptureRecorder recorder(node, Temp("unknown"), {"rt/elsewhere"});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rt/elsewhere"), std::string::npos);
  }
  EXPECT_EQ(services::KnownTopics().size(), 16u);  // 8 of the pipeline and the cell, 2 per sensor
}

// A replay started paused publishes nothing until told; a step publishes exactly one sample,
// and after resuming the rest follow in order.
TEST(CaptureTest, APausedReplayWaitsStepsOneSampleAndResumes) {
  const auto file = Temp("paused"), again_file = Temp("paused_again");
  RecordSome(44, file);
  ReplayRig rig(45, again_file);
  services::ReplayControl control(/*paused=*/true);
  services::ReplayOptions options;
  options.rate = 0.0;  // as fast as possible once playing: only the controls hold it back
  std::int64_t published = -1;
  std::thread replay([&] { published = services::ReplayCapture(rig.player, file, options, false, {}, &control); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(rig.recorder->samples(), 0) << "paused from the start";
  control.Step();
  EXPECT_EQ(rig.WaitFor(1), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(rig.recorder->samples(), 1) << "still paused after the step";
  control.SetPaused(false);
  replay.join();
  EXPECT_EQ(published, 4);
  EXPECT_EQ(rig.WaitFor(4), 4);
  rig.recorder.reset();
  const services::Capture original = services::ReadCapture(file), again = services::ReadCapture(again_file);
  ASSERT_EQ(again.samples.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(again.samples[i].sample.bytes, original.samples[i].sample.bytes) << i;
  std::filesystem::remove(file);
  std::filesystem::remove(again_file);
}

// What an independent reader finds in an MCAP file: tests/node/mcap_read.cjs, the MCAP
// project's reader and Foxglove's ROS 2 decoders (installed by cmake/setup.sh).
nlohmann::json ReadMcapWithFoxglovesReaders(const std::filesystem::path& file) {
  const std::string command = "node " PILESAFE_NODE_TESTS_DIR "/mcap_read.cjs " + file.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {};
  std::string text;
  char buffer[65536];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  const int status = pclose(pipe);
  EXPECT_EQ(status, 0) << command << " failed (are tests/node's packages installed? cmake/setup.sh test does it)";
  return status == 0 ? nlohmann::json::parse(text) : nlohmann::json{};
}

std::string Hex(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  for (const std::uint8_t b : bytes) out += fmt::format("{:02x}", b);
  return out;
}

TEST(CaptureTest, AnMcapExportIsReadAndDecodedByFoxglovesOwnReaders) {
  const auto file = Temp("mcap_source");
  const std::filesystem::path mcap = Temp("export").replace_extension(".mcap");
  RecordSome(97, file);
  const services::Capture capture = services::ReadCapture(file);
  const services::McapExportResult exported = services::ExportMcap(file, mcap);
  EXPECT_EQ(exported.messages, capture.samples.size());

  const nlohmann::json read = ReadMcapWithFoxglovesReaders(mcap);
  ASSERT_FALSE(read.is_null());
  EXPECT_TRUE(read["done"]) << "a complete file: footer and closing magic";
  EXPECT_TRUE(read["dataEnd"]);
  EXPECT_EQ(read["header"]["profile"], "ros2");
  std::map<std::string, nlohmann::json> channels;  // by topic
  for (const auto& c : read["channels"]) channels[c["topic"]] = c;
  ASSERT_EQ(channels.size(), 2u);
  const auto& detected = channels.at("/pilesafe/objects/detected");
  EXPECT_EQ(detected["schema"], "pilesafe_msgs/msg/DetectedObjects");
  EXPECT_EQ(detected["messageEncoding"], "cdr");
  EXPECT_NE(detected["metadata"]["offered_qos_profiles"].get<std::string>().find("reliability: 1"), std::string::npos);
  EXPECT_EQ(channels.at("/pilesafe/cell/events")["schema"], "pilesafe_msgs/msg/CellEvent");
  for (const auto& schema : read["schemas"]) EXPECT_EQ(schema["encoding"], "ros2msg");

  // Every sample, in order, byte for byte, at its receive time, and decoded by its schema.
  ASSERT_EQ(read["messages"].size(), capture.samples.size());
  std::vector<std::uint64_t> scans;
  for (size_t i = 0; i < capture.samples.size(); ++i) {
    const auto& m = read["messages"][i];
    EXPECT_EQ(m["hex"], Hex(capture.samples[i].sample.bytes)) << "message " << i;
    EXPECT_EQ(m["logTime"], std::to_string(capture.samples[i].receive_time_ns));
    const auto& decoded = m["decoded"];
    if (decoded.contains("objects")) {
      scans.push_back(std::stoull(decoded["scan_id"].get<std::string>()));
      ASSERT_EQ(decoded["objects"].size(), 4u);
      EXPECT_EQ(decoded["objects"][3]["id"], "top");
      EXPECT_EQ(decoded["objects"][3]["pose"]["position"]["z"], 0.8);
      EXPECT_EQ(decoded["objects"][3]["pose_covariance"].size(), 36u);
    } else {
      EXPECT_EQ(decoded["object_id"], "top");
      EXPECT_EQ(decoded["kind"], msg::CellEvent_Constants::OBJECT_REMOVED);
    }
  }
  EXPECT_EQ(scans, (std::vector<std::uint64_t>{1, 2, 3}));
  std::filesystem::remove(file);
  std::filesystem::remove(mcap);
}

TEST(CaptureTest, TheRos2MsgSchemaOfATypeCarriesEveryTypeItUsesOnce) {
  EXPECT_EQ(services::Ros2TypeName("pilesafe_msgs::msg::dds_::Candidates_"), "pilesafe_msgs/msg/Candidates");
  EXPECT_THROW(services::Ros2TypeName("Candidates"), InputError);
  const std::string schema = services::Ros2MsgSchema("visualization_msgs/msg/MarkerArray");
  for (const char* dependency : {"visualization_msgs/Marker", "std_msgs/Header", "builtin_interfaces/Time",
                                 "geometry_msgs/Pose", "geometry_msgs/Point", "sensor_msgs/CompressedImage",
                                 "visualization_msgs/MeshFile", "builtin_interfaces/Duration"}) {
    const std::string delimiter = std::string(80, '=') + "\nMSG: " + dependency + "\n";
    const auto at = schema.find(delimiter);
    EXPECT_NE(at, std::string::npos) << dependency;
    EXPECT_EQ(schema.find(delimiter, at + 1), std::string::npos) << dependency << " once";
  }
  EXPECT_THROW(services::Ros2MsgSchema("pilesafe_msgs/msg/NoSuchType"), InputError);
}

}  // namespace
}  // namespace pilesafe
