// The verdict order (compare/verdict.h), and cases where idiff's order says PASS but
// adsx says FAIL. idiff's order is re-stated here from its source (idiff.cpp of OpenImageIO 2.4),
// and one case is also run through the installed idiff binary when it exists.

#include "compare/compare.h"
#include "compare/verdict.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace adsx {
namespace {

enum class IdiffStatus { pass, warning, failure };

struct IdiffOptions {
  double failpercent = 0, hardfail = INFINITY, warnpercent = 0, hardwarn = INFINITY;
  long allowfailures = 0;
};

// idiff 2.4.7's decision: nfail <= allowfailures short-cuts to PASS before anything else.
IdiffStatus idiff_order(long nfail, long nwarn, long npels, double maxerror, const IdiffOptions& o) {
  if (nfail <= o.allowfailures) return IdiffStatus::pass;
  if (nfail > o.failpercent / 100.0 * npels || maxerror > o.hardfail) return IdiffStatus::failure;
  if (nwarn > o.warnpercent / 100.0 * npels || maxerror > o.hardwarn) return IdiffStatus::warning;
  return IdiffStatus::pass;
}

ToleranceSet base(double warn, double fail) {
  ToleranceSet t = tolerance_preset("exact");
  for (Component c : all_components()) {
    t[c].hard_max = INFINITY;
    t[c].warn = warn;
    t[c].fail = fail;
  }
  return t;
}

// 64x64 constant image; B has `n` pixels of diffuse.R off by `error`.
std::pair<Image, Image> pixels_off(int n, float error) {
  Image a = test::constant_image(64, 64, 0.5f), b = a;
  for (int i = 0; i < n; ++i) b.at(10 + 3 * i, 20, b.channel_index("diffuse.R")) += error;
  return {a, b};
}

TEST(VerdictOrder, HardMaxFailsWhereIdiffAllowFailuresPasses) {
  auto [a, b] = pixels_off(4, 0.098f);
  ToleranceSet t = base(0.001, 0.01);
  t[Component::diffuse].fail_percent = 1.0;  // 4 of 4096 pixels = 0.098 % is allowed
  t[Component::diffuse].hard_max = 0.05;
  const ComparisonResult result = compare_images(a, b, t);
  const ComponentResult& d = *result.find(Component::diffuse);
  EXPECT_EQ(d.verdict, Verdict::fail);
  EXPECT_EQ(d.decided_by, "hard_max");
  // idiff -fail 0.01 -failpercent 1 -hardfail 0.05 -allowfailures 4: PASS, because the
  // four failing pixels are "allowed" before hardfail is looked at.
  IdiffOptions o;
  o.failpercent = 1.0;
  o.hardfail = 0.05;
  o.allowfailures = 4;
  const ClassMetrics& all = *d.find("all");
  EXPECT_EQ(idiff_order(all.fail_pixels, all.warn_pixels, all.pixels, all.max.error, o),
            IdiffStatus::pass);
}

TEST(VerdictOrder, RealIdiffAgreesWithTheRestatedOrder) {
  if (std::system("idiff --help > /dev/null 2>&1") != 0) GTEST_SKIP() << "idiff not installed";
  auto [a, b] = pixels_off(4, 0.098f);
  const auto dir = std::filesystem::temp_directory_path() / ("adsx_idiff_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_exr(a, (dir / "a.exr").string());
  write_exr(b, (dir / "b.exr").string());
  const std::string cmd = "idiff -q -fail 0.01 -failpercent 1 -hardfail 0.05 -allowfailures 4 " +
                          (dir / "a.exr").string() + " " + (dir / "b.exr").string() + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);  // idiff: PASS
}

TEST(VerdictOrder, GeometryFailsWhereIdiffFailPercentPasses) {
  Image a = test::constant_image(64, 64, 0.5f), b = a;
  for (int x = 0; x < 20; ++x) b.at(x, 0, b.channel_index("A")) = 0.0f;  // 0.49 % of pixels
  ToleranceSet t = base(0.0, 0.01);
  t[Component::coverage].fail_percent = 1.0;
  t.geometry.coverage_threshold = 0.25;
  const ComparisonResult r = compare_images(a, b, t);
  EXPECT_EQ(r.find(Component::coverage)->decided_by, "geometry");
  EXPECT_EQ(r.verdict, Verdict::fail);
  const ClassMetrics& all = *r.find(Component::coverage)->find("all");
  IdiffOptions o;
  o.failpercent = 1.0;
  // idiff sees 20 failing pixels of 4096, under its 1 %: at worst a WARNING (exit 1),
  // never a FAILURE; it has no notion of coverage apart from shading.
  EXPECT_NE(idiff_order(all.fail_pixels, all.warn_pixels, all.pixels, all.max.error, o),
            IdiffStatus::failure);
}

TEST(VerdictOrder, UlpLimitFailsWithinTheAbsoluteThreshold) {
  auto [a, b] = pixels_off(1, 5 * std::ldexp(1.0f, -11));  // 5 half ULPs at 0.5
  b.from_half.assign(b.from_half.size(), true);
  ToleranceSet t = base(0.01, 0.01);
  t[Component::diffuse].ulp_max = 1;
  const ComparisonResult result = compare_images(a, b, t);
  const ComponentResult& d = *result.find(Component::diffuse);
  EXPECT_EQ(d.judged.fail_pixels, 0);  // 0.0024 is within fail 0.01
  EXPECT_EQ(d.judged.ulp.max, 5);
  EXPECT_EQ(d.decided_by, "ulp_max");
  EXPECT_EQ(d.verdict, Verdict::fail);
  const ClassMetrics& all = *d.find("all");
  EXPECT_EQ(idiff_order(all.fail_pixels, all.warn_pixels, all.pixels, all.max.error, {}),
            IdiffStatus::pass);
  // Without half data the ULP step does not apply.
  b.from_half.assign(b.from_half.size(), false);
  EXPECT_EQ(compare_images(a, b, t).find(Component::diffuse)->decided_by, "pass");
}

TEST(VerdictOrder, WarnIsCheckedEvenWithZeroFailures) {
  auto [a, b] = pixels_off(4, 0.1f);
  const ToleranceSet t = base(0.05, 0.2);
  const ComparisonResult result = compare_images(a, b, t);
  const ComponentResult& d = *result.find(Component::diffuse);
  EXPECT_EQ(d.verdict, Verdict::warn);
  EXPECT_EQ(d.decided_by, "warn_percent");
  IdiffOptions o;
  o.hardwarn = 0.05;
  const ClassMetrics& all = *d.find("all");
  // idiff never warns when nothing fails, not even with -hardwarn.
  EXPECT_EQ(idiff_order(all.fail_pixels, all.warn_pixels, all.pixels, all.max.error, o),
            IdiffStatus::pass);
}

TEST(VerdictOrder, EarlierStepDecidesWhenSeveralApply) {
  ClassMetrics m;
  m.pixels = 100;
  m.max.error = 1.0;
  m.fail_pixels = m.warn_pixels = 50;
  m.fail_percent = m.warn_percent = 50.0;
  m.ulp.present = true;
  m.ulp.max = 100;
  Tolerance t;
  t.hard_max = 0.5;
  t.ulp_max = 1;
  GeometryResult geo;
  geo.disagreements = 3;
  const GeometryTolerance g;  // max_pixels 0
  EXPECT_EQ(decide_verdict(Component::coverage, m, t, true, geo, g).decided_by, "geometry");
  EXPECT_EQ(decide_verdict(Component::diffuse, m, t, true, geo, g).decided_by, "hard_max");
  t.hard_max = INFINITY;
  EXPECT_EQ(decide_verdict(Component::diffuse, m, t, true, geo, g).decided_by, "fail_percent");
  t.fail_percent = 60;
  EXPECT_EQ(decide_verdict(Component::diffuse, m, t, true, geo, g).decided_by, "ulp_max");
  EXPECT_EQ(decide_verdict(Component::diffuse, m, t, false, geo, g).decided_by, "warn_percent");
  t.warn_percent = 60;
  const VerdictDecision pass = decide_verdict(Component::diffuse, m, t, false, geo, g);
  EXPECT_EQ(pass.verdict, Verdict::pass);
  EXPECT_EQ(pass.decided_by, "pass");
}

TEST(VerdictOrder, FailPercentIsStrictlyGreater) {
  ClassMetrics m;
  m.pixels = 100;
  m.max.error = 0.1;
  m.fail_pixels = 1;
  m.fail_percent = 1.0;
  Tolerance t;
  t.fail_percent = 1.0;
  EXPECT_EQ(decide_verdict(Component::diffuse, m, t, false, {}, {}).verdict, Verdict::pass);
  t.fail_percent = 0.99;
  EXPECT_EQ(decide_verdict(Component::diffuse, m, t, false, {}, {}).verdict, Verdict::fail);
}

}  // namespace
}  // namespace adsx
