// Metrics on images with hand-computed differences, and input validation.

#include "compare/compare.h"
#include "compare/oiio_check.h"
#include "core/error.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace adsx {
namespace {

using test::constant_image;
using test::edit;

// 16x16, all values 0.5, A = 1; B has diffuse.R = 0.75 on the 4x3 box x 2..5, y 3..5.
struct BoxCase {
  Image a = constant_image(16, 16, 0.5f);
  Image b = constant_image(16, 16, 0.5f);
  BoxCase() {
    edit(b, "diffuse.R", [](int x, int y, float v) {
      return (x >= 2 && x <= 5 && y >= 3 && y <= 5) ? 0.75f : v;
    });
  }
};

ToleranceSet thresholds(double warn, double fail) {
  ToleranceSet t = tolerance_preset("exact");
  for (Component c : all_components()) {
    t[c].hard_max = std::numeric_limits<double>::infinity();
    t[c].warn = warn;
    t[c].fail = fail;
  }
  return t;
}

TEST(Metrics, BoxOfKnownErrorGivesExactNumbers) {
  BoxCase box;
  const ComparisonResult r = compare_images(box.a, box.b, thresholds(0.1, 0.2));
  const ComponentResult* d = r.find(Component::diffuse);
  ASSERT_NE(d, nullptr);
  const ClassMetrics& all = *d->find("all");
  // 12 values of error 0.25 among 16*16 pixels x 3 channels = 768 values.
  EXPECT_EQ(all.pixels, 256);
  EXPECT_DOUBLE_EQ(all.mean, 12 * 0.25 / 768);
  EXPECT_DOUBLE_EQ(all.rms, std::sqrt(12 * 0.0625 / 768));  // = 1/32
  EXPECT_DOUBLE_EQ(all.rms, 0.03125);
  EXPECT_NEAR(all.psnr, 20 * std::log10(32.0), 1e-12);
  EXPECT_DOUBLE_EQ(all.max.error, 0.25);
  EXPECT_EQ(all.max.x, 2);  // first in scan order
  EXPECT_EQ(all.max.y, 3);
  EXPECT_EQ(all.max.channel, "diffuse.R");
  EXPECT_FLOAT_EQ(static_cast<float>(all.max.a), 0.5f);
  EXPECT_FLOAT_EQ(static_cast<float>(all.max.b), 0.75f);
  EXPECT_EQ(all.warn_pixels, 12);
  EXPECT_EQ(all.fail_pixels, 12);
  EXPECT_DOUBLE_EQ(all.fail_percent, 100.0 * 12 / 256);
  EXPECT_FALSE(all.ulp.present);  // float data on both sides
  // The other components are untouched.
  for (Component c : {Component::ambient, Component::specular, Component::combined})
    EXPECT_EQ(r.find(c)->find("all")->max.error, 0.0) << component_name(c);
  EXPECT_EQ(d->verdict, Verdict::fail);
  EXPECT_EQ(d->decided_by, "fail_percent");
}

TEST(Metrics, PixelCountsOnceWhenSeveralChannelsExceed) {
  BoxCase box;
  edit(box.b, "diffuse.G", [](int x, int y, float v) {
    return (x >= 2 && x <= 5 && y >= 3 && y <= 5) ? 0.25f : v;
  });
  const ComparisonResult r = compare_images(box.a, box.b, thresholds(0.1, 0.2));
  const ClassMetrics& all = *r.find(Component::diffuse)->find("all");
  EXPECT_EQ(all.fail_pixels, 12);  // 24 failing values on 12 pixels
  EXPECT_DOUBLE_EQ(all.mean, 24 * 0.25 / 768);
}

TEST(Metrics, RelativeThresholdAcceptsWhatAbsoluteRejects) {
  BoxCase box;  // error 0.25, relative 0.25 / mean(0.5, 0.75) = 0.4
  ToleranceSet t = thresholds(0.1, 0.1);
  t[Component::diffuse].fail_relative = 0.41;
  EXPECT_EQ(compare_images(box.a, box.b, t).find(Component::diffuse)->judged.fail_pixels, 0);
  t[Component::diffuse].fail_relative = 0.39;
  EXPECT_EQ(compare_images(box.a, box.b, t).find(Component::diffuse)->judged.fail_pixels, 12);
}

TEST(Metrics, IdenticalImagesHaveZeroErrorAndPassExact) {
  const Image a = test::render_torus({});
  const ComparisonResult r = compare_images(a, a, tolerance_preset("exact"));
  EXPECT_EQ(r.verdict, Verdict::pass);
  for (const ComponentResult& c : r.components) {
    for (const ClassMetrics& m : c.classes) {
      EXPECT_EQ(m.mean, 0.0);
      EXPECT_EQ(m.rms, 0.0);
      EXPECT_TRUE(m.pixels == 0 || m.max.error == 0.0) << m.name;
      EXPECT_TRUE(std::isinf(m.psnr));
      EXPECT_EQ(m.fail_pixels, 0);
      EXPECT_EQ(m.warn_pixels, 0);
    }
  }
  EXPECT_EQ(r.geometry.raw_disagreements, 0);
}

TEST(Metrics, AllClassAgreesWithOpenImageIO) {
  // Seeded random perturbations; OIIO's compare is the independent oracle.
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image a = test::render_torus({});
  Image b = a;
  for (float& v : b.pixels) v += u(rng) < 0.1f ? (u(rng) - 0.5f) * 0.02f : 0.0f;
  Tolerance t;
  t.warn = 0.002;
  t.fail = 0.006;
  t.fail_relative = 0.01;
  ToleranceSet set = tolerance_preset("exact");
  for (Component c : all_components()) set[c] = t;
  const ComparisonResult r = compare_images(a, b, set);
  for (Component c : all_components()) {
    const ClassMetrics& all = *r.find(c)->find("all");
    const OiioCompareNumbers o = oiio_compare(a, b, c, t);
    EXPECT_NEAR(all.mean, o.mean, 1e-9) << component_name(c);
    EXPECT_NEAR(all.rms, o.rms, 1e-9) << component_name(c);
    EXPECT_NEAR(all.max.error, o.max_error, 1e-7) << component_name(c);
    EXPECT_EQ(all.fail_pixels, o.fail_pixels) << component_name(c);
    EXPECT_EQ(all.warn_pixels, o.warn_pixels) << component_name(c);
  }
}

std::string input_error(const Image& a, const Image& b, const CompareOptions& o = {}) {
  try {
    compare_images(a, b, tolerance_preset("exact"), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Validation, NanPixelIsAnInputError) {
  Image a = constant_image(8, 8, 0.5f), b = a;
  b.at(3, 4, b.channel_index("specular.G")) = std::nanf("");
  CompareOptions o;
  o.name_b = "b.exr";
  const std::string msg = input_error(a, b, o);
  EXPECT_NE(msg.find("b.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(3, 4)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("specular.G"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(Validation, InfinityInAIsAnInputError) {
  Image a = constant_image(8, 8, 0.5f), b = a;
  a.at(0, 0, a.channel_index("A")) = INFINITY;
  EXPECT_NE(input_error(a, b).find("non-finite"), std::string::npos);
}

TEST(Validation, DifferentSizesAreAnInputError) {
  const std::string msg = input_error(constant_image(8, 8, 0.5f), constant_image(8, 9, 0.5f));
  EXPECT_NE(msg.find("8x8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("8x9"), std::string::npos) << msg;
}

TEST(Validation, MissingChannelIsAnInputError) {
  const Image a = constant_image(8, 8, 0.5f);
  Image b(8, 8, {"R", "G", "B", "A"});
  const std::string msg = input_error(a, b);
  EXPECT_NE(msg.find("missing channel ambient.R"), std::string::npos) << msg;
  // Comparing only the combined colour needs only R, G, B and A.
  CompareOptions only_rgb;
  only_rgb.components = {Component::combined, Component::coverage};
  EXPECT_EQ(input_error(a, b, only_rgb), "");
}

TEST(Validation, MaskOfWrongSizeIsAnInputError) {
  const Image a = constant_image(8, 8, 0.5f);
  CompareOptions o;
  o.masks.push_back(PixelMask{"bad", std::vector<std::uint8_t>(10, 0)});
  EXPECT_NE(input_error(a, a, o).find("mask bad"), std::string::npos);
}

}  // namespace
}  // namespace adsx
