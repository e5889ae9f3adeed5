// DDS Security over real Fast DDS (docs/operations.md, "DDS Security"): the services as
// pilesafed runs them, secured with the files deploy/dds/security/make_identities.sh makes,
// beside an operator and an arm with their own identities and three intruders: one without
// security, one with a certificate of another CA, and one with the arm's real certificate
// and key but permissions it signed itself. Domains 82–84 (one per test: the tests run in
// parallel), the loopback profile.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "services/decision/decision_service.h"
#include "services/refiner/refiner_service.h"
#include "services/support/support_service.h"
#include "tests/integration/dds_test_helpers.h"

namespace pilesafe::test {
namespace {

namespace fs = std::filesystem;
namespace msg = pilesafe_msgs::msg;

void Shell(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

// The cell's files, a rogue CA's, and the forged set: the cell's CA and the arm's stolen
// certificate and key, with the rogue CA as permissions CA and a grant of every topic.
class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("pilesafe_security_test_" + std::to_string(getpid())));
    const fs::path& root = *root_;
    fs::remove_all(root);
    const std::string script = std::string(PILESAFE_SOURCE_DIR) + "/deploy/dds/security/make_identities.sh";
    Shell(script + " " + (root / "cell").string() + " pilesafed operator arm 2>/dev/null");
    Shell(script + " " + (root / "rogue").string() + " arm operator 2>/dev/null");
    const fs::path forged = root / "forged";
    fs::create_directories(forged);
    for (const char* file : {"ca.pem", "arm.pem", "arm_key.pem"}) fs::copy_file(root / "cell" / file, forged / file);
    fs::copy_file(root / "rogue" / "ca.pem", forged / "permissions_ca.pem");
    fs::copy_file(root / "rogue" / "governance.p7s", forged / "governance.p7s");
    std::ofstream(forged / "grant.xml") << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds><permissions><grant name="arm"><subject_name>CN=arm, O=pilesafe, C=SE</subject_name>
<validity><not_before>2020-01-01T00:00:00</not_before><not_after>2040-01-01T00:00:00</not_after></validity>
<allow_rule><domains><id_range><min>0</min><max>230</max></id_range></domains>
<publish><topics><topic>*</topic></topics></publish><subscribe><topics><topic>*</topic></topics></subscribe>
</allow_rule><default>DENY</default></grant></permissions></dds>
)";
    Shell("cd " + forged.string() + " && openssl smime -sign -in grant.xml -text -out permissions_arm.p7s -signer " +
          (root / "rogue" / "ca.pem").string() + " -inkey " + (root / "rogue" / "ca_key.pem").string());
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  // A loopback config on `domain`, secured as `identity` of `dir` (cell, rogue, forged) or not.
  static services::ServiceConfig Config(int domain, const std::string& dir = "", const std::string& identity = "") {
    services::ServiceConfig config = LoopbackConfig(domain);
    if (!dir.empty()) config.dds.security = services::DdsSettings::Security{(*root_ / dir).string(), identity};
    return config;
  }

  static fs::path* root_;
};
fs::path* SecurityTest::root_ = nullptr;

// The secured services of pilesafed, an operator publishing detections and an arm reading
// candidates and reporting removals, all with the cell's identities.
class SecuredCell {
 public:
  SecuredCell(const services::ServiceConfig& services, const services::ServiceConfig& operator_config,
              const services::ServiceConfig& arm_config)
      : logger_(services::MakeLogger("test", "warn")),
        services_node_(services.dds, "pilesafed"),
        operator_node_(operator_config.dds, "operator"),
        arm_node_(arm_config.dds, "arm"),
        detected_(operator_node_.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected,
                                                                              services::profiles::kObjects)),
        events_(arm_node_.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents,
                                                                 services::profiles::kObjects)),
        candidates_(arm_node_, services::topics::kCandidates, services::profiles::kCandidates),
        refiner_(services_node_, services, logger_),
        support_(services_node_, services, logger_),
        decision_(services_node_, services, logger_) {
    EXPECT_TRUE(WaitMatched([&] { return detected_.matched(); }, 1, 20s));
    EXPECT_TRUE(WaitMatched([&] { return candidates_.matched(); }, 1, 20s));
    EXPECT_TRUE(WaitMatched([&] { return events_.matched(); }, 1, 20s));
  }

  void Publish(std::uint64_t scan_id) {
    ASSERT_TRUE(detected_.Publish(
        services::ToDetectedMsg(ReadTestScene("stack_of_three.json"), scan_id, services::Clock::now())));
  }
  void Removed(const std::string& object, std::uint64_t scan_id) {
    ASSERT_TRUE(events_.Publish(CellEventMsg(msg::CellEvent_Constants::OBJECT_REMOVED, object, scan_id)));
  }
  Inbox<msg::CandidatesPubSubType>& candidates() { return candidates_; }
  std::optional<msg::Candidates> RankingFor(std::uint64_t scan_id, std::chrono::milliseconds timeout = 20s) {
    return candidates_.WaitFor([&](const msg::Candidates& c) { return c.scan_id() == scan_id && !c.ranking().empty(); },
                               timeout);
  }
  std::optional<msg::Candidates> WithdrawalOf(std::uint64_t scan_id, std::chrono::milliseconds timeout) {
    return candidates_.WaitFor([&](const msg::Candidates& c) { return c.scan_id() == scan_id && c.ranking().empty(); },
                               timeout);
  }

 private:
  std::shared_ptr<spdlog::logger> logger_;
  services::DdsNode services_node_;
  services::DdsNode operator_node_;
  services::DdsNode arm_node_;
  services::Writer<msg::DetectedObjectsPubSubType> detected_;
  services::Writer<msg::CellEventPubSubType> events_;
  Inbox<msg::CandidatesPubSubType> candidates_;
  services::RefinerService refiner_;
  services::SupportService support_;
  services::DecisionService decision_;
};

