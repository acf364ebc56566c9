#pragma once
#include "core/layers.hpp"
// `needlesteer merge`: combines the shard databases of one study into one database that holds
// exactly what a single run would have stored (trial and step rows equal, ids aside).
#include <filesystem>
#include <string>
#include <vector>

namespace needlesteer::store {

struct MergeReport {
  int shards = 0;
  int trials = 0;           // trial rows merged
  int expected_trials = 0;  // study trials x variants
};

/// Merges `shards` into a new database `out` (which must not exist). Refuses (InputError) shards
/// of different studies (content hash), shards that hold the same trial, and foreign files.
/// Writes to "<out>.partial" and renames at the end: a failed merge leaves no `out`.
MergeReport merge_databases(const std::filesystem::path& out, const std::vector<std::filesystem::path>& shards);

}  // namespace needlesteer::store
