// suite.json parsing, its errors (each naming the JSON pointer), filtering and sharding.

#include "common/scratch.h"
#include "core/error.h"
#include "scene/load.h"
#include "suite/suite.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

namespace adsx {
namespace {

// A valid suite with one named set and one inline set; `extra` is spliced into the
// named set's "default" block so tests can break it.
std::string suite_text(const std::string& fail_entry = R"({ "value": 5e-5, "reason": "float node math" })",
                       const std::string& case_extra = "") {
  return R"({
  "adsx_suite": 1,
  "tolerance_sets": {
    "mesh-tight": {
      "base": { "value": "mesh", "reason": "same triangles" },
      "default": { "fail": )" + fail_entry + R"( },
      "components": { "specular": { "edge": { "value": "ignore", "reason": "highlights on silhouettes" } } }
    }
  },
  "cases": [
    { "scene": "scenes/zeta.json", "backends": {
        "blender": { "tolerances": "mesh-tight", "expect": "pass" } } },
    { "scene": "scenes/alpha.json", "backends": {
        "reference": { "tolerances": { "base": { "value": "exact", "reason": "deterministic" } }, "expect": "pass" },
        "povray": { "expect": "not expressible", "reason": "two colour ratios" }, )" + case_extra + R"(
        "blender": { "tolerances": "mesh-tight", "expect": "known disagreement",
                     "reason": "grazing", "components": ["specular", "combined"] } } }
  ]
})";
}

