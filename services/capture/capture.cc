#include "services/capture/capture.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <google/protobuf/io/zero_copy_stream_impl.h>
#include <google/protobuf/util/delimited_message_util.h>

#include "core/common/data_dir.h"
#include "core/common/input_error.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pilesafe_msgs/msg/CandidatesPubSubTypes.h"
#include "pilesafe_msgs/msg/CellEventPubSubTypes.h"
#include "pilesafe_msgs/msg/DetectedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/HealthPubSubTypes.h"
#include "pilesafe_msgs/msg/RefinedObjectsPubSubTypes.h"
#include "pilesafe_msgs/msg/SupportGraphPubSubTypes.h"
#include "proto/capture.pb.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace pilesafe::services {
namespace {

constexpr const char* kFormat = "pilesafe-capture";
constexpr std::uint32_t kVersion = 1;

using RawCallback = std::function<void(RawSample&&)>;
using RawPublish = std::function<bool(const RawSample&)>;

// How to read and write one DDS type as raw bytes.
struct TypeBinding {
  std::string type_name;  // the DDS (ROS 2) type name
  std::string idl_file;   // relative to idl/
  std::function<std::unique_ptr<Subscription>(DdsNode&, const std::string&, const std::string&, RawCallback)> subscribe;
  std::function<RawPublish(DdsNode&, const std::string&, const std::string&)> writer;
};

template <class PubSubType>
TypeBinding Bind(std::string idl_file) {
  using Raw = RawPubSubType<PubSubType>;
  return {PubSubType().getName(), std::move(idl_file),
          [](DdsNode& node, const std::string& topic, const std::string& profile, RawCallback on_sample) {
            return node.Subscribe<Raw>(topic, profile, std::move(on_sample));
          },
          [](DdsNode& node, const std::string& topic, const std::string& profile) -> RawPublish {
            auto writer = node.CreateWriter<Raw>(topic, profile);
            return [writer](const RawSample& sample) mutable { return writer.Publish(sample); };
          }};
}

// Topic name → (binding, profile).
struct TopicEntry {
  TypeBinding binding;
  std::string profile;
};

const std::map<std::string, TopicEntry>& Table() {
  static const std::map<std::string, TopicEntry> table = [] {
    std::map<std::string, TopicEntry> t;
    const auto add = [&](const std::string& name, TypeBinding binding, const char* profile) {
      t.emplace(name, TopicEntry{std::move(binding), profile});
    };
    namespace msg = pilesafe_msgs::msg;
    add(topics::kDetected, Bind<msg::DetectedObjectsPubSubType>("pilesafe_msgs/msg/DetectedObjects.idl"),
        profiles::kObjects);
    add(topics::kRefined, Bind<msg::RefinedObjectsPubSubType>("pilesafe_msgs/msg/RefinedObjects.idl"),
        profiles::kObjects);
    add(topics::kGraph, Bind<msg::SupportGraphPubSubType>("pilesafe_msgs/msg/SupportGraph.idl"), profiles::kObjects);
    add(topics::kCandidates, Bind<msg::CandidatesPubSubType>("pilesafe_msgs/msg/Candidates.idl"),
        profiles::kCandidates);
    add(topics::kCellEvents, Bind<msg::CellEventPubSubType>("pilesafe_msgs/msg/CellEvent.idl"), profiles::kObjects);
    add(topics::kCellTruth, Bind<msg::DetectedObjectsPubSubType>("pilesafe_msgs/msg/DetectedObjects.idl"),
        profiles::kLatched);
    add(topics::kHealth, Bind<msg::HealthPubSubType>("pilesafe_msgs/msg/Health.idl"), profiles::kHealth);
    add(topics::kMarkers,
        Bind<visualization_msgs::msg::MarkerArrayPubSubType>("visualization_msgs/msg/MarkerArray.idl"),
        profiles::kLatched);
    for (const char* sensor : {"kinect", "sr4000", "fotonic", "sick_lms200"}) {
      add(topics::Points(sensor), Bind<sensor_msgs::msg::PointCloud2PubSubType>("sensor_msgs/msg/PointCloud2.idl"),
          profiles::kSensorData);
      add(topics::Mounting(sensor),
          Bind<geometry_msgs::msg::PoseStampedPubSubType>("geometry_msgs/msg/PoseStamped.idl"), profiles::kLatched);
    }
    return t;
  }();
  return table;
}

const TopicEntry& Entry(const std::string& name) {
  const auto it = Table().find(name);
  if (it == Table().end()) {
    std::vector<std::string> names;
    for (const auto& [n, e] : Table()) names.push_back(n);
    throw InputError(fmt::format("unknown topic \"{}\": pilesafe records {}", name, fmt::join(names, ", ")));
  }
  return it->second;
}

std::string ReadIdl(const std::string& file) {
  const std::filesystem::path path = DataDir() / "idl" / file;
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read the IDL text {}", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::vector<CaptureTopic> KnownTopics() {
  std::vector<CaptureTopic> out;
  for (const auto& [name, entry] : Table())
    out.push_back({name, entry.binding.type_name, ReadIdl(entry.binding.idl_file), entry.profile});
  return out;
}

// The DDS listener threads only queue samples (moved, not copied); one writer thread
// serializes and writes them, so a slow disk never holds up reception.
struct CaptureRecorder::State {
  mutable std::mutex mutex;
  std::condition_variable queued;
  std::deque<std::pair<std::uint32_t, CapturedSample>> queue;
  std::int64_t queued_bytes = 0;
  std::int64_t dropped = 0;
  bool stopping = false;
  std::ofstream out;
  std::int64_t samples = 0, bytes = 0;
  std::string path;
  std::uint64_t complete_bytes = 0;  ///< the file's size up to its last complete record
  std::string error;                 ///< why writing stopped (a full disk, ...); empty while it goes on
  std::jthread writer;

