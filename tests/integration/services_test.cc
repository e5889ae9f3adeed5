// The services over real Fast DDS (loopback profile, a domain per test): a detection goes in,
// candidates come out, and every safety rule of docs/design.md's "DDS" section holds.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "core/decide/cso_decision.h"
#include "core/sim/range_sensor.h"
#include "core/support/support_analyzer.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "services/common/point_cloud.h"
#include "services/decision/decision_service.h"
#include "services/refiner/refiner_service.h"
#include "services/support/support_service.h"
#include "tests/common/learn_helpers.h"
#include "tests/common/test_helpers.h"
#include "tests/integration/dds_test_helpers.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace pilesafe::test {
namespace {

namespace msg = pilesafe_msgs::msg;
using services::Clock;

/// The three services in one participant (as pilesafed runs them), and the cell's side: a
/// detection writer, a candidates inbox, a cell-event writer and a health inbox.
class Pipeline {
 public:
  explicit Pipeline(int domain, const std::string& sections = "",
                    services::DecisionService::Stage decide = services::DecisionService::DefaultStage())
      : config_(LoopbackConfig(domain, sections)),
        logger_(services::MakeLogger("test", "warn")),
        services_node_(config_.dds, "test-services"),
        cell_node_(config_.dds, "test-cell"),
        detected_(cell_node_.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected,
                                                                          services::profiles::kObjects)),
        events_(cell_node_.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents,
                                                                  services::profiles::kObjects)),
        candidates_(cell_node_, services::topics::kCandidates, services::profiles::kCandidates),
        health_(cell_node_, services::topics::kHealth, services::profiles::kHealth) {
    if (config_.refiner.enabled)
      refiner_ = std::make_unique<services::RefinerService>(services_node_, config_, logger_);
    support_ = std::make_unique<services::SupportService>(services_node_, config_, logger_);
    decision_ = std::make_unique<services::DecisionService>(services_node_, config_, logger_, std::move(decide));
    EXPECT_TRUE(WaitMatched([&] { return detected_.matched(); }));
    EXPECT_TRUE(WaitMatched([&] { return candidates_.matched(); }));
  }
  ~Pipeline() {
    decision_.reset();
    support_.reset();
    refiner_.reset();
  }

  const services::ServiceConfig& config() const { return config_; }
  const services::SupportService& support() const { return *support_; }
  void Publish(const Scene& scene, std::uint64_t scan_id, Clock::time_point stamp = Clock::now()) {
    ASSERT_TRUE(detected_.Publish(services::ToDetectedMsg(scene, scan_id, stamp)));
  }
  void Publish(const msg::DetectedObjects& message) { ASSERT_TRUE(detected_.Publish(message)); }
  void PublishEvent(std::uint8_t kind, const std::string& object, std::uint64_t scan_id) {
    ASSERT_TRUE(events_.Publish(CellEventMsg(kind, object, scan_id)));
  }
  /// The candidates for `scan_id` (the first that arrives), or nullopt after 10 s.
  std::optional<msg::Candidates> CandidatesFor(std::uint64_t scan_id) {
    return candidates_.WaitFor([&](const msg::Candidates& c) { return c.scan_id() == scan_id; });
  }
  Inbox<msg::CandidatesPubSubType>& candidates() { return candidates_; }
  Inbox<msg::HealthPubSubType>& health() { return health_; }
  services::DdsNode& cell_node() { return cell_node_; }

 private:
  services::ServiceConfig config_;
  std::shared_ptr<spdlog::logger> logger_;
  services::DdsNode services_node_;
  services::DdsNode cell_node_;
  services::Writer<msg::DetectedObjectsPubSubType> detected_;
  services::Writer<msg::CellEventPubSubType> events_;
  Inbox<msg::CandidatesPubSubType> candidates_;
  Inbox<msg::HealthPubSubType> health_;
  std::unique_ptr<services::RefinerService> refiner_;
  std::unique_ptr<services::SupportService> support_;
  std::unique_ptr<services::DecisionService> decision_;
};

std::vector<std::string> RankedIds(const msg::Candidates& candidates) {
  std::vector<std::string> ids;
  for (const auto& c : candidates.ranking()) ids.push_back(c.id());
  return ids;
}