std::string error_of(const std::string& text) {
  try {
    parse_suite(text, "dir/suite.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SuiteFile, ParsesCasesSortedWithTheirTolerancesAndExpectations) {
  const SuiteFile suite = parse_suite(suite_text(), "dir/suite.json");
  ASSERT_EQ(suite.cases.size(), 2u);
  EXPECT_EQ(suite.cases[0].name, "alpha");
  EXPECT_EQ(suite.cases[1].name, "zeta");
  EXPECT_EQ(suite.cases[0].scene_path, "dir/scenes/alpha.json");

  const SuiteCase& alpha = suite.cases[0];
  ASSERT_EQ(alpha.backends.size(), 3u);
  EXPECT_EQ(alpha.backends[0].backend, "reference");
  EXPECT_EQ(alpha.backends[0].tolerance_name, "alpha/reference");
  EXPECT_EQ(alpha.backends[0].tolerances[Component::diffuse].hard_max, 0.0);  // the exact preset
  EXPECT_EQ(alpha.find("povray")->expected.kind, ExpectedKind::not_expressible);
  EXPECT_EQ(alpha.find("povray")->expected.reason, "two colour ratios");

  const BackendCase& blender = *alpha.find("blender");
  EXPECT_EQ(blender.tolerance_name, "mesh-tight");
  EXPECT_EQ(blender.expected.kind, ExpectedKind::known_disagreement);
  EXPECT_EQ(blender.expected.components, (std::vector<Component>{Component::specular, Component::combined}));
  const ToleranceSet mesh = tolerance_preset("mesh");
  for (Component c : all_components()) {
    EXPECT_EQ(blender.tolerances[c].fail, 5e-5) << component_name(c);
    EXPECT_EQ(blender.tolerances[c].fail_relative, mesh[c].fail_relative) << component_name(c);
  }
  EXPECT_EQ(blender.tolerances[Component::specular].edge, EdgePolicy::ignore);
  EXPECT_EQ(blender.tolerances[Component::diffuse].edge, mesh[Component::diffuse].edge);
}

TEST(SuiteFile, EveryToleranceNeedsItsReasonNamedByPointer) {
  EXPECT_NE(error_of(suite_text(R"({ "value": 5e-5 })"))
                .find("dir/suite.json: /tolerance_sets/mesh-tight/default/fail/reason: missing reason"),
            std::string::npos);
  EXPECT_NE(error_of(suite_text(R"({ "value": 5e-5, "reason": "" })"))
                .find("/tolerance_sets/mesh-tight/default/fail/reason"),
            std::string::npos);
  EXPECT_NE(error_of(suite_text("5e-5")).find("dir/suite.json: /tolerance_sets/mesh-tight/default/fail: must be"),
            std::string::npos);
  EXPECT_NE(error_of(suite_text(R"({ "value": 5e-5, "reason": "r", "why": "x" })"))
                .find("/tolerance_sets/mesh-tight/default/fail/why: unknown key"),
            std::string::npos);
}

TEST(SuiteFile, ToleranceValuesAreCheckedByTheCompareModule) {
  const std::string message = error_of(suite_text(R"({ "value": -1, "reason": "r" })"));
  EXPECT_NE(message.find("dir/suite.json#/tolerance_sets/mesh-tight"), std::string::npos) << message;
  EXPECT_NE(message.find("fail"), std::string::npos) << message;
}

TEST(SuiteFile, CaseErrorsNameTheirPointer) {
  std::string unknown_set = suite_text();
  unknown_set.replace(unknown_set.find(R"("tolerances": "mesh-tight")"), 26, R"("tolerances": "nope")");
  EXPECT_NE(error_of(unknown_set).find("/cases/0/backends/blender/tolerances: no tolerance set \"nope\""),
            std::string::npos)
      << error_of(unknown_set);

  std::string no_reason = suite_text();
  no_reason.replace(no_reason.find(R"("reason": "two colour ratios")"), 29, R"("x": 0                       )");
  EXPECT_NE(error_of(no_reason).find("/cases/1/backends/povray/x: unknown key"), std::string::npos);

  std::string typo = suite_text();
  typo.replace(typo.find(R"("reason": "two colour ratios")"), 29, R"("reasno": "two colour ratios")");
  EXPECT_NE(error_of(typo).find("/cases/1/backends/povray/reasno: unknown key (did you mean \"reason\"?)"),
            std::string::npos)
      << error_of(typo);

  std::string bad_kind = suite_text();
  bad_kind.replace(bad_kind.find(R"("expect": "pass" } } })"), 16, R"("expect": "fine")");
  EXPECT_NE(error_of(bad_kind).find("/cases/0/backends/blender/expect: must be"), std::string::npos);

  std::string bad_component = suite_text();
  bad_component.replace(bad_component.find(R"("combined"])"), 10, R"("combind" )");
  EXPECT_NE(error_of(bad_component).find("/cases/1/backends/blender/components/1"), std::string::npos);

  EXPECT_NE(error_of("{ \"adsx_suite\": 2, \"cases\": [] }").find("/adsx_suite: must be 1"), std::string::npos);
  EXPECT_NE(error_of("{ \"cases\": [").find("not valid JSON"), std::string::npos);
}

TEST(SuiteFile, ADuplicateKeyIsRefusedWithItsPointer) {
  std::string twice = suite_text();
  twice.replace(twice.find(R"("expect": "pass")"), 16, R"("expect": "pass", "expect": "pass")");
  EXPECT_NE(error_of(twice).find("dir/suite.json: /cases/0/backends/blender/expect: duplicate key"), std::string::npos)
      << error_of(twice);
}

TEST(SuiteFile, TheGoldenSuiteLoadsAndNamesExistingScenes) {
  const SuiteFile suite = load_suite(std::string(ADSX_SOURCE_DIR) + "/golden/suite.json");
  EXPECT_FALSE(suite.cases.empty());
  std::set<std::string> scenes;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(ADSX_SOURCE_DIR) + "/golden/scenes"))
    if (entry.path().extension() == ".json") scenes.insert(entry.path().stem().string());
  std::set<std::string> cases;
  for (const SuiteCase& c : suite.cases) {
    cases.insert(c.name);
    EXPECT_NO_THROW(load_scene(c.scene_path)) << c.scene_path;
  }
  EXPECT_EQ(cases, scenes) << "every golden scene is a case";
}