  // A write that failed: the file is cut back to its last complete record (a capture that reads
  // whole), and nothing more is written; what is queued or arrives later counts as dropped.
  void Fail(int error_number) {
    out.close();
    std::error_code ignored;
    std::filesystem::resize_file(path, complete_bytes, ignored);
    error = fmt::format("{}: cannot write the capture after {} samples: {}; the file holds every sample up to there",
                        path, samples, std::strerror(error_number));
    dropped += static_cast<std::int64_t>(queue.size()) + 1;
    queue.clear();
    queued_bytes = 0;
  }

  void Write() {
    std::unique_lock lock(mutex);
    for (;;) {
      queued.wait(lock, [&] { return stopping || !queue.empty(); });
      if (queue.empty()) return;  // stopping, and everything written
      auto [topic, sample] = std::move(queue.front());
      queue.pop_front();
      queued_bytes -= static_cast<std::int64_t>(sample.sample.bytes.size());
      lock.unlock();
      proto::CaptureRecord record;
      record.set_topic(topic);
      record.set_receive_time_ns(sample.receive_time_ns);
      record.set_payload(sample.sample.bytes.data(), sample.sample.bytes.size());
      errno = 0;
      // Flushed record by record: a crash loses at most the record being written.
      const bool written = google::protobuf::util::SerializeDelimitedToOstream(record, &out) && out.flush();
      const int error_number = errno != 0 ? errno : EIO;
      lock.lock();
      if (!written) {
        Fail(error_number);
        return;
      }
      complete_bytes = static_cast<std::uint64_t>(out.tellp());
      ++samples;
      bytes += static_cast<std::int64_t>(sample.sample.bytes.size());
    }
  }
};

CaptureRecorder::CaptureRecorder(DdsNode& node, const std::filesystem::path& path,
                                 const std::vector<std::string>& topics)
    : state_(std::make_unique<State>()) {
  state_->path = path.string();
  proto::CaptureHeader header;
  header.set_format(kFormat);
  header.set_version(kVersion);
  header.set_start_time_ns(NowNs());
  std::vector<const TopicEntry*> entries;
  for (const auto& name : topics) {
    const TopicEntry& entry = Entry(name);
    entries.push_back(&entry);
    auto* t = header.add_topics();
    t->set_name(name);
    t->set_type_name(entry.binding.type_name);
    t->set_idl(ReadIdl(entry.binding.idl_file));
    t->set_profile(entry.profile);
  }
  state_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!state_->out || !google::protobuf::util::SerializeDelimitedToOstream(header, &state_->out) ||
      !state_->out.flush()) {
    throw InputError(fmt::format("{}: cannot write the capture", state_->path));
  }
  state_->complete_bytes = static_cast<std::uint64_t>(state_->out.tellp());
  for (size_t i = 0; i < topics.size(); ++i) {
    State* state = state_.get();
    const auto index = static_cast<std::uint32_t>(i);
    subscriptions_.push_back(
        entries[i]->binding.subscribe(node, topics[i], entries[i]->profile, [state, index](RawSample&& sample) {
          CapturedSample captured{static_cast<int>(index), NowNs(), std::move(sample)};
          {
            std::lock_guard lock(state->mutex);
            if (!state->error.empty()) {
              ++state->dropped;  // writing has stopped
              return;
            }
            const auto size = static_cast<std::int64_t>(captured.sample.bytes.size());
            if (state->queued_bytes + size > CaptureRecorder::kMaxQueuedBytes) {
              ++state->dropped;  // the disk cannot keep up: count it rather than exhaust memory
              return;
            }
            state->queued_bytes += size;
            state->queue.emplace_back(index, std::move(captured));
          }
          state->queued.notify_one();
        }));
  }
  state_->writer = std::jthread([state = state_.get()] { state->Write(); });
}

