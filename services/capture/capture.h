#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stop_token>
#include <string>
#include <vector>

#include "services/common/dds_node.h"
#include "services/common/raw_sample.h"

namespace pilesafe::services {

/// The longest recording a capture may span, and how far a record's receive time may lie
/// before the previous record's (listeners on several threads stamp samples).
inline constexpr std::chrono::hours kMaxCaptureSpan{24 * 30};
inline constexpr std::chrono::seconds kMaxReorder{1};

/// A topic that captures can hold: its name, DDS type name, IDL text and QoS profile.
struct CaptureTopic {
  std::string name;
  std::string type_name;
  std::string idl;      ///< the type's IDL (empty when its file cannot be read)
  std::string profile;  ///< endpoint profile of deploy/dds/pilesafe_qos.xml
};

/// Every pilesafe topic of docs/design.md: objects, graph, candidates, markers, cell events, health, and
/// each sensor's points and mounting.
std::vector<CaptureTopic> KnownTopics();

/// One recorded sample.
struct CapturedSample {
  int topic = 0;                     ///< index into Capture::topics
  std::int64_t receive_time_ns = 0;  ///< system clock
  RawSample sample;
};

/// A capture file read back (format: idl/proto/capture.proto).
struct Capture {
  std::int64_t start_time_ns = 0;
  std::vector<CaptureTopic> topics;
  std::vector<CapturedSample> samples;
  /// Empty when the whole file was read; with salvage, why reading stopped (byte offset).
  std::string damage;
};

/// Reads a capture file one record at a time (format: idl/proto/capture.proto), so that
/// captures larger than memory can be inspected and replayed.
class CaptureReader {
 public:
  /// @param salvage stop quietly at a corrupt or truncated record (damage() says where)
  /// instead of failing.
  /// @throws InputError when the file cannot be opened or its header is not a pilesafe
  /// capture of this version.
  CaptureReader(const std::filesystem::path& path, bool salvage);
  ~CaptureReader();
  CaptureReader(const CaptureReader&) = delete;
  CaptureReader& operator=(const CaptureReader&) = delete;

  std::int64_t start_time_ns() const;
  const std::vector<CaptureTopic>& topics() const;
  /// The next sample; false at the end of the file (or, salvaging, at the first bad record).
  /// A record is bad when it cannot be parsed, names no topic, or its receive time lies
  /// outside the recording (before its start, more than kMaxCaptureSpan after it, or more than
  /// kMaxReorder before the previous record).
  /// @throws InputError naming the file, the byte offset of the bad record and how many good
  /// ones precede it, unless salvaging.
  bool Next(CapturedSample* sample);
  /// Empty, or why a salvaging read stopped early.
  const std::string& damage() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A whole capture in memory (CaptureReader's records in a vector).
Capture ReadCapture(const std::filesystem::path& path, bool salvage = false);

/// Records the named topics (KnownTopics() names) of `node`'s domain into `path` while it
/// lives: every sample's serialized bytes exactly as received, flushed record by record. The
/// DDS listeners queue samples for one writer thread; when more than kMaxQueuedBytes wait,
/// new samples are dropped and counted (dropped()) instead of exhausting memory.
/// @throws InputError for an unknown topic or a file that cannot be written.
class CaptureRecorder {
 public:
  CaptureRecorder(DdsNode& node, const std::filesystem::path& path, const std::vector<std::string>& topics);
  ~CaptureRecorder();
  CaptureRecorder(const CaptureRecorder&) = delete;
  CaptureRecorder& operator=(const CaptureRecorder&) = delete;
  static constexpr std::int64_t kMaxQueuedBytes = 512LL << 20;
  /// Stops recording and writes what is queued; the counts are final afterwards.
  void Stop();
  std::int64_t samples() const;  ///< written
  std::int64_t bytes() const;    ///< payload bytes written
  std::int64_t dropped() const;  ///< not written: the queue was full, or writing had failed
  /// Empty while writing goes on; else why it stopped (a full disk, ...), naming the file.
  /// The file then holds every sample written before, and reads whole.
  std::string error() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;  // last: stop delivering first
};

struct ReplayOptions {
  double rate = 1.0;  ///< 2: twice as fast; 0: as fast as possible
  bool loop = false;
  bool paused = false;              ///< start paused (pilesafe replay: keys or signals resume and step)
  double start_offset_s = 0.0;      ///< skip this much of the capture's beginning
  std::vector<std::string> topics;  ///< empty: all
};

/// Pauses, resumes and steps a replay from other threads (a terminal's keys, signals).
class ReplayControl {
 public:
  explicit ReplayControl(bool paused = false) : paused_(paused) {}
  void SetPaused(bool paused);
  void TogglePause();
  /// While paused: publish the next sample now, then stay paused.
  void Step();
  bool paused() const;

  enum class Release { kResumed, kStepped, kStopped };
  /// Blocks while paused, until resumed, stepped or stopped.
  Release WaitWhilePaused(std::stop_token stop);

 private:
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  bool paused_;
  int steps_ = 0;
};

/// Republishes the capture file `path` on `node`'s domain in recorded order with the
/// recorded timing (scaled by the rate), each topic with its recorded profile, until done or
/// `stop`, reading it one record at a time. With `control`, a pause stops the replay clock:
/// after it the samples keep their recorded spacing; a step publishes the next sample at once.
/// @returns the samples published.
/// @throws InputError as CaptureReader, and for a topic in `options.topics` the capture does
/// not hold or one recorded under another type than this build publishes.
std::int64_t ReplayCapture(DdsNode& node, const std::filesystem::path& path, const ReplayOptions& options,
                           bool salvage = false, std::stop_token stop = {}, ReplayControl* control = nullptr);

}  // namespace pilesafe::services
