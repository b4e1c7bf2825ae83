#pragma once
// Joining shard results (docs/suite.md, "Sharding"). Each shard directory is the --out of
// one `adsx suite --shard K/N` run; the merged directory gets results.json (every unit,
// as its shard judged it, plus the shard it came from), junit.xml and an index.html with
// the at-a-glance grid (suite/suite_grid.h), each cell linking to the unit's row in its
// shard's full report. Throws InputError for
// a missing or malformed results.json, or a unit present in two shards.

#include <string>
#include <vector>

namespace adsx {

struct MergeSummary {
  int units = 0;
  int met = 0;
  int skipped = 0;
  bool all_met() const { return met == units; }
  bool all_skipped() const { return units > 0 && skipped == units; }
};

MergeSummary merge_suite_results(const std::vector<std::string>& shard_dirs,
                                 const std::string& out_dir);

}  // namespace adsx
