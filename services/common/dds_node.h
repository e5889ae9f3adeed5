#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace pilesafe::services {

/// Thrown when a DDS entity cannot be created (bad profile, transport failure, ...).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a node joins DDS. The profiles come from a Fast DDS XML file (deploy/dds/).
struct DdsSettings {
  std::uint32_t domain_id = 0;
  std::string qos_file;             ///< path of the XML profiles
  std::string participant_profile;  ///< "pilesafe_cell" or "pilesafe_loopback"
  /// DDS Security (docs/operations.md, "DDS Security"): the folder of the cell's CA,
  /// governance and identities, and this participant's identity; none: no security.
  struct Security {
    std::string dir;
    std::string identity;
  };
  std::optional<Security> security;
};

/// The files a secured participant needs, in `security.dir`: the identity CA (ca.pem), the
/// identity's certificate and key, the permissions CA (permissions_ca.pem when there is one,
/// else ca.pem), the governance and the permissions.
struct SecurityFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
  explicit SecurityFiles(const DdsSettings::Security& security);
  std::vector<std::string> all() const {
    return {identity_ca, certificate, private_key, permissions_ca, governance, permissions};
  }
};

/// The XML profiles that ship with pilesafe: DataDir()/dds/pilesafe_qos.xml (core/common/data_dir.h).
std::string DefaultQosFile();

/// Samples this process dropped because they could not be deserialized (a malformed or
/// hostile sample), and exceptions caught in a DDS listener, since the process started.
/// Health reports them; thread-safe.
std::uint64_t MalformedSamples();
std::uint64_t ListenerFailures();

namespace internal {
void CountMalformedSample();
void CountListenerFailure();

/// A generated PubSubType whose deserialize never throws: Fast CDR throws for a sample that
/// breaks the encoding (a boolean byte of 2, a sequence longer than the payload), and the
/// generated code lets most of those escape into Fast DDS's thread, which aborts the
/// process. Here the sample is counted and dropped (deserialize returns false).
template <class Base>
class GuardedPubSubType : public Base {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Base::deserialize(payload, data);
    } catch (...) {
      CountMalformedSample();
      return false;
    }
  }
};
}  // namespace internal

/// Topic names of docs/design.md, "DDS".
namespace topics {
inline constexpr const char* kDetected = "rt/pilesafe/objects/detected";
inline constexpr const char* kRefined = "rt/pilesafe/objects/refined";
inline constexpr const char* kGraph = "rt/pilesafe/support/graph";
inline constexpr const char* kCandidates = "rt/pilesafe/decision/candidates";
/// Each decision drawn (visualization_msgs/MarkerArray, latched), for RViz2 and Foxglove.
inline constexpr const char* kMarkers = "rt/pilesafe/decision/markers";
inline constexpr const char* kCellEvents = "rt/pilesafe/cell/events";
/// The simulated cell's true scene (DetectedObjects, latched), for simulated sensors looking at
/// the live cell. Ground truth: never an input of the decision.
inline constexpr const char* kCellTruth = "rt/pilesafe/cell/truth";
inline constexpr const char* kHealth = "rt/pilesafe/health";
/// rt/pilesafe/<sensor>/points for sensor kinect, sr4000, fotonic or sick_lms200.
std::string Points(const std::string& sensor);
/// rt/pilesafe/<sensor>/mounting: the sensor's pose in the world frame (PoseStamped, latched).
std::string Mounting(const std::string& sensor);
}  // namespace topics

/// Endpoint profile names of deploy/dds/pilesafe_qos.xml.
namespace profiles {
inline constexpr const char* kSensorData = "sensor_data";
inline constexpr const char* kObjects = "objects";
inline constexpr const char* kCandidates = "candidates";
inline constexpr const char* kHealth = "health";
inline constexpr const char* kLatched = "latched";
}  // namespace profiles

/// A typed writer. Non-owning view of a DataWriter that its DdsNode deletes.
template <class PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;
  explicit Writer(eprosima::fastdds::dds::DataWriter* writer) : writer_(writer) {}
  /// @returns false when Fast DDS refused the sample.
  bool Publish(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }
  /// Readers currently matched.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  eprosima::fastdds::dds::DataWriter* writer_;
};

/// A subscription that hands every valid sample to a callback on Fast DDS's listener thread.
/// Destroying it deletes the reader before its listener; destroy it before its DdsNode.
class Subscription {
 public:
  virtual ~Subscription();
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;
  int matched() const;
  /// Matched writers whose liveliness is asserted (a writer profile with a liveliness lease:
  /// 0 once its lease lapses, docs/interfaces.md).
  int alive_writers() const;

 protected:
  Subscription() = default;
  /// Deletes the reader and waits for a listener call still running: no callback runs once it
  /// returns. A derived class calls it in its own destructor, before its callback is destroyed.
  void Close();
  friend class DdsNode;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<int> in_listener_{0};  ///< listener calls running
};

/// One DomainParticipant with a publisher and a subscriber, its types registered under
/// ROS 2 names and its topics created once each. Not thread-safe to create endpoints from
/// several threads; writers may publish from any thread.
class DdsNode {
 public:
  /// @throws DdsError naming the profile file, profile or domain that failed.
  DdsNode(const DdsSettings& settings, const std::string& name);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  /// The participant's discovery lease: a peer that hears nothing from it for this long
  /// drops it and every endpoint it had matched.
  std::chrono::duration<double> lease() const;

  template <class PubSubType>
  Writer<PubSubType> CreateWriter(const std::string& topic, const std::string& profile) {
    auto* writer = publisher_->create_datawriter_with_profile(Topic<PubSubType>(topic), profile);
    if (writer == nullptr) throw DdsError("cannot create a writer on " + topic + " with profile " + profile);
    return Writer<PubSubType>(writer);
  }

  template <class PubSubType>
  std::unique_ptr<Subscription> Subscribe(const std::string& topic, const std::string& profile,
                                          std::function<void(typename PubSubType::type&&)> on_sample) {
    auto subscription = std::make_unique<TypedSubscription<PubSubType>>(std::move(on_sample));
    subscription->subscriber_ = subscriber_;
    subscription->reader_ =
        subscriber_->create_datareader_with_profile(Topic<PubSubType>(topic), profile, subscription.get());
    if (subscription->reader_ == nullptr) {
      throw DdsError("cannot create a reader on " + topic + " with profile " + profile);
    }
    return subscription;
  }

 private:
  template <class PubSubType>
  class TypedSubscription : public Subscription, public eprosima::fastdds::dds::DataReaderListener {
   public:
    using Message = typename PubSubType::type;
    explicit TypedSubscription(std::function<void(Message&&)> on_sample) : on_sample_(std::move(on_sample)) {}
    ~TypedSubscription() override { Close(); }
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      ++in_listener_;
      struct Leave {
        std::atomic<int>& count;
        ~Leave() { --count; }
      } leave{in_listener_};
      Message message;
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          try {  // nothing may escape into Fast DDS's thread
            on_sample_(std::move(message));
          } catch (...) {
            internal::CountListenerFailure();
          }
        }
        message = Message();
      }
    }

   private:
    std::function<void(Message&&)> on_sample_;
  };

  template <class PubSubType>
  eprosima::fastdds::dds::Topic* Topic(const std::string& name) {
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new internal::GuardedPubSubType<PubSubType>());
    if (participant_->find_type(type.get_type_name()) == nullptr) type.register_type(participant_);
    auto* topic = participant_->create_topic(name, type.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw DdsError("cannot create topic " + name + " of type " + type.get_type_name());
    topics_.emplace(name, topic);
    return topic;
  }

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace pilesafe::services
