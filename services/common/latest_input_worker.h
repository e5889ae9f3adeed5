#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

namespace pilesafe::services {

/// Processes inputs on a thread of its own, always the newest: an input that arrives while
/// an older one still waits replaces it (the older is superseded, and counted). Keeps the DDS
/// listener thread free, and keeps a slow stage from working through a stale backlog.
template <class Input>
class LatestInputWorker {
 public:
  /// `process` runs on the worker thread, one input at a time.
  explicit LatestInputWorker(std::function<void(Input&&)> process)
      : process_(std::move(process)), thread_([this](std::stop_token stop) { Run(stop); }) {}

  ~LatestInputWorker() {
    thread_.request_stop();
    wake_.notify_all();
  }
  LatestInputWorker(const LatestInputWorker&) = delete;
  LatestInputWorker& operator=(const LatestInputWorker&) = delete;

  void Push(Input&& input) {
    {
      std::lock_guard lock(mutex_);
      if (pending_) ++superseded_;
      pending_ = std::move(input);
    }
    wake_.notify_one();
  }

  std::uint64_t superseded() const {
    std::lock_guard lock(mutex_);
    return superseded_;
  }
  /// Inputs whose processing threw (the worker went on with the next).
  std::uint64_t failed() const {
    std::lock_guard lock(mutex_);
    return failed_;
  }

 private:
  void Run(std::stop_token stop) {
    while (true) {
      Input input;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return pending_.has_value() || stop.stop_requested(); });
        if (stop.stop_requested()) return;
        input = std::move(*pending_);
        pending_.reset();
      }
      try {  // an exception must not end the thread (std::terminate): count it and go on
        process_(std::move(input));
      } catch (...) {
        std::lock_guard lock(mutex_);
        ++failed_;
      }
    }
  }

  std::function<void(Input&&)> process_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Input> pending_;
  std::uint64_t superseded_ = 0;
  std::uint64_t failed_ = 0;
  std::jthread thread_;  // last: starts after, and stops before, everything it uses
};

}  // namespace pilesafe::services
