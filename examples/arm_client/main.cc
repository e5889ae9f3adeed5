// pilesafe-arm-client: the smallest arm controller that follows pilesafe's contract
// (docs/interfaces.md). It waits for a ranking on rt/pilesafe/decision/candidates, "grasps" the
// first candidate when the status is OK (the first is then safe), and reports the removal on
// rt/pilesafe/cell/events. It uses Fast DDS and the generated types only, so an integrator can
// read it from top to bottom; the QoS comes from pilesafe's profiles file.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "core/common/data_dir.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_version.h"

namespace {

using namespace eprosima::fastdds::dds;
namespace msg = pilesafe_msgs::msg;

// The latest ranking, handed from the DDS listener to the arm's loop, and whether the decision
// service is alive (the candidates' liveliness: a lease of a few seconds, docs/interfaces.md).
class Inbox : public DataReaderListener {
 public:
  void on_data_available(DataReader* reader) override {
    msg::Candidates candidates;
    SampleInfo info;
    while (reader->take_next_sample(&candidates, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      latest_ = candidates;
      changed_.notify_all();
    }
  }
  void on_liveliness_changed(DataReader*, const LivelinessChangedStatus& status) override {
    std::lock_guard lock(mutex_);
    alive_ = status.alive_count > 0;
    if (!alive_) latest_.reset();  // a ranking from a dead decision service is not acted on
    std::printf("decision service %s\n", alive_ ? "alive" : "lost: waiting for it to come back");
    std::fflush(stdout);
    changed_.notify_all();
  }
  // The next ranking newer than `after`, or nothing when `deadline` passes.
  std::optional<msg::Candidates> Next(std::uint64_t after, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [&] { return latest_ && latest_->decision_id() > after; });
    if (!latest_ || latest_->decision_id() <= after) return std::nullopt;
    return latest_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<msg::Candidates> latest_;
  bool alive_ = false;
};

const char* StatusName(std::uint8_t code) {
  static const char* names[] = {
      "OK", "NO_SAFE_OBJECT", "STALE_INPUT", "INCONSISTENT_INPUT", "INVALID_INPUT", "INTERNAL_ERROR"};
  return code < std::size(names) ? names[code] : "an unknown status";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "A minimal arm controller for pilesafe: waits for candidates, takes the first one when the status is OK, "
      "and reports OBJECT_REMOVED (docs/interfaces.md). It moves no arm: the grasp is a wait."};
  std::uint32_t domain = 0;
  std::string qos_file;
  std::string profile = "pilesafe_cell";
  std::string security_dir;
  int removals = 0;
  double timeout_s = 0;
  double grasp_s = 0.5;
  int event_readers = 1;
  app.add_option("--domain", domain, "DDS domain of the cell")->capture_default_str()->check(CLI::Range(0, 230));
  app.add_option("--qos-file", qos_file, "Fast DDS XML profiles (default: pilesafe's, share/pilesafe/dds)");
  app.add_option("--profile", profile, "Participant profile")->capture_default_str();
  app.add_option("--security", security_dir,
                 "Join with DDS Security as identity \"arm\": the folder of ca.pem, arm.pem, arm_key.pem, "
                 "governance.p7s and permissions_arm.p7s (deploy/dds/security/make_identities.sh)");
  app.add_option("--removals", removals, "Stop after this many removals (0: run until SIGINT)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", timeout_s, "Give up, exit code 1, after this many seconds without a removal (0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--grasp-s", grasp_s, "How long the pretended grasp takes, seconds")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--event-readers", event_readers,
                 "Act only once this many readers of rt/pilesafe/cell/events have matched (the decision service, "
                 "and a recorder if one runs): an event written before its readers match is lost")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.set_version_flag("--version", std::string("pilesafe-arm-client ") + pilesafe::kVersion);
  CLI11_PARSE(app, argc, argv);

