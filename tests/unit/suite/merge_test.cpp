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
  // The grid: horn x povray fails, and links to its row in shard b's page.
  EXPECT_NE(html.find("<td class=\"fail\" title=\"horn x povray: FAIL, diffuse fails\">"), std::string::npos) << html;
  EXPECT_NE(html.find("index.html#unit-horn.povray\""), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"skip\" title=\"horn x blender: SKIP"), std::string::npos) << html;
  const std::string json = slurp(fs::path(out) / "results.json");
  EXPECT_NE(json.find("\"met\": 3"), std::string::npos);
}

// A unit as adsx suite writes it: the merged grid shows its terms and its named mistake
// as the shard's own page does; the same unit without its diagnosis names nothing.
TEST(SuiteMerge, TheGridShowsEachUnitsTermsAndNamedMistake) {
  const std::string diagnosis = R"("diagnosis": {"outcome": "named", "line": "diagnosis: likely it",
      "ranked": [{"id": "no-renormalise", "title": "interpolated normal not renormalised",
                  "mistakes": ["no-renormalise"]}]})";
  const std::string failing = R"({"scene": "horn", "backend": "povray", "meets": false, "skipped": false,
      "judgement": "fails: specular", "status": "compared",
      "verdicts": {"ambient": "pass", "diffuse": "warn", "specular": "fail", "coverage": "pass"},
      "terms_not_expressible": {"combined": "no combined render"})";
  for (const bool diagnosed : {true, false}) {
    const std::string dir = shard(diagnosed ? "diag" : "nodiag", failing + (diagnosed ? ", " + diagnosis : "") + "}");
    const std::string out = shard(diagnosed ? "out_diag" : "out_nodiag", "");
    merge_suite_results({dir}, out);
    const std::string html = slurp(fs::path(out) / "index.html");
    EXPECT_NE(html.find("<span class=\"m pass\" title=\"ambient: pass\">a</span><span class=\"m warn\" "
                        "title=\"diffuse: warn\">d</span><span class=\"m fail\" title=\"specular: fail\">s</span>"
                        "<span class=\"m nx\" title=\"combined: not expressible\">c</span>"),
              std::string::npos)
        << html;
    EXPECT_EQ(html.find("<span class=\"n\">interpolated normal not renormalised</span>") != std::string::npos,
              diagnosed)
        << html;
  }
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
