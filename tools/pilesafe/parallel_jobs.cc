#include "tools/pilesafe/parallel_jobs.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "core/common/input_error.h"

#include "tools/pilesafe/commands.h"

namespace pilesafe::cli {

Shard ParseShard(const std::string& text, std::string_view option) {
  Shard shard;
  char end = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &shard.index, &shard.count, &end) != 2 || shard.count < 1 ||
      shard.index < 0 || shard.index >= shard.count) {
    throw InputError(fmt::format("{} \"{}\": expected I/N with 0 ≤ I < N", option, text));
  }
  return shard;
}

std::vector<std::string> RunParallel(int count, int jobs, const std::function<std::string(int)>& name,
                                     const std::function<void(int)>& work) {
  std::atomic<int> next{0};
  int done = 0;
  std::mutex mutex;
  std::vector<std::string> failures;
  const auto start = std::chrono::steady_clock::now();
  const bool terminal = isatty(fileno(stderr));
  const auto loop = [&] {
    for (int k; (k = next++) < count;) {
      std::string failure;
      try {
        work(k);
      } catch (const std::exception& e) {
        failure = fmt::format("{}: {}", name(k), e.what());
      }
      std::lock_guard lock(mutex);
      if (!failure.empty()) failures.push_back(failure);
      const int n = ++done;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (terminal) {
        fmt::print(stderr, "\r[{}/{}] {} failed, {:.0f} s elapsed, about {:.0f} s left   ", n, count, failures.size(),
                   elapsed, elapsed / n * (count - n));
      } else {
        fmt::print(stderr, "[{}/{}] {}{}\n", n, count, name(k), failure.empty() ? "" : " FAILED: " + failure);
      }
    }
  };
  {
    std::vector<std::jthread> threads;
    for (int j = 0; j < std::max(1, std::min(jobs, count)); ++j) threads.emplace_back(loop);
  }
  if (terminal && count > 0) fmt::print(stderr, "\n");
  std::sort(failures.begin(), failures.end());
  return failures;
}

int DefaultJobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace pilesafe::cli