// An intruder: reads candidates, writes detections and cell events, on its own participant.
struct Intruder {
  explicit Intruder(const services::ServiceConfig& config)
      : node(config.dds, "intruder"),
        candidates(node, services::topics::kCandidates, services::profiles::kCandidates),
        detected(node.CreateWriter<msg::DetectedObjectsPubSubType>(services::topics::kDetected,
                                                                   services::profiles::kObjects)),
        events(
            node.CreateWriter<msg::CellEventPubSubType>(services::topics::kCellEvents, services::profiles::kObjects)) {}
  services::DdsNode node;
  Inbox<msg::CandidatesPubSubType> candidates;
  services::Writer<msg::DetectedObjectsPubSubType> detected;
  services::Writer<msg::CellEventPubSubType> events;
};

// What an intruder must not achieve while the secured cell works: read a ranking, have a
// detection of its own ranked, or withdraw the ranking with a forged removal.
void ExpectLockedOut(SecuredCell& cell, Intruder& intruder, std::uint64_t scan) {
  intruder.detected.Publish(
      services::ToDetectedMsg(ReadTestScene("stack_of_three.json"), scan + 1000, services::Clock::now()));
  cell.Publish(scan);
  const auto ranking = cell.RankingFor(scan);
  ASSERT_TRUE(ranking) << "the secured cell gave no ranking";
  EXPECT_FALSE(cell.RankingFor(scan + 1000, 2s)) << "the intruder's detection was ranked";
  for (const auto& read : intruder.candidates.messages()) {
    EXPECT_NE(read.scan_id(), scan) << "the intruder read the cell's candidates";
  }
  const std::string best = ranking->ranking()[0].id();
  intruder.events.Publish(CellEventMsg(msg::CellEvent_Constants::OBJECT_REMOVED, best, scan));
  EXPECT_FALSE(cell.WithdrawalOf(scan, 3s)) << "the intruder's cell event withdrew the ranking";
  cell.Removed(best, scan);  // the arm's own report does
  EXPECT_TRUE(cell.WithdrawalOf(scan, 10s));
}

TEST_F(SecurityTest, TheSecuredCellRanksAndIgnoresAParticipantWithoutSecurity) {
  SecuredCell cell(Config(82, "cell", "pilesafed"), Config(82, "cell", "operator"), Config(82, "cell", "arm"));
  Intruder intruder(Config(82));
  ExpectLockedOut(cell, intruder, 1);
}

TEST_F(SecurityTest, ACertificateOfAnotherCaIsNotAdmitted) {
  SecuredCell cell(Config(83, "cell", "pilesafed"), Config(83, "cell", "operator"), Config(83, "cell", "arm"));
  Intruder intruder(Config(83, "rogue", "operator"));
  ExpectLockedOut(cell, intruder, 2);
}

TEST_F(SecurityTest, TheArmMayNotPublishCandidatesNorForgeItsPermissions) {
  SecuredCell cell(Config(84, "cell", "pilesafed"), Config(84, "cell", "operator"), Config(84, "cell", "arm"));
  // With the cell's own files the arm's stack refuses to make the writer.
  services::DdsNode arm(Config(84, "cell", "arm").dds, "arm-2");
  EXPECT_THROW(
      arm.CreateWriter<msg::CandidatesPubSubType>(services::topics::kCandidates, services::profiles::kCandidates),
      services::DdsError);
  // With permissions it signed itself its stack makes it, but nobody in the cell accepts them
  // (only the intruder's own reader matches it).
  Intruder intruder(Config(84, "forged", "arm"));
  auto writer = intruder.node.CreateWriter<msg::CandidatesPubSubType>(services::topics::kCandidates,
                                                                      services::profiles::kCandidates);
  msg::Candidates fake;
  fake.scan_id(999);
  msg::Candidate candidate;
  candidate.id("bottom");
  candidate.p_safe(1.0);
  fake.ranking().push_back(candidate);
  writer.Publish(fake);
  ExpectLockedOut(cell, intruder, 3);
  EXPECT_FALSE(cell.candidates().WaitFor([](const msg::Candidates& c) { return c.scan_id() == 999; }, 1s));
}

TEST_F(SecurityTest, MissingFilesAndBadIdentitiesAreConfigErrors) {
  const std::string json = R"({"dds": {"domain_id": 82, "participant_profile": "pilesafe_loopback",
                                        "security": {"dir": "no_such_folder", "identity": "arm"}}})";
  try {
    services::ParseServiceConfig(json, "secured.json", root_->string());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_folder/ca.pem does not exist"), std::string::npos) << e.what();
  }
  const std::string traversal = R"({"dds": {"security": {"dir": "cell", "identity": "../rogue/arm"}}})";
  EXPECT_THROW(services::ParseServiceConfig(traversal, "secured.json", root_->string()), InputError);
  const std::string good = R"({"dds": {"security": {"dir": "cell", "identity": "arm"}}})";
  EXPECT_EQ(services::ParseServiceConfig(good, "secured.json", root_->string()).dds.security->identity, "arm");
}

}  // namespace
}  // namespace pilesafe::test
