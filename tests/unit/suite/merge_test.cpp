// adsx suite merge: shards join into one report; duplicates and bad shards are errors.

#include "common/scratch.h"
#include "core/error.h"
#include "suite/suite_merge.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace adsx {
namespace {

namespace fs = std::filesystem;

std::string unit(const std::string& scene, const std::string& backend, bool meets, bool skipped) {
  return "{\"scene\": \"" + scene + "\", \"backend\": \"" + backend + "\", \"meets\": " +
         (meets ? "true" : "false") + ", \"skipped\": " + (skipped ? "true" : "false") +
         ", \"judgement\": \"" + (meets ? "pass" : "diffuse fails") + "\", \"seconds\": 1.5}";
}

std::string shard(const std::string& name, const std::string& units) {
  const fs::path dir = adsx::testing::fresh_dir(name);
  std::ofstream(dir / "results.json") << "{\"results\": [" << units << "]}";
  return dir.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(SuiteMerge, JoinsShardsAndCountsEveryUnit) {
  const std::string a = shard("a", unit("blinn", "povray", true, false) + "," + unit("blinn", "reference", true, false));
  const std::string b = shard("b", unit("horn", "povray", false, false) + "," + unit("horn", "blender", true, true));
  const std::string out = shard("out_ab", "");
  const MergeSummary s = merge_suite_results({a, b}, out);
  EXPECT_EQ(s.units, 4);
  EXPECT_EQ(s.met, 3);
  EXPECT_EQ(s.skipped, 1);
  EXPECT_FALSE(s.all_met());
  const std::string junit = slurp(fs::path(out) / "junit.xml");
  EXPECT_NE(junit.find("tests=\"4\" failures=\"1\" skipped=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("<failure message=\"diffuse fails\"/>"), std::string::npos);
  const std::string html = slurp(fs::path(out) / "index.html");
  EXPECT_NE(html.find("FAILS"), std::string::npos);
  EXPECT_NE(html.find("index.html"), std::string::npos);  // links to the shard reports
  const std::string json = slurp(fs::path(out) / "results.json");
  EXPECT_NE(json.find("\"met\": 3"), std::string::npos);
}

TEST(SuiteMerge, AllMetWhenEveryShardMeets) {
  const std::string a = shard("c", unit("x", "povray", true, false));
  const std::string b = shard("d", unit("y", "povray", true, false));
  EXPECT_TRUE(merge_suite_results({a, b}, shard("out_cd", "")).all_met());
}

TEST(SuiteMerge, AUnitInTwoShardsIsAnError) {
  const std::string a = shard("e", unit("x", "povray", true, false));
  EXPECT_THROW(merge_suite_results({a, a}, shard("out_ee", "")), InputError);
}

TEST(SuiteMerge, MissingOrMalformedResultsAreErrors) {
  EXPECT_THROW(merge_suite_results({"/nonexistent/shard"}, shard("out_f", "")), InputError);
  const std::string bad = shard("g", "");
  std::ofstream(fs::path(bad) / "results.json") << "{\"results\": [ {\"scene\": \"x\"} ]}";
  EXPECT_THROW(merge_suite_results({bad}, shard("out_g", "")), InputError);
  std::ofstream(fs::path(bad) / "results.json") << "not json";
  EXPECT_THROW(merge_suite_results({bad}, shard("out_g2", "")), InputError);
  EXPECT_THROW(merge_suite_results({}, shard("out_h", "")), InputError);
}

TEST(SuiteMerge, ADuplicateKeyInAShardIsRefusedWithItsPointer) {
  const std::string twice = shard("dup", unit("x", "povray", true, false).insert(1, "\"meets\": false, "));
  try {
    merge_suite_results({twice}, shard("out_dup", ""));
    FAIL() << "accepted a duplicate key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("results.json: /results/0/meets: duplicate key"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace adsx
