// Negative controls: images that differ by a deliberate fault must FAIL, with the right
// component named, under the presets used for cross-renderer checks; identical images
// pass with every error exactly 0. The lead later feeds the real renderer into the same
// controls.

#include "compare/compare.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace adsx {
namespace {

using test::TorusScene;

std::set<std::string> failing(const ComparisonResult& r) {
  std::set<std::string> names;
  for (const ComponentResult& c : r.components)
    if (c.verdict == Verdict::fail) names.insert(component_name(c.component));
  return names;
}

struct Fault {
  const char* name;
  void (*apply)(TorusScene&);
  std::set<std::string> must_fail;
  std::set<std::string> must_pass;
  bool cross_detects = true;  // the loose "cross" preset is blind to some faults
};

const Fault faults[] = {
    {"specular exponent off by one", [](TorusScene& s) { s.shininess += 1; },
     {"specular", "combined"}, {"ambient", "diffuse", "coverage"},
     // x^20 - x^21 peaks at 0.018 (x 0.5 Ks = 0.009), under cross's fail 0.016: the
     // display-level preset cannot see this fault, which is why it is not for regressions.
     false},
    {"light moved slightly",
     [](TorusScene& s) {
       // Rotate L by 2 degrees about y.
       const double c = std::cos(2 * M_PI / 180), sn = std::sin(2 * M_PI / 180);
       const test::Vec3 l = s.light_to;
       s.light_to = {c * l[0] + sn * l[2], l[1], -sn * l[0] + c * l[2]};
     },
     {"diffuse", "specular", "combined"}, {"ambient", "coverage"}},
    {"normal flipped", [](TorusScene& s) { s.flip_normals = true; },
     {"diffuse", "combined"}, {"ambient", "coverage"}},
    {"half-pixel camera shift", [](TorusScene& s) { s.centre_x += 0.5; },
     {"diffuse", "specular", "combined"}, {}},
    {"missing ambient term", [](TorusScene& s) { s.with_ambient = false; },
     {"ambient", "combined"}, {"diffuse", "specular", "coverage"}},
};

class NegativeControl : public ::testing::TestWithParam<std::string> {};

TEST_P(NegativeControl, EveryFaultFailsWithTheRightComponent) {
  const Image good = test::render_torus({});
  const ToleranceSet tolerances = tolerance_preset(GetParam());
  for (const Fault& f : faults) {
    if (GetParam() == std::string("cross") && !f.cross_detects) continue;
    TorusScene s;
    f.apply(s);
    const ComparisonResult r = compare_images(good, test::render_torus(s), tolerances);
    const std::set<std::string> failed = failing(r);
    EXPECT_EQ(r.verdict, Verdict::fail) << f.name;
    for (const std::string& c : f.must_fail)
      EXPECT_TRUE(failed.count(c)) << f.name << ": " << c << " should fail under " << GetParam();
    for (const std::string& c : f.must_pass)
      EXPECT_FALSE(failed.count(c)) << f.name << ": " << c << " should pass under " << GetParam()
                                    << ": " << r.find(component_from_name(c, "test"))->reason;
  }
}

TEST_P(NegativeControl, IdenticalRendersPassWithZeroError) {
  const Image a = test::render_torus({});
  const Image b = test::render_torus({});
  const ComparisonResult r = compare_images(a, b, tolerance_preset(GetParam()));
  EXPECT_EQ(r.verdict, Verdict::pass);
  for (const ComponentResult& c : r.components) {
    EXPECT_EQ(c.find("all")->max.error, 0.0) << component_name(c.component);
    EXPECT_EQ(c.find("all")->rms, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, NegativeControl,
                         ::testing::Values("exact", "float", "half", "mesh", "cross"));

TEST(NegativeControlFiles, FaultSurvivesAnExrRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / ("adsx_nc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  TorusScene s;
  s.shininess += 1;
  write_exr(test::render_torus({}), (dir / "good.exr").string());
  write_exr(test::render_torus(s), (dir / "bad.exr").string());
  const Image a = read_image((dir / "good.exr").string());
  const Image b = read_image((dir / "bad.exr").string());
  std::filesystem::remove_all(dir);
  const ComparisonResult r = compare_images(a, b, tolerance_preset("half"));
  EXPECT_EQ(r.find(Component::specular)->verdict, Verdict::fail);
  EXPECT_EQ(r.find(Component::diffuse)->verdict, Verdict::pass);
}

}  // namespace
}  // namespace adsx
