// Hostile and malformed DDS samples against the real services: each is dropped or refused by
// name, and the service goes on deciding the genuine scans that follow.
#include <atomic>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>

#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "services/common/health_reporter.h"
#include "services/common/point_cloud.h"
#include "services/common/raw_sample.h"
#include "services/decision/decision_service.h"
#include "tests/common/test_helpers.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe::test {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;

// The CDR bytes of a sample, as DDS carries them (encapsulation header included).
template <class PubSubType>
std::vector<std::uint8_t> Serialize(typename PubSubType::type message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  EXPECT_TRUE(type.serialize(&message, &payload));
  return {payload.data, payload.data + payload.length};
}

msg::SupportGraph StackGraph(std::uint64_t scan_id) {
  const SupportGraph graph = RunSupportStage(ReadTestScene("stack_of_three.json"), services::ScanName(scan_id));
  std_msgs::msg::Header header;
  header.stamp(services::ToTime(Clock::now()));
  header.frame_id("world");
  return services::ToGraphMsg(graph, header, scan_id);
}

// A decision service on its own domain, a raw writer of graphs, and a reader of candidates.
class Cell {
 public:
  explicit Cell(int domain)
      : config_(LoopbackConfig(domain)),
        service_node_(config_.dds, "test-decision"),
        cell_node_(config_.dds, "test-cell"),
        decision_(service_node_, config_, services::MakeLogger("test", "error")),
        graphs_(cell_node_.CreateWriter<services::RawPubSubType<msg::SupportGraphPubSubType>>(
            services::topics::kGraph, services::profiles::kObjects)),
        events_(cell_node_.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents,
                                                                  services::profiles::kObjects)),
        candidates_(cell_node_, services::topics::kCandidates, services::profiles::kCandidates) {
    EXPECT_TRUE(WaitMatched([&] { return graphs_.matched(); }));
    EXPECT_TRUE(WaitMatched([&] { return events_.matched(); }));
    EXPECT_TRUE(WaitMatched([&] { return candidates_.matched(); }));
  }
  void PublishGraph(const std::vector<std::uint8_t>& bytes) {
    services::RawSample sample{bytes};
    ASSERT_TRUE(graphs_.Publish(sample));
  }
  void PublishEvent(std::uint8_t kind, const std::string& object, std::uint64_t scan_id) {
    ASSERT_TRUE(events_.Publish(CellEventMsg(kind, object, scan_id)));
  }
  Inbox<msg::CandidatesPubSubType>& candidates() { return candidates_; }

 private:
  services::ServiceConfig config_;
  services::DdsNode service_node_;
  services::DdsNode cell_node_;
  services::DecisionService decision_;
  services::Writer<services::RawPubSubType<msg::SupportGraphPubSubType>> graphs_;
  services::Writer<msg::CellEventPubSubType> events_;
  Inbox<msg::CandidatesPubSubType> candidates_;
};

// A recorded graph with one boolean byte set to 2: Fast CDR throws while deserialising it.
std::vector<std::uint8_t> GraphWithABooleanOfTwo(std::uint64_t scan_id) {
  msg::SupportGraph graph = StackGraph(scan_id);
  const auto plain = Serialize<msg::SupportGraphPubSubType>(graph);
  graph.objects()[1].is_static(!graph.objects()[1].is_static());
  auto flipped = Serialize<msg::SupportGraphPubSubType>(graph);
  EXPECT_EQ(plain.size(), flipped.size());
  size_t at = 0;
  while (at < plain.size() && plain[at] == flipped[at]) ++at;
  EXPECT_LT(at, plain.size()) << "the boolean's byte";
  flipped[at] = 2;
  return flipped;
}

TEST(HostileInputTest, AGraphWhoseBooleanByteIsTwoIsDroppedNotFatal) {
  const auto bad = GraphWithABooleanOfTwo(1);
  // The guarded type drops it where the generated one would throw into Fast DDS's thread.
  services::internal::GuardedPubSubType<msg::SupportGraphPubSubType> guarded;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bad.size()));
  std::memcpy(payload.data, bad.data(), bad.size());
  payload.length = static_cast<std::uint32_t>(bad.size());
  msg::SupportGraph out;
  msg::SupportGraphPubSubType generated;
  EXPECT_ANY_THROW(generated.deserialize(&payload, &out)) << "the sample is malformed as Fast CDR sees it";
  const auto before = services::MalformedSamples();
  EXPECT_FALSE(guarded.deserialize(&payload, &out));
  EXPECT_EQ(services::MalformedSamples(), before + 1);

  // Over DDS, into the real decision service: it survives and decides the next scan.
  Cell cell(18);
  cell.PublishGraph(bad);
  cell.PublishGraph(Serialize<msg::SupportGraphPubSubType>(StackGraph(2)));
  const auto next = cell.candidates().WaitFor([](const msg::Candidates& c) { return c.scan_id() == 2; });
  ASSERT_TRUE(next);
  EXPECT_EQ(next->status().code(), msg::Status_Constants::OK) << next->status().reason();
  EXPECT_FALSE(cell.candidates().WaitFor([](const msg::Candidates& c) { return c.scan_id() == 1; }, 200ms));
  EXPECT_GE(services::MalformedSamples(), before + 2);
}