void CaptureRecorder::Stop() {
  subscriptions_.clear();  // no more samples
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
  }
  state_->queued.notify_one();
  if (state_->writer.joinable()) state_->writer.join();  // writes what is queued
}

CaptureRecorder::~CaptureRecorder() { Stop(); }

std::int64_t CaptureRecorder::samples() const {
  std::lock_guard lock(state_->mutex);
  return state_->samples;
}
std::int64_t CaptureRecorder::dropped() const {
  std::lock_guard lock(state_->mutex);
  return state_->dropped;
}
std::string CaptureRecorder::error() const {
  std::lock_guard lock(state_->mutex);
  return state_->error;
}
std::int64_t CaptureRecorder::bytes() const {
  std::lock_guard lock(state_->mutex);
  return state_->bytes;
}

struct CaptureReader::Impl {
  std::string source;
  bool salvage = false;
  std::unique_ptr<google::protobuf::io::FileInputStream> input;
  std::int64_t start_time_ns = 0;
  std::int64_t last_time_ns = 0;
  std::vector<CaptureTopic> topics;
  std::int64_t good = 0;
  std::string damage;
  bool done = false;

  // A bad record: fail, or stop here when salvaging.
  bool Bad(const std::string& what) {
    if (!salvage) throw InputError(what + "; --salvage keeps what precedes it");
    damage = what;
    done = true;
    return false;
  }
};

CaptureReader::CaptureReader(const std::filesystem::path& path, bool salvage) : impl_(std::make_unique<Impl>()) {
  impl_->source = path.string();
  impl_->salvage = salvage;
  const int fd = open(impl_->source.c_str(), O_RDONLY);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open the capture", impl_->source));
  impl_->input = std::make_unique<google::protobuf::io::FileInputStream>(fd);
  impl_->input->SetCloseOnDelete(true);
  proto::CaptureHeader header;
  bool clean_eof = false;
  if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&header, impl_->input.get(), &clean_eof) ||
      header.format() != kFormat) {
    throw InputError(fmt::format("{}: not a pilesafe capture (no \"{}\" header at byte 0)", impl_->source, kFormat));
  }
  if (header.version() != kVersion) {
    throw InputError(fmt::format("{}: capture version {}, this pilesafe reads version {}", impl_->source,
                                 header.version(), kVersion));
  }
  impl_->start_time_ns = header.start_time_ns();
  for (const auto& t : header.topics()) impl_->topics.push_back({t.name(), t.type_name(), t.idl(), t.profile()});
}

CaptureReader::~CaptureReader() = default;
std::int64_t CaptureReader::start_time_ns() const { return impl_->start_time_ns; }
const std::vector<CaptureTopic>& CaptureReader::topics() const { return impl_->topics; }
const std::string& CaptureReader::damage() const { return impl_->damage; }

bool CaptureReader::Next(CapturedSample* sample) {
  if (impl_->done) return false;
  const std::int64_t offset = impl_->input->ByteCount();
  proto::CaptureRecord record;
  bool clean_eof = false;
  if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&record, impl_->input.get(), &clean_eof)) {
    if (clean_eof) {
      impl_->done = true;
      return false;
    }
    return impl_->Bad(fmt::format("{}: corrupt or truncated record at byte {} (after {} good records)", impl_->source,
                                  offset, impl_->good));
  }
  if (record.topic() >= impl_->topics.size() || record.payload().size() < 4) {
    return impl_->Bad(fmt::format("{}: record at byte {} names topic {} of {} or has no payload", impl_->source, offset,
                                  record.topic(), impl_->topics.size()));
  }
  // Receive times lie within the recording: from its start (a listener may stamp a sample a
  // little before the writer thread writes the header) to kMaxCaptureSpan after it, and no
  // record more than kMaxReorder before the one it follows.
  const std::int64_t t = record.receive_time_ns(), start = impl_->start_time_ns;
  const std::int64_t slack = std::chrono::nanoseconds(kMaxReorder).count();
  const std::int64_t span = std::chrono::nanoseconds(kMaxCaptureSpan).count();
  if (t < start - slack || t - start > span || (impl_->good > 0 && t < impl_->last_time_ns - slack)) {
    return impl_->Bad(
        fmt::format("{}: record at byte {} has receive time {} ns, outside the recording (start {} ns, "
                    "previous record {} ns)",
                    impl_->source, offset, t, start, impl_->last_time_ns));
  }
  impl_->last_time_ns = std::max(impl_->last_time_ns, t);
  sample->topic = static_cast<int>(record.topic());
  sample->receive_time_ns = record.receive_time_ns();
  sample->sample.bytes.assign(record.payload().begin(), record.payload().end());
  ++impl_->good;
  return true;
}