std::vector<SuiteCase> named_cases(std::mt19937& rng, int count) {
  std::vector<SuiteCase> cases(count);
  for (int i = 0; i < count; ++i) cases[i].name = "case-" + std::to_string(rng() % 100000) + "-" + std::to_string(i);
  return cases;
}

TEST(SuiteShard, ShardsPartitionTheCasesInNameOrder) {
  std::mt19937 rng(20261212);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<SuiteCase> cases = named_cases(rng, 1 + static_cast<int>(rng() % 30));
    std::vector<std::string> sorted;
    for (const SuiteCase& c : cases) sorted.push_back(c.name);
    std::sort(sorted.begin(), sorted.end());
    for (int n = 1; n <= 6; ++n) {
      std::multiset<std::string> seen;
      for (int k = 1; k <= n; ++k)
        for (const SuiteCase& c : shard_cases(cases, k, n)) {
          seen.insert(c.name);
          const auto index = std::find(sorted.begin(), sorted.end(), c.name) - sorted.begin();
          EXPECT_EQ(index % n, k - 1) << c.name << " in shard " << k << "/" << n;
        }
      EXPECT_EQ(seen, std::multiset<std::string>(sorted.begin(), sorted.end())) << "n=" << n;
    }
  }
}

TEST(SuiteShard, ShardTextIsKOverN) {
  EXPECT_EQ(parse_shard("2/3"), std::make_pair(2, 3));
  EXPECT_EQ(parse_shard("1/1"), std::make_pair(1, 1));
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/2x", "/2", ""})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  EXPECT_THROW(shard_cases({}, 3, 2), InputError);
}

TEST(SuiteFilter, GlobSelectsByName) {
  std::vector<SuiteCase> cases(3);
  cases[0].name = "blinn-phong";
  cases[1].name = "phong-positional";
  cases[2].name = "spot-attenuation";
  EXPECT_EQ(filter_cases(cases, "").size(), 3u);
  ASSERT_EQ(filter_cases(cases, "*phong*").size(), 2u);
  ASSERT_EQ(filter_cases(cases, "phong*").size(), 1u);
  EXPECT_EQ(filter_cases(cases, "phong*")[0].name, "phong-positional");
  EXPECT_TRUE(filter_cases(cases, "phong").empty());
}

// `text` with the first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("not in the text: " + from);
  return text.replace(at, from.size(), to);
}

TEST(SuiteFile, TermsNotExpressibleAreParsedAndChecked) {
  const std::string entry = R"("povray": { "tolerances": "mesh-tight", "expect": "pass",
      "terms_not_expressible": ABSENT },)";
  const auto with = [&](const std::string& absent) {
    return replaced(suite_text(), R"("povray": { "expect": "not expressible", "reason": "two colour ratios" },)",
                    replaced(entry, "ABSENT", absent));
  };
  const SuiteFile suite = parse_suite(with(R"({ "specular": "colours", "combined": "needs specular" })"), "dir/suite.json");
  const BackendCase* povray = suite.cases.at(0).find("povray");
  ASSERT_NE(povray, nullptr);
  ASSERT_EQ(povray->expected.absent_terms.size(), 2u);
  EXPECT_EQ(povray->expected.absent_terms[0].first, Component::specular);  // component order
  EXPECT_EQ(povray->expected.absent_terms[1].second, "needs specular");
  EXPECT_NE(error_of(with(R"({ "specullar": "x" })")).find("/cases/1/backends/povray/terms_not_expressible/specullar"),
            std::string::npos) << error_of(with(R"({ "specullar": "x" })"));
  EXPECT_NE(error_of(with(R"({ "combined": "" })")).find("must be the reason"), std::string::npos);
  EXPECT_NE(error_of(with("{}")).find("must be an object from term name"), std::string::npos);
}

