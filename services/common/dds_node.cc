#include "services/common/dds_node.h"

#include <atomic>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "core/common/data_dir.h"

namespace pilesafe::services {

using eprosima::fastdds::dds::DomainParticipantFactory;

std::string DefaultQosFile() { return (DataDir() / "dds" / "pilesafe_qos.xml").string(); }

namespace {
std::atomic<std::uint64_t> malformed_samples{0};
std::atomic<std::uint64_t> listener_failures{0};
}  // namespace

std::uint64_t MalformedSamples() { return malformed_samples.load(); }
std::uint64_t ListenerFailures() { return listener_failures.load(); }
void internal::CountMalformedSample() { malformed_samples.fetch_add(1); }
void internal::CountListenerFailure() { listener_failures.fetch_add(1); }

SecurityFiles::SecurityFiles(const DdsSettings::Security& security) {
  const std::filesystem::path dir = security.dir;
  const std::string& id = security.identity;
  identity_ca = (dir / "ca.pem").string();
  certificate = (dir / (id + ".pem")).string();
  private_key = (dir / (id + "_key.pem")).string();
  permissions_ca =
      std::filesystem::exists(dir / "permissions_ca.pem") ? (dir / "permissions_ca.pem").string() : identity_ca;
  governance = (dir / "governance.p7s").string();
  permissions = (dir / ("permissions_" + id + ".p7s")).string();
}

std::string topics::Points(const std::string& sensor) { return "rt/pilesafe/" + sensor + "/points"; }
std::string topics::Mounting(const std::string& sensor) { return "rt/pilesafe/" + sensor + "/mounting"; }

namespace {

// Fast DDS keeps loaded profiles for the whole process; load each file once.
void LoadProfiles(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  if (loaded.contains(path)) return;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load the DDS profiles of " + path);
  }
  loaded.insert(path);
}

}  // namespace

Subscription::~Subscription() { Close(); }

void Subscription::Close() {
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  subscriber_->delete_datareader(reader_);
  reader_ = nullptr;
  // A listener call that began before may still run on a Fast DDS thread (AddressSanitizer
  // found one using the callback after it was freed): wait for it.
  while (in_listener_.load() > 0) std::this_thread::yield();
}

int Subscription::matched() const {
  eprosima::fastdds::dds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

int Subscription::alive_writers() const {
  eprosima::fastdds::dds::LivelinessChangedStatus status;
  reader_->get_liveliness_changed_status(status);
  return status.alive_count;
}

DdsNode::DdsNode(const DdsSettings& settings, const std::string& name) {
  LoadProfiles(settings.qos_file);
  auto* factory = DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(settings.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile \"" + settings.participant_profile + "\" in " + settings.qos_file);
  }
  qos.name(name);
  if (settings.security) {
    const SecurityFiles files(*settings.security);
    const auto uri = [](const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); };
    auto& properties = qos.properties().properties();
    properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(files.identity_ca));
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(files.certificate));
    properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(files.private_key));
    properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(files.permissions_ca));
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(files.governance));
    properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(files.permissions));
    properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  participant_ = factory->create_participant(settings.domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot join DDS domain " + std::to_string(settings.domain_id) + " with profile \"" +
                   settings.participant_profile + "\"" +
                   (settings.security
                        ? " as secured identity \"" + settings.security->identity + "\" of " + settings.security->dir +
                              " (its certificate, key, governance and "
                              "permissions must be the cell CA's and valid now)"
                        : ""));
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create a publisher or subscriber");
  }
}

std::chrono::duration<double> DdsNode::lease() const {
  const auto& lease = participant_->get_qos().wire_protocol().builtin.discovery_config.leaseDuration;
  return std::chrono::duration<double>(lease.seconds + 1e-9 * lease.nanosec);
}

DdsNode::~DdsNode() {
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace pilesafe::services
