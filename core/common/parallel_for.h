#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace pilesafe {

/// The threads ParallelFor(n, work, max_workers) uses: the hardware threads, at most
/// max_workers and n, at least 1. The default cap suits many small items.
inline unsigned ParallelWorkers(int n, unsigned max_workers = 8) {
  const unsigned items = static_cast<unsigned>(std::max(n, 1));
  return std::max(1u, std::min({std::thread::hardware_concurrency(), max_workers, items}));
}

/// Runs work(worker, i) for every i in [0, n), item i on worker i mod W of the W =
/// ParallelWorkers(n, max_workers) threads (the calling thread is worker 0). Returns when
/// all are done; the first exception a worker threw is rethrown then, so that a failing
/// item cannot terminate the process from a thread.
template <typename Work>
void ParallelFor(int n, Work work, unsigned max_workers = 8) {
  const unsigned workers = ParallelWorkers(n, max_workers);
  std::vector<std::exception_ptr> errors(workers);
  const auto run = [&](unsigned worker) {
    try {
      for (int i = static_cast<int>(worker); i < n; i += static_cast<int>(workers)) work(worker, i);
    } catch (...) {
      errors[worker] = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> threads;
    for (unsigned w = 1; w < workers; ++w) threads.emplace_back(run, w);
    run(0);
  }  // the threads join here
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace pilesafe