TEST(SuiteFile, BackendsAreSpecsOfTheRegistryInItsOrder) {
  const std::string blender = R"("blender": { "tolerances": "mesh-tight", "expect": "pass" })";
  const std::string text = replaced(suite_text(), blender,
                                    R"("blender:physical": { "tolerances": "mesh-tight", "expect": "pass" },
                                       "blender": { "tolerances": "mesh-tight", "expect": "pass" },
                                       "reference": { "tolerances": "mesh-tight", "expect": "pass" })");
  const SuiteFile suite = parse_suite(text, "dir/suite.json");
  const SuiteCase& zeta = suite.cases.at(1);
  ASSERT_EQ(zeta.backends.size(), 3u);
  EXPECT_EQ(zeta.backends[0].backend, "reference");
  EXPECT_EQ(zeta.backends[1].backend, "blender");
  EXPECT_EQ(zeta.backends[2].backend, "blender:physical");
  const std::string unknown = replaced(suite_text(), blender, R"("mitsuba": { "tolerances": "mesh-tight", "expect": "pass" })");
  EXPECT_NE(error_of(unknown).find("/cases/0/backends/mitsuba: unknown backend"), std::string::npos) << error_of(unknown);
  const std::string bad_mode = replaced(suite_text(), blender, R"("blender:cartoon": { "tolerances": "mesh-tight", "expect": "pass" })");
  EXPECT_NE(error_of(bad_mode).find("unknown mode 'cartoon'"), std::string::npos) << error_of(bad_mode);
}

// locate_suite: the nearest golden/suite.json at or above the current folder, as git
// finds its repository; "builtin" is adsx's own; a named file is taken as it is.
class LocateSuite : public ::testing::Test {
 protected:
  void SetUp() override { root_ = testing::fresh_dir("locate-suite"); }
  std::string make_suite(const std::filesystem::path& project) {
    std::filesystem::create_directories(project / "golden");
    const std::string path = (project / "golden" / "suite.json").string();
    std::ofstream(path) << "{}";
    return path;
  }
  std::filesystem::path root_;
};

TEST_F(LocateSuite, FindsTheNearestSuiteWalkingUp) {
  const std::string outer = make_suite(root_ / "outer");
  const std::string inner = make_suite(root_ / "outer" / "inner");
  std::filesystem::create_directories(root_ / "outer" / "inner" / "a" / "b");
  std::filesystem::create_directories(root_ / "outer" / "side");
  EXPECT_EQ(locate_suite("", (root_ / "outer" / "inner" / "a" / "b").string()).path, inner);
  EXPECT_EQ(locate_suite("", (root_ / "outer" / "inner").string()).path, inner);
  EXPECT_EQ(locate_suite("", (root_ / "outer" / "side").string()).path, outer);
  EXPECT_EQ(locate_suite("", (root_ / "outer" / "golden").string()).path, outer);
  EXPECT_EQ(locate_suite("", (root_ / "outer" / "side").string()).how, "the nearest golden/suite.json");
}

TEST_F(LocateSuite, NoSuiteAboveIsAnErrorNamingTheFolder) {
  std::filesystem::create_directories(root_ / "empty");
  const std::string start = (root_ / "empty").string();
  try {
    const SuiteLocation found = locate_suite("", start);
    // Only when a folder above the temporary one has a suite of its own.
    EXPECT_EQ(found.path.find(root_.string()), std::string::npos) << found.path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no golden/suite.json in " + start + " or any folder above it"),
              std::string::npos) << e.what();
  }
}