// The ranking the offline `pilesafe decide` computes on the same file, as the reference.
std::vector<std::string> OfflineRanking(const Scene& scene) {
  std::vector<std::string> ids;
  for (const auto& o : scene.objects) ids.push_back(o.id);
  SupportAnalyzer analyzer(BuildBodies(scene.objects, "test"),
                           {.contact_tolerance = scene.contact_tolerance, .friction_max = scene.friction_max});
  std::vector<std::string> out;
  for (const auto& r : DecideCso(analyzer, ids).ranking) out.push_back(ids[r.object]);
  return out;
}

TEST(ServicesTest, HandBuiltStackIsRankedTopFirstEndToEnd) {
  Pipeline pipeline(1);
  const Scene scene = ReadTestScene("stack_of_three.json");
  const auto stamp = Clock::now() - 250ms;
  pipeline.Publish(scene, 1, stamp);
  const auto candidates = pipeline.CandidatesFor(1);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::OK) << candidates->status().reason();
  EXPECT_EQ(candidates->mode(), "cso");
  EXPECT_EQ(RankedIds(*candidates), (std::vector<std::string>{"top", "middle", "bottom"}));
  EXPECT_EQ(RankedIds(*candidates), OfflineRanking(scene));
  ASSERT_EQ(candidates->ranking().size(), 3u);
  EXPECT_EQ(candidates->ranking()[0].p_safe(), 1.0);
  EXPECT_EQ(candidates->ranking()[2].would_move(), (std::vector<std::string>{"middle", "top"}));
  // The scan's stamp travels with the decision, so the arm can judge its age.
  EXPECT_EQ(services::FromTime(candidates->header().stamp()), std::chrono::time_point_cast<Clock::duration>(stamp));
}

TEST(ServicesTest, EveryHandBuiltSceneMatchesTheOfflineDecision) {
  Pipeline pipeline(2);
  std::uint64_t scan = 1;
  for (const char* file : {"plank_across_gap.json", "plank_over_one_support.json", "plank_on_tall_box.json",
                           "two_planks_leaning.json", "slope_stopper_mu08.json", "slope_stopper_mu05.json"}) {
    SCOPED_TRACE(file);
    const Scene scene = ReadTestScene(file);
    pipeline.Publish(scene, scan);
    const auto candidates = pipeline.CandidatesFor(scan);
    ASSERT_TRUE(candidates);
    EXPECT_EQ(RankedIds(*candidates), OfflineRanking(scene));
    const bool safe = !candidates->ranking().empty() && candidates->ranking()[0].expected_cost() == 0.0;
    EXPECT_EQ(candidates->status().code(), safe ? msg::Status_Constants::OK : msg::Status_Constants::NO_SAFE_OBJECT);
    ++scan;
  }
}

TEST(ServicesTest, ALateJoiningArmControllerGetsOnlyTheLatestCandidates) {
  Pipeline pipeline(3);
  const Scene scene = ReadTestScene("stack_of_three.json");
  pipeline.Publish(scene, 1);
  ASSERT_TRUE(pipeline.CandidatesFor(1));
  pipeline.Publish(scene, 2);
  ASSERT_TRUE(pipeline.CandidatesFor(2));

  Inbox<msg::CandidatesPubSubType> late(pipeline.cell_node(), services::topics::kCandidates,
                                        services::profiles::kCandidates);
  const auto got = late.WaitFor([](const msg::Candidates&) { return true; });
  ASSERT_TRUE(got);
  EXPECT_EQ(got->scan_id(), 2u);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(late.messages().size(), 1u);
}

TEST(ServicesTest, AnOldScanIsStale) {
  Pipeline pipeline(4, R"("decision": {"max_age_s": 1.0})");
  pipeline.Publish(ReadTestScene("stack_of_three.json"), 7, Clock::now() - 30s);
  const auto candidates = pipeline.CandidatesFor(7);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::STALE_INPUT);
  EXPECT_NE(candidates->status().reason().find("more than the allowed 1.000 s"), std::string::npos)
      << candidates->status().reason();
  EXPECT_TRUE(candidates->ranking().empty());
}