  auto* factory = DomainParticipantFactory::get_instance();
  try {
    if (qos_file.empty()) qos_file = (pilesafe::DataDir() / "dds" / "pilesafe_qos.xml").string();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (factory->load_XML_profiles_file(qos_file) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "cannot load the DDS profiles %s\n", qos_file.c_str());
    return 2;
  }
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "no participant profile %s in %s\n", profile.c_str(), qos_file.c_str());
    return 2;
  }
  if (!security_dir.empty()) {
    // The builtin plugins: PKI-DH authentication, access control, AES-GCM-GMAC cryptography.
    const auto file = [&](const std::string& name) {
      return "file://" + std::filesystem::absolute(std::filesystem::path(security_dir) / name).string();
    };
    auto& properties = qos.properties().properties();
    properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca.pem"));
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file("arm.pem"));
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file("arm_key.pem"));
    properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca.pem"));
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file("permissions_arm.p7s"));
    properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  DomainParticipant* participant = factory->create_participant(domain, qos);
  if (participant == nullptr) {
    std::fprintf(stderr, "cannot join DDS domain %u with profile %s%s\n", domain, profile.c_str(),
                 security_dir.empty() ? "" : " and the DDS Security files of --security");
    return 1;
  }
  TypeSupport candidates_type(new msg::CandidatesPubSubType());
  TypeSupport event_type(new msg::CellEventPubSubType());
  candidates_type.register_type(participant);
  event_type.register_type(participant);
  Topic* candidates_topic =
      participant->create_topic("rt/pilesafe/decision/candidates", candidates_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* events_topic =
      participant->create_topic("rt/pilesafe/cell/events", event_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Subscriber* subscriber = participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  Publisher* publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  // The profiles of the same names as the decision service's writer and reader: reliable,
  // transient local (a late arm gets the latest ranking), with the candidates' liveliness.
  Inbox inbox;
  DataReader* reader = subscriber->create_datareader_with_profile(
      candidates_topic, "candidates", &inbox, StatusMask::data_available() << StatusMask::liveliness_changed());
  DataWriter* events = publisher->create_datawriter_with_profile(events_topic, "objects");
  if (reader == nullptr || events == nullptr) {
    std::fprintf(stderr, "cannot create the candidates reader or the cell events writer (profiles in %s)\n",
                 qos_file.c_str());
    return 1;
  }

  int exit_code = 0;
  std::uint64_t last_decision = 0;
  auto deadline = [&] {
    return timeout_s > 0
               ? std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(timeout_s))
               : std::chrono::steady_clock::time_point::max();
  };
  auto give_up = deadline();
  for (int done = 0; removals == 0 || done < removals;) {
    const auto ranking = inbox.Next(last_decision, give_up);
    if (!ranking) {
      std::fprintf(stderr, "no ranking to act on within %.1f s\n", timeout_s);
      exit_code = 1;
      break;
    }
    last_decision = ranking->decision_id();
    const std::uint8_t status = ranking->status().code();
    if (status != msg::Status_Constants::OK || ranking->ranking().empty()) {
      // NO_SAFE_OBJECT: nothing is taken alone (two_arm may offer pairs); any other status: wait
      // for the next scan. A code this client does not know means "do not act".
      std::printf("scan %lu: %s (%s), nothing taken\n", static_cast<unsigned long>(ranking->scan_id()),
                  StatusName(status), ranking->status().reason().c_str());
      std::fflush(stdout);
      continue;
    }
    // The cell events topic is volatile: an event written before the decision service's reader
    // has matched this writer never reaches it, and the ranking would not be withdrawn.
    PublicationMatchedStatus matched;
    while (events->get_publication_matched_status(matched) == ReturnCode_t::RETCODE_OK &&
           matched.current_count < event_readers && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (matched.current_count < event_readers) {
      std::fprintf(stderr, "only %d of %d cell event readers matched within %.1f s\n", matched.current_count,
                   event_readers, timeout_s);
      exit_code = 1;
      break;
    }
    const msg::Candidate& first = ranking->ranking().front();
    const auto& p = first.pose().pose().position();
    std::printf("scan %lu: grasping %s (%s, p_safe %.2f, %u samples) at x %.3f y %.3f z %.3f m in %s\n",
                static_cast<unsigned long>(ranking->scan_id()), first.id().c_str(), first.object_class().c_str(),
                first.p_safe(), first.samples(), p.x(), p.y(), p.z(), ranking->header().frame_id().c_str());
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(grasp_s));

    msg::CellEvent event;
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    event.header().stamp().sec(
        static_cast<std::int32_t>(std::chrono::duration_cast<std::chrono::seconds>(now).count()));
    event.header().stamp().nanosec(static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(now % std::chrono::seconds(1)).count()));
    event.header().frame_id(ranking->header().frame_id());
    event.kind(msg::CellEvent_Constants::OBJECT_REMOVED);
    event.object_id(first.id());
    event.scan_id(ranking->scan_id());
    event.detail("pilesafe-arm-client");
    if (!events->write(&event)) {
      std::fprintf(stderr, "cannot publish the cell event\n");
      exit_code = 1;
      break;
    }
    std::printf("removed %s, reported for scan %lu\n", first.id().c_str(),
                static_cast<unsigned long>(ranking->scan_id()));
    std::fflush(stdout);
    ++done;
    give_up = deadline();
  }
  // Reliable delivery of the last event before the participant goes.
  events->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return exit_code;
}