Capture ReadCapture(const std::filesystem::path& path, bool salvage) {
  CaptureReader reader(path, salvage);
  Capture capture;
  capture.start_time_ns = reader.start_time_ns();
  capture.topics = reader.topics();
  for (CapturedSample sample; reader.Next(&sample);) capture.samples.push_back(std::move(sample));
  capture.damage = reader.damage();
  return capture;
}

void ReplayControl::SetPaused(bool paused) {
  std::lock_guard lock(mutex_);
  paused_ = paused;
  changed_.notify_all();
}

void ReplayControl::TogglePause() {
  std::lock_guard lock(mutex_);
  paused_ = !paused_;
  changed_.notify_all();
}

void ReplayControl::Step() {
  std::lock_guard lock(mutex_);
  ++steps_;
  changed_.notify_all();
}

bool ReplayControl::paused() const {
  std::lock_guard lock(mutex_);
  return paused_;
}

ReplayControl::Release ReplayControl::WaitWhilePaused(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, stop, [&] { return !paused_ || steps_ > 0; });
  if (stop.stop_requested()) return Release::kStopped;
  if (!paused_) return Release::kResumed;
  --steps_;
  return Release::kStepped;
}

std::int64_t ReplayCapture(DdsNode& node, const std::filesystem::path& path, const ReplayOptions& options, bool salvage,
                           std::stop_token stop, ReplayControl* control) {
  auto reader = std::make_unique<CaptureReader>(path, salvage);
  const std::vector<CaptureTopic> topics = reader->topics();
  std::vector<RawPublish> writers(topics.size());
  std::vector<bool> wanted(topics.size(), options.topics.empty());
  for (const auto& name : options.topics) {
    const auto it = std::find_if(topics.begin(), topics.end(), [&](const auto& t) { return t.name == name; });
    if (it == topics.end()) throw InputError(fmt::format("the capture holds no topic \"{}\"", name));
    wanted[it - topics.begin()] = true;
  }
  for (size_t i = 0; i < topics.size(); ++i) {
    if (!wanted[i]) continue;
    const TopicEntry& entry = Entry(topics[i].name);
    if (entry.binding.type_name != topics[i].type_name) {
      throw InputError(fmt::format("{} was recorded as type {}, this pilesafe publishes it as {}", topics[i].name,
                                   topics[i].type_name, entry.binding.type_name));
    }
    writers[i] = entry.binding.writer(node, topics[i].name, topics[i].profile);
  }
  using SteadyClock = std::chrono::steady_clock;
  std::int64_t published = 0;
  for (bool first_pass = true; first_pass || (options.loop && !stop.stop_requested()); first_pass = false) {
    if (!first_pass) reader = std::make_unique<CaptureReader>(path, salvage);
    auto start = SteadyClock::now();
    std::optional<std::int64_t> t0;  // the capture time replayed at `start`
    for (CapturedSample s; !stop.stop_requested() && reader->Next(&s);) {
      if (!t0) t0 = s.receive_time_ns + static_cast<std::int64_t>(options.start_offset_s * 1e9);
      if (s.receive_time_ns < *t0 || !wanted[s.topic]) continue;
      // Where this sample is on the replay clock (0 when replaying as fast as possible).
      const auto offset = options.rate > 0.0
                              ? std::chrono::duration_cast<SteadyClock::duration>(std::chrono::nanoseconds(
                                    static_cast<std::int64_t>((s.receive_time_ns - *t0) / options.rate)))
                              : SteadyClock::duration::zero();
      while (!stop.stop_requested()) {
        if (control != nullptr && control->paused()) {
          const auto paused_at = SteadyClock::now();
          const auto release = control->WaitWhilePaused(stop);
          if (release == ReplayControl::Release::kStepped) {
            start = SteadyClock::now() - offset;  // this sample now, the next ones at their spacing from it
            break;
          }
          start += SteadyClock::now() - paused_at;  // resumed: the clock stood still while paused
          continue;
        }
        const auto now = SteadyClock::now();
        if (now >= start + offset) break;
        std::this_thread::sleep_for(
            std::min<SteadyClock::duration>(start + offset - now, std::chrono::milliseconds(50)));
      }
      if (stop.stop_requested()) break;
      if (writers[s.topic](s.sample)) ++published;
    }
    if (!t0) break;  // an empty capture: nothing to loop over
  }
  return published;
}

}  // namespace pilesafe::services