// A sensor that stops, or a network between it and the decision service that fails: the
// ranking in force is withdrawn when its scan becomes older than decision.max_age_s.
TEST(ServicesTest, ARankingAgesOutWhenNoNewerScanIsDecided) {
  Pipeline pipeline(18, R"("decision": {"max_age_s": 1.5})");
  const auto stamp = Clock::now();
  pipeline.Publish(ReadTestScene("stack_of_three.json"), 7, stamp);
  const auto ranked = pipeline.CandidatesFor(7);
  ASSERT_TRUE(ranked);
  ASSERT_EQ(ranked->status().code(), msg::Status_Constants::OK) << ranked->status().reason();
  const auto withdrawn = pipeline.candidates().WaitFor(
      [](const msg::Candidates& c) { return c.status().code() == msg::Status_Constants::STALE_INPUT; }, 5s);
  const auto at = Clock::now();
  ASSERT_TRUE(withdrawn) << "the ranking of scan 7 was never withdrawn";
  EXPECT_GE(at - stamp, 1500ms) << "withdrawn before its scan was 1.5 s old";
  EXPECT_EQ(withdrawn->scan_id(), 7u);
  EXPECT_GT(withdrawn->decision_id(), ranked->decision_id());
  EXPECT_TRUE(withdrawn->ranking().empty());
  EXPECT_NE(withdrawn->status().reason().find("scan 7: the ranking aged out"), std::string::npos)
      << withdrawn->status().reason();
  // A newer scan is ranked again.
  pipeline.Publish(ReadTestScene("stack_of_three.json"), 8, Clock::now());
  const auto again = pipeline.CandidatesFor(8);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status().code(), msg::Status_Constants::OK);
}

TEST(ServicesTest, ASupersededScanIsNeverPublishedOverANewerDecision) {
  Pipeline pipeline(5);
  const Scene scene = ReadTestScene("stack_of_three.json");
  const auto now = Clock::now();
  pipeline.Publish(scene, 10, now);
  ASSERT_TRUE(pipeline.CandidatesFor(10));
  pipeline.Publish(scene, 9, now - 100ms);  // taken before scan 10, arrives after it was decided
  const auto health = pipeline.health().WaitFor([](const msg::Health& h) {
    return h.service() == "decision" && h.last_scan_id() == 9 && h.detail().starts_with("STALE_INPUT");
  });
  ASSERT_TRUE(health) << "the decision service did not report scan 9 as stale";
  EXPECT_EQ(health->rejected(), 1u);
  for (const auto& c : pipeline.candidates().messages()) EXPECT_NE(c.scan_id(), 9u);
  // A sensor process that restarts counts from 1 again: its scans are new, not stale.
  pipeline.Publish(scene, 1, Clock::now());
  const auto restarted = pipeline.CandidatesFor(1);
  ASSERT_TRUE(restarted);
  EXPECT_EQ(restarted->status().code(), msg::Status_Constants::OK);
}

TEST(ServicesTest, PenetrationLeftAfterRefinementIsInconsistent) {
  // Refinement off: the support service reads the detection as it is.
  Pipeline pipeline(6, R"("support": {"input": "detected"}, "refiner": {"enabled": false})");
  Scene scene = ReadTestScene("stack_of_three.json");
  scene.objects[2].pose.p_WB.z() -= 0.05;  // "middle" sinks 5 cm into "bottom"
  pipeline.Publish(scene, 3);
  const auto candidates = pipeline.CandidatesFor(3);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::INCONSISTENT_INPUT);
  EXPECT_NE(candidates->status().reason().find("\"middle\""), std::string::npos) << candidates->status().reason();
  EXPECT_TRUE(candidates->ranking().empty());
}

TEST(ServicesTest, TheRefinerResolvesThePenetrationItCan) {
  Pipeline pipeline(7);
  Scene scene = ReadTestScene("stack_of_three.json");
  scene.objects[2].pose.p_WB.z() -= 0.05;
  pipeline.Publish(scene, 3);
  const auto candidates = pipeline.CandidatesFor(3);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::OK) << candidates->status().reason();
  EXPECT_EQ(RankedIds(*candidates), (std::vector<std::string>{"top", "middle", "bottom"}));
}

