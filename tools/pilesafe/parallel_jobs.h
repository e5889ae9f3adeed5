#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace pilesafe::cli {

/// A --shard I/N option: this run does the work units I, I + N, I + 2N, ... of a protocol whose
/// units are numbered from 0 with their own seeds, so that the shards together do exactly what
/// one unsharded run does, whatever N is (docs/reproduce.md, "On a cluster").
struct Shard {
  int index = 0;
  int count = 1;
  bool Has(int unit) const { return unit % count == index; }
  /// The units of 0 … units − 1 that are this shard's, in order.
  std::vector<int> Of(int units) const {
    std::vector<int> out;
    for (int k = index; k < units; k += count) out.push_back(k);
    return out;
  }
};

/// "I/N" with 0 ≤ I < N. @throws InputError naming `option` for anything else.
Shard ParseShard(const std::string& text, std::string_view option);

/// The shard reports `files` of one protocol, merged: a report whose `key` lists the units of
/// every file in order (and so does each of `also`), with the first file's "protocol". Each file
/// is a JSON object with "protocol", "shard" ("I/N") and the arrays `key` and `also`.
/// @throws InputError naming `command` and the file when a file cannot be read or parsed, lacks
///   one of those, or ran another protocol; or when the shards are not each of 0/N … N−1/N once.
nlohmann::ordered_json MergeShardReports(const std::vector<std::string>& files, const std::string& key,
                                         std::string_view command, const std::vector<std::string>& also = {});

/// Runs work(k) for k = 0 … count − 1 on `jobs` threads, with progress on stderr: one line
/// that rewrites itself on a terminal, one line per item (`name(k)`) otherwise. An exception
/// from work(k) does not stop the others; it is returned as "name(k): what".
/// @pre work may run on several threads at once.
std::vector<std::string> RunParallel(int count, int jobs, const std::function<std::string(int)>& name,
                                     const std::function<void(int)>& work);

}  // namespace pilesafe::cli