TEST(HostileInputTest, ACellEventThatDoesNotMatchTheRankingWithdrawsNothing) {
  Cell cell(19);
  cell.PublishGraph(Serialize<msg::SupportGraphPubSubType>(StackGraph(1)));
  const auto decided = cell.candidates().WaitFor([](const msg::Candidates& c) { return c.scan_id() == 1; });
  ASSERT_TRUE(decided);
  ASSERT_EQ(decided->status().code(), msg::Status_Constants::OK);
  const auto withdrawn = [](const msg::Candidates& c) {
    return c.status().code() == msg::Status_Constants::STALE_INPUT;
  };
  cell.PublishEvent(msg::CellEvent_Constants::OBJECT_REMOVED, "ghost", 1);       // no such candidate
  cell.PublishEvent(msg::CellEvent_Constants::OBJECT_REMOVED, "top", 7);         // another scan
  cell.PublishEvent(msg::CellEvent_Constants::GRASP_FAILED, "top\n\x1b[2J", 1);  // control bytes in the id
  EXPECT_FALSE(cell.candidates().WaitFor(withdrawn, 500ms)) << "a mismatched event withdrew the ranking";
  cell.PublishEvent(msg::CellEvent_Constants::OBJECT_REMOVED, "top", 1);
  const auto genuine = cell.candidates().WaitFor(withdrawn);
  ASSERT_TRUE(genuine) << "the genuine event withdraws it";
  EXPECT_NE(genuine->status().reason().find("removed \"top\""), std::string::npos);
}

TEST(HostileInputTest, ACloudWhoseSizesWrapIn64BitsIsRefusedBeforeAnyAllocation) {
  sensor_msgs::msg::PointCloud2 cloud =
      services::ToPointCloud2(std::vector<Eigen::Vector3f>(1), std::vector<float>(1), 1, 1, "kinect", Clock::now());
  cloud.width(65537);
  cloud.height(65536);
  cloud.point_step(4294901761u);  // 65537 · 65536 · point_step wraps to 65536 in 64 bits
  cloud.data(std::vector<std::uint8_t>(65536));
  EXPECT_TRUE(ThrowsInputError([&] { services::FromPointCloud2(cloud); }, {"\"kinect\"", "point_step 4294901761"}));
  cloud.point_step(16);
  EXPECT_TRUE(ThrowsInputError([&] { services::FromPointCloud2(cloud); }, {"65537 × 65536 points, more than"}));
}

TEST(HostileInputTest, HealthReportsAWorkerStuckOnOneInput) {
  const auto config = LoopbackConfig(24);
  services::DdsNode node(config.dds, "test-health");
  services::HealthReporter health(node, "decision", std::chrono::seconds(10), std::chrono::milliseconds(50));
  health.Ready();
  health.Working(9);
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK) << "busy, not yet stuck";
  std::this_thread::sleep_for(std::chrono::milliseconds(120));
  const msg::Health stuck = health.Snapshot();
  EXPECT_EQ(stuck.state(), msg::Health_Constants::DEGRADED);
  EXPECT_NE(stuck.detail().find("stuck: working on scan 9 for"), std::string::npos) << stuck.detail();
  health.Answered(9, 120.0, true, "");
  EXPECT_EQ(health.Snapshot().state(), msg::Health_Constants::OK);
  EXPECT_EQ(health.Snapshot().interface_version(), msg::Health_Constants::INTERFACE_VERSION);
  EXPECT_EQ(health.Snapshot().software_version(), services::Version());
}

TEST(HostileInputTest, StringsFromTheWireAreEscapedBeforeTheyAreLogged) {
  EXPECT_EQ(services::EscapeForLog(std::string("a\0b\n\x1b", 5)), "a\\x00b\\x0a\\x1b");
  EXPECT_EQ(services::EscapeForLog("\\"), "\\x5c");
  EXPECT_EQ(services::EscapeForLog(std::string(1000, 'x'), 10), std::string(10, 'x') + "…");
}

}  // namespace
}  // namespace pilesafe::test