TEST(ServicesTest, InvalidInputIsRejectedByNameAndTheServicesGoOn) {
  Pipeline pipeline(8);
  const Scene good = ReadTestScene("stack_of_three.json");
  struct Case {
    const char* what;
    std::function<void(Scene*)> spoil;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {"NaN position", [](Scene* s) { s->objects[1].pose.p_WB.x() = std::nan(""); }, "\"bottom\""},
      {"zero size", [](Scene* s) { std::get<Box>(s->objects[2].shape).size.y() = 0.0; }, "\"middle\""},
      {"duplicate id", [](Scene* s) { s->objects[3].id = "middle"; }, "\"middle\""},
      {"zero quaternion", [](Scene* s) { s->objects[3].pose.q_WB.coeffs().setZero(); }, "\"top\""},
  };
  std::uint64_t scan = 1;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    Scene bad = good;
    c.spoil(&bad);
    pipeline.Publish(bad, scan);
    const auto candidates = pipeline.CandidatesFor(scan);
    ASSERT_TRUE(candidates);
    EXPECT_EQ(candidates->status().code(), msg::Status_Constants::INVALID_INPUT);
    EXPECT_NE(candidates->status().reason().find(c.reason), std::string::npos) << candidates->status().reason();
    EXPECT_TRUE(candidates->ranking().empty());
    ++scan;
  }
  // An unknown shape kind and an absurd object count, straight in the message.
  auto message = services::ToDetectedMsg(good, scan, Clock::now());
  message.objects()[1].shape().kind(42);
  pipeline.Publish(message);
  auto candidates = pipeline.CandidatesFor(scan);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::INVALID_INPUT);
  EXPECT_NE(candidates->status().reason().find("unknown shape kind 42"), std::string::npos);
  ++scan;
  message = services::ToDetectedMsg(good, scan, Clock::now());
  message.objects().resize(Scene::kMaxObjects + 1, message.objects()[1]);
  pipeline.Publish(message);
  candidates = pipeline.CandidatesFor(scan);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::INVALID_INPUT);
  EXPECT_NE(candidates->status().reason().find("10001 objects"), std::string::npos) << candidates->status().reason();
  ++scan;
  // And the services still answer a good scan.
  pipeline.Publish(good, scan);
  candidates = pipeline.CandidatesFor(scan);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::OK);
}

TEST(ServicesTest, AnIncompleteDetectionIsRefusedWithoutAModel) {
  Pipeline pipeline(9, R"("support": {"model": "none"})");
  Scene scene = ReadTestScene("stack_of_three.json");
  scene.complete = false;
  pipeline.Publish(scene, 1);
  const auto candidates = pipeline.CandidatesFor(1);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::INVALID_INPUT);
  EXPECT_EQ(candidates->mode(), "icso");
  EXPECT_NE(candidates->status().reason().find("support classifier"), std::string::npos)
      << candidates->status().reason();
}

// ICSO over DDS: the Kinect's mounting (latched) and cloud, then an incomplete detection
// with the cloud's stamp; the decision comes from the classifier and the possible worlds.
TEST(ServicesTest, AnIncompleteDetectionIsDecidedFromTheCloudOfItsScan) {
  const std::string model = ::testing::TempDir() + "/services_test_model.json";
  test::LowerSupportsHigherClassifier().Save(model);
  // Safe: more likely than not (the test classifier is not confident enough for the default 0.9).
  Pipeline pipeline(
      13,
      fmt::format(R"("support": {{"model": "{}", "cloud_wait_s": 0.5}}, "decision": {{"p_safe_min": 0.5}})", model));
  services::DdsNode sensor_node(pipeline.config().dds, "test-kinect");
  auto mounting = sensor_node.CreateWriter<geometry_msgs::msg::PoseStampedPubSubType>(
      services::topics::Mounting("kinect"), services::profiles::kLatched);
  auto points = sensor_node.CreateWriter<sensor_msgs::msg::PointCloud2PubSubType>(services::topics::Points("kinect"),
                                                                                  services::profiles::kSensorData);
  ASSERT_TRUE(WaitMatched([&] { return mounting.matched(); }));
  ASSERT_TRUE(WaitMatched([&] { return points.matched(); }));
  const Pose X_WS = DefaultSensorPose();
  ASSERT_TRUE(mounting.Publish(services::ToPoseStamped(X_WS, "world", Clock::now())));
  // The mounting and the cloud travel on topics of their own: the detection comes after both.
  ASSERT_TRUE(WaitMatched([&] { return pipeline.support().has_mounting() ? 1 : 0; }));

  Scene scene = ReadTestScene("stack_of_three.json");
  const RangeSensor kinect = SensorByName("kinect");
  const RangeScan scan = SimulateScan(scene, kinect, X_WS, 1);
  scene.complete = false;
  const auto stamp = Clock::now();
  ASSERT_TRUE(points.Publish(
      services::ToPointCloud2(scan.points_S, scan.intensity, kinect.width, kinect.height, "kinect", stamp)));
  ASSERT_TRUE(WaitMatched([&] { return pipeline.support().latest_cloud_points() > 0 ? 1 : 0; }));
  pipeline.Publish(scene, 1, stamp);
  auto candidates = pipeline.CandidatesFor(1);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->mode(), "icso");
  ASSERT_EQ(candidates->status().code(), msg::Status_Constants::OK) << candidates->status().reason();
  ASSERT_EQ(candidates->ranking().size(), 3u);
  EXPECT_EQ(candidates->ranking()[0].id(), "top");
  EXPECT_EQ(candidates->ranking()[2].id(), "bottom");
  EXPECT_GT(candidates->ranking()[0].p_safe(), 0.5);

  // A detection whose scan's cloud never comes: refused, saying so, after the wait. (Its stamp
  // is no more than decision.max_future_s ahead of the clock.)
  pipeline.Publish(scene, 2, stamp + std::chrono::milliseconds(800));
  candidates = pipeline.CandidatesFor(2);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(candidates->status().code(), msg::Status_Constants::INVALID_INPUT);
  EXPECT_NE(candidates->status().reason().find("no kinect point cloud"), std::string::npos)
      << candidates->status().reason();
}