TEST_F(LocateSuite, ANamedFileIsTakenAsGivenAndBuiltinIsAdsxsOwn) {
  const std::string inner = make_suite(root_ / "p");
  const SuiteLocation named = locate_suite("other/suite.json", (root_ / "p").string());
  EXPECT_EQ(named.how, "--suite");
  EXPECT_EQ(named.path, (root_ / "p" / "other" / "suite.json").lexically_normal().string());
  EXPECT_EQ(locate_suite("/abs/suite.json", (root_ / "p").string()).path, "/abs/suite.json");
  // A test binary runs from the build tree, so "builtin" is the source tree's suite
  // whatever folder it is asked from.
  const SuiteLocation builtin = locate_suite("builtin", (root_ / "p").string());
  EXPECT_EQ(builtin.how, "builtin");
  EXPECT_EQ(builtin.path, std::string(ADSX_SOURCE_DIR) + "/golden/suite.json");
  EXPECT_NE(builtin.path, inner);
}

}  // namespace
}  // namespace adsx

namespace adsx {
namespace {

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A second suite of a folder takes the first's tolerance sets; a set defined in both,
// and a chain of two, are refused.
TEST(SuiteFile, ToleranceSetsFromAnotherSuiteFile) {
  const std::string dir = testing::fresh_dir("sets-from");
  write_text(dir + "/suite.json", suite_text());
  const std::string planted = R"({ "adsx_suite": 1, "tolerance_sets_from": "suite.json",
    "cases": [ { "scene": "scenes/alpha.json", "backends": {
      "blender": { "tolerances": "mesh-tight", "expect": "known disagreement", "reason": "planted",
                   "components": ["diffuse"], "diagnosis": "no-renormalise" } } } ] })";
  write_text(dir + "/planted.json", planted);
  const SuiteFile suite = load_suite(dir + "/planted.json");
  ASSERT_EQ(suite.cases.size(), 1u);
  const BackendCase& b = suite.cases[0].backends[0];
  EXPECT_EQ(b.tolerance_name, "mesh-tight");
  EXPECT_DOUBLE_EQ(b.tolerances[Component::diffuse].fail, 5e-5);
  EXPECT_EQ(b.expected.diagnosis, std::vector<std::string>{"no-renormalise"});

  std::string twice = planted;
  twice.replace(twice.find("\"cases\""), 0,
                R"("tolerance_sets": { "mesh-tight": { "base": { "value": "mesh", "reason": "again" } } }, )");
  write_text(dir + "/twice.json", twice);
  EXPECT_THROW(
      {
        try {
          load_suite(dir + "/twice.json");
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("also a set of the tolerance_sets_from file"), std::string::npos);
          throw;
        }
      },
      InputError);
  write_text(dir + "/chain.json", R"({ "adsx_suite": 1, "tolerance_sets_from": "planted.json", "cases": [] })");
  EXPECT_THROW(load_suite(dir + "/chain.json"), InputError);
}

// "diagnosis" names catalogue ids, only with a known disagreement.
TEST(SuiteFile, DiagnosisExpectationsAreChecked) {
  const std::string dir = testing::fresh_dir("diagnosis-expect");
  write_text(dir + "/suite.json", suite_text());
  const auto with = [&](const std::string& entry) {
    write_text(dir + "/x.json", R"({ "adsx_suite": 1, "tolerance_sets_from": "suite.json",
      "cases": [ { "scene": "scenes/alpha.json", "backends": { "blender": )" + entry + " } } ] }");
    return dir + "/x.json";
  };
  EXPECT_THROW(load_suite(with(R"({ "tolerances": "mesh-tight", "expect": "pass", "diagnosis": "one-sided" })")),
               InputError);
  EXPECT_THROW(load_suite(with(R"({ "tolerances": "mesh-tight", "expect": "known disagreement", "reason": "x",
                                    "components": ["diffuse"], "diagnosis": "no-such-mistake" })")),
               InputError);
  const SuiteFile two = load_suite(with(R"({ "tolerances": "mesh-tight", "expect": "known disagreement", "reason": "x",
      "components": ["diffuse"], "diagnosis": ["specular-not-gated", "gamma-twice"] })"));
  EXPECT_EQ(two.cases[0].backends[0].expected.diagnosis,
            (std::vector<std::string>{"gamma-twice", "specular-not-gated"}));
}

}  // namespace
}  // namespace adsx
