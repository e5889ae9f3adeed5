#include "tools/pilesafe/parallel_jobs.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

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

nlohmann::ordered_json MergeShardReports(const std::vector<std::string>& files, const std::string& key,
                                         std::string_view command, const std::vector<std::string>& also) {
  std::vector<std::string> keys = {key};
  keys.insert(keys.end(), also.begin(), also.end());
  nlohmann::ordered_json merged;
  std::set<int> indices;
  int count = 0;
  for (const auto& file : files) {
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{} --merge: cannot read {}", command, file));
    nlohmann::ordered_json report;
    try {
      report = nlohmann::ordered_json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{} --merge: {} is not JSON: {}", command, file, e.what()));
    }
    const bool lists = std::all_of(keys.begin(), keys.end(), [&](const std::string& k) {
      return report.is_object() && report.contains(k) && report[k].is_array();
    });
    if (!lists || !report.contains("protocol") || !report.contains("shard") || !report["shard"].is_string()) {
      throw InputError(
          fmt::format("{} --merge: {} is not a shard report (it needs \"protocol\", \"shard\" and "
                      "the lists \"{}\")",
                      command, file, fmt::join(keys, "\", \"")));
    }
    const Shard shard = ParseShard(report["shard"].get<std::string>(), fmt::format("{} --merge: {}", command, file));
    if (merged.is_null()) {
      merged = {{"protocol", report["protocol"]}};
      for (const auto& k : keys) merged[k] = nlohmann::ordered_json::array();
      count = shard.count;
    } else if (report["protocol"] != merged["protocol"]) {
      throw InputError(fmt::format("{} --merge: {} ran another protocol than {}: {} against {}", command, file,
                                   files.front(), report["protocol"].dump(), merged["protocol"].dump()));
    }
    if (shard.count != count || !indices.insert(shard.index).second) {
      throw InputError(fmt::format("{} --merge: {} is shard {}, which does not complete the shards of {}", command,
                                   file, report["shard"].get<std::string>(), files.front()));
    }
    for (const auto& k : keys) {
      for (auto& unit : report[k]) merged[k].push_back(std::move(unit));
    }
  }
  if (merged.is_null()) throw InputError(fmt::format("{} --merge: name the shard reports", command));
  for (int i = 0; i < count; ++i) {
    if (!indices.count(i)) throw InputError(fmt::format("{} --merge: shard {}/{} is missing", command, i, count));
  }
  return merged;
}

void DeclareShardOptions(Arguments& args, std::string* shard, std::vector<std::string>* merge, const std::string& unit,
                         const std::string& written_by) {
  args.Add(
      {.names = "--shard",
       .target = shard,
       .help = fmt::format("Run only the work units I, I+N, ... of I/N ({}); merge their reports with --merge", unit)});
  args.Add({.names = "--merge",
            .target = merge,
            .help = fmt::format("Merge these shard reports ({}) instead of running", written_by),
            .check = {.existing_file = true}});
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