TEST(ServicesTest, ACandidateCarriesWhatTheArmNeeds) {
  Pipeline pipeline(14);
  Scene scene = ReadTestScene("stack_of_three.json");
  const int top = *scene.FindObject("top");
  scene.objects[top].pose_covariance = DiagonalPoseCovariance(0.01, 0.5 * M_PI / 180.0);
  pipeline.Publish(scene, 1);
  const auto candidates = pipeline.CandidatesFor(1);
  ASSERT_TRUE(candidates);
  ASSERT_EQ(candidates->status().code(), msg::Status_Constants::OK) << candidates->status().reason();
  EXPECT_EQ(candidates->header().frame_id(), "world");
  EXPECT_TRUE(candidates->unexplained().empty());
  EXPECT_TRUE(candidates->two_arm().empty());
  const msg::Candidate& best = candidates->ranking().front();
  ASSERT_EQ(best.id(), "top");
  EXPECT_EQ(best.object_class(), "box");
  EXPECT_EQ(best.shape().kind(), msg::Shape_Constants::BOX);
  const Eigen::Vector3d size = std::get<Box>(scene.objects[top].shape).size;
  EXPECT_EQ(best.shape().size().x(), size.x());
  EXPECT_EQ(best.shape().size().z(), size.z());
  // The settle leaves an object resting where it was detected within Bullet's margin.
  const auto& p = best.pose().pose().position();
  EXPECT_TRUE(VectorsNear(Eigen::Vector3d(p.x(), p.y(), p.z()), scene.objects[top].pose.p_WB, 2e-3));
  EXPECT_NEAR(best.pose().pose().orientation().w(), scene.objects[top].pose.q_WB.w(), 1e-3);
  EXPECT_EQ(best.pose().covariance(), scene.objects[top].pose_covariance);
  EXPECT_GE(best.samples(), 16u) << "decision.samples_min";
  EXPECT_EQ(best.p_safe(), 1.0);
}

TEST(ServicesTest, NothingSafeOffersTheTwoArmPairsOverDds) {
  Pipeline pipeline(15);
  const Scene scene = ReadTestScene("two_planks_leaning.json");
  pipeline.Publish(scene, 1);
  const auto candidates = pipeline.CandidatesFor(1);
  ASSERT_TRUE(candidates);
  ASSERT_EQ(candidates->status().code(), msg::Status_Constants::NO_SAFE_OBJECT) << candidates->status().reason();
  std::vector<std::string> ids;
  for (const auto& o : scene.objects) ids.push_back(o.id);
  const SupportAnalyzer analyzer(BuildBodies(scene.objects, "test"),
                                 {.contact_tolerance = scene.contact_tolerance, .friction_max = scene.friction_max});
  std::vector<std::string> expected, received;
  for (const auto& pair : DecideCso(analyzer, ids).two_arm) expected.push_back(ids[pair.remove] + "/" + ids[pair.hold]);
  for (const auto& pair : candidates->two_arm()) received.push_back(pair.remove() + "/" + pair.hold());
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(received, expected);
}

TEST(ServicesTest, AnInternalFailureIsInternalErrorAndTheServiceGoesOn) {
  std::atomic<int> calls{0};
  Pipeline pipeline(16, "", [&](const SupportGraph& graph, const DecisionSettings& settings) {
    if (calls++ == 0) throw std::runtime_error("injected failure");
    return RunDecisionStage(graph, settings);
  });
  const Scene scene = ReadTestScene("stack_of_three.json");
  pipeline.Publish(scene, 1);
  const auto failed = pipeline.CandidatesFor(1);
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->status().code(), msg::Status_Constants::INTERNAL_ERROR);
  EXPECT_NE(failed->status().reason().find("scan 1: internal error in the decision: injected failure"),
            std::string::npos)
      << failed->status().reason();
  EXPECT_TRUE(failed->ranking().empty());
  pipeline.Publish(scene, 2);
  const auto next = pipeline.CandidatesFor(2);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->status().code(), msg::Status_Constants::OK) << next->status().reason();
}

TEST(ServicesTest, AScanStampedFarInTheFutureIsRefusedAndDoesNotSilenceTheCell) {
  Pipeline pipeline(17);
  const Scene scene = ReadTestScene("stack_of_three.json");
  pipeline.Publish(scene, 1, Clock::now() + std::chrono::hours(24 * 365));
  const auto future = pipeline.CandidatesFor(1);
  ASSERT_TRUE(future);
  EXPECT_EQ(future->status().code(), msg::Status_Constants::INVALID_INPUT);
  EXPECT_NE(future->status().reason().find("ahead of this clock"), std::string::npos) << future->status().reason();
  pipeline.Publish(scene, 2);
  const auto next = pipeline.CandidatesFor(2);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->status().code(), msg::Status_Constants::OK) << next->status().reason();
}

TEST(ServicesTest, ARescanRequestWithdrawsTheRankingUntilANewerScan) {
  Pipeline pipeline(25);
  const Scene scene = ReadTestScene("stack_of_three.json");
  const auto t0 = Clock::now();
  pipeline.Publish(scene, 1, t0 - std::chrono::seconds(3));
  ASSERT_TRUE(pipeline.CandidatesFor(1));
  pipeline.PublishEvent(msg::CellEvent_Constants::RESCAN_REQUESTED, "", 1);
  const auto withdrawn = pipeline.candidates().WaitFor([](const msg::Candidates& c) {
    return c.scan_id() == 1 && c.status().code() == msg::Status_Constants::STALE_INPUT;
  });
  ASSERT_TRUE(withdrawn);
  EXPECT_NE(withdrawn->status().reason().find("rescan requested"), std::string::npos) << withdrawn->status().reason();
  // A scan taken before the request is stale; the first one taken after it is ranked.
  pipeline.Publish(scene, 2, t0 - std::chrono::seconds(2));
  const auto before = pipeline.CandidatesFor(2);
  ASSERT_TRUE(before);
  EXPECT_EQ(before->status().code(), msg::Status_Constants::STALE_INPUT);
  EXPECT_NE(before->status().reason().find("before the rescan"), std::string::npos) << before->status().reason();
  pipeline.Publish(scene, 3);
  const auto after = pipeline.CandidatesFor(3);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status().code(), msg::Status_Constants::OK) << after->status().reason();
}

TEST(ServicesTest, RemovingAnObjectWithdrawsTheRankingOfThatScan) {
  Pipeline pipeline(10);
  pipeline.Publish(ReadTestScene("stack_of_three.json"), 4);
  const auto first = pipeline.CandidatesFor(4);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status().code(), msg::Status_Constants::OK);
  pipeline.PublishEvent(msg::CellEvent_Constants::OBJECT_REMOVED, "top", 4);
  const auto withdrawn = pipeline.candidates().WaitFor([](const msg::Candidates& c) {
    return c.scan_id() == 4 && c.status().code() == msg::Status_Constants::STALE_INPUT;
  });
  ASSERT_TRUE(withdrawn);
  EXPECT_TRUE(withdrawn->ranking().empty());
  EXPECT_GT(withdrawn->decision_id(), first->decision_id());
  EXPECT_NE(withdrawn->status().reason().find("removed \"top\""), std::string::npos);
}

TEST(ServicesTest, EachAnswerIsDrawnOnTheMarkersTopicAndAWithdrawalClearsIt) {
  Pipeline pipeline(96);
  Inbox<visualization_msgs::msg::MarkerArrayPubSubType> markers(pipeline.cell_node(), services::topics::kMarkers,
                                                                services::profiles::kLatched);
  const auto text_is = [](const std::string& text) {
    return [text](const visualization_msgs::msg::MarkerArray& a) {
      return std::any_of(a.markers().begin(), a.markers().end(), [&](const auto& m) { return m.text() == text; });
    };
  };
  pipeline.Publish(ReadTestScene("stack_of_three.json"), 3);
  ASSERT_TRUE(pipeline.CandidatesFor(3));
  const auto drawn = markers.WaitFor(text_is("remove top"));
  ASSERT_TRUE(drawn) << "the ranking of scan 3 is drawn";
  EXPECT_EQ(drawn->markers().front().action(), visualization_msgs::msg::Marker_Constants::DELETEALL);
  EXPECT_EQ(drawn->markers().front().header().stamp().sec(), pipeline.CandidatesFor(3)->header().stamp().sec());

  pipeline.PublishEvent(msg::CellEvent_Constants::OBJECT_REMOVED, "top", 3);
  const auto cleared = markers.WaitFor([](const visualization_msgs::msg::MarkerArray& a) {
    return a.markers().size() == 2 && a.markers()[1].text().rfind("STALE_INPUT", 0) == 0;
  });
  ASSERT_TRUE(cleared) << "the withdrawal leaves no candidate drawn";
  EXPECT_EQ(cleared->markers()[0].action(), visualization_msgs::msg::Marker_Constants::DELETEALL);
}

TEST(ServicesTest, EveryServiceReportsItsHealth) {
  Pipeline pipeline(11);
  pipeline.Publish(ReadTestScene("stack_of_three.json"), 5);
  ASSERT_TRUE(pipeline.CandidatesFor(5));
  for (const char* service : {"refiner", "support", "decision"}) {
    SCOPED_TRACE(service);
    const auto health = pipeline.health().WaitFor(
        [&](const msg::Health& h) { return h.service() == service && h.last_scan_id() == 5; });
    ASSERT_TRUE(health);
    EXPECT_EQ(health->state(), msg::Health_Constants::OK);
    EXPECT_EQ(health->received(), 1u);
    EXPECT_EQ(health->published(), 1u);
    EXPECT_EQ(health->rejected(), 0u);
  }
}

// Resident set size of this process, bytes.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
// The sanitizer runtime's (GCC ships no header for it).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

/// The memory this process holds: resident pages, or under a sanitizer (AddressSanitizer's
/// quarantine keeps up to 256 MB of freed blocks resident, ThreadSanitizer's shadow grows with
/// every page touched) the bytes its allocator has handed out and not had back.
long HeldBytes() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return static_cast<long>(__sanitizer_get_current_allocated_bytes());
#else
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * sysconf(_SC_PAGESIZE);
#endif
}

TEST(ServicesTest, AThousandScansInARowDoNotLeakMemory) {
  Pipeline pipeline(12);
  const Scene scene = ReadTestScene("stack_of_three.json");
  long after_warmup = 0;
  for (std::uint64_t scan = 1; scan <= 1000; ++scan) {
    pipeline.Publish(scene, scan);
    const auto candidates = pipeline.CandidatesFor(scan);
    ASSERT_TRUE(candidates) << "no candidates for scan " << scan;
    ASSERT_EQ(candidates->status().code(), msg::Status_Constants::OK);
    if (scan == 100) {
      pipeline.candidates().Clear();
      after_warmup = HeldBytes();
    }
    if (scan % 100 == 0) pipeline.candidates().Clear();
  }
  const long growth = HeldBytes() - after_warmup;
  std::printf("memory growth from scan 100 to 1000: %.1f KiB\n", growth / 1024.0);
  // 900 scans of ~20 KB of messages each: a leak of one message per scan would be ~18 MB.
  EXPECT_LT(growth, 4l << 20);
}

}  // namespace
}  // namespace pilesafe::test
