// The attribution (compare/attribution.h): each term on its own channel when B has one,
// the combined image only for the terms it lacks; gains with their standard errors,
// bounded ("not determined"), and no gains at all, with the reason, from too few
// unclamped interior pixels. Also the edge-only clause of a component's reason line
// and the one-line refusal of non-finite values (compare.cpp).

#include "compare/compare.h"
#include "core/error.h"
#include "synthetic.h"

#include "common/pictures.h"

#include <gtest/gtest.h>

#include <cmath>

namespace adsx {
namespace {

using test::TorusScene;
using test::edit;
using test::render_torus;

using testing::combined_only;

// The combined channels made again from the three term channels.
void resum(Image& img) {
  for (int k = 0; k < 3; ++k) {
    const char* c = k == 0 ? "R" : k == 1 ? "G" : "B";
    const int out = img.channel_index(c);
    const int a = img.channel_index(std::string("ambient.") + c), d = img.channel_index(std::string("diffuse.") + c),
              s = img.channel_index(std::string("specular.") + c);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) img.at(x, y, out) = img.at(x, y, a) + img.at(x, y, d) + img.at(x, y, s);
  }
}

void scale_term(Image& img, const std::string& term, float f) {
  for (const char* c : {"R", "G", "B"}) edit(img, term + "." + c, [f](int, int, float v) { return v * f; });
}

// Compares the components B has, as adsx compare does.
ComparisonResult compare_present(const Image& a, const Image& b) {
  CompareOptions o;
  o.components = components_in(b);
  return compare_images(a, b, tolerance_preset("exact"), o);
}

Attribution attribution_of(const Image& a, const Image& b) { return compare_present(a, b).attribution; }

TEST(Attribution, TheReferenceComparedWithItselfGetsOneEverywhere) {
  const Image a = render_torus(TorusScene{});
  const Attribution own = attribution_of(a, a);
  ASSERT_TRUE(own.present);
  EXPECT_EQ(own.line().rfind("attribution: ambient ×1.00±0.00, diffuse ×1.00±0.00, specular ×1.00±0.00 "
                             "(each term on its own channel, ",
                             0),
            0u)
      << own.line();
  const Attribution combined = attribution_of(a, combined_only(a));
  EXPECT_EQ(combined.line().rfind("attribution: ambient ×1.00±0.00, diffuse ×1.00±0.00, specular ×1.00±0.00 "
                                  "(fitted to the combined image, residual ",
                                  0),
            0u)
      << combined.line();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(own.gain[k], 1.0, 1e-9);
    EXPECT_NEAR(combined.gain[k], 1.0, 1e-6);
    EXPECT_TRUE(own.own_channel[k]);
    EXPECT_FALSE(combined.own_channel[k]);
  }
}

// A highlight at half strength: ×0.50 from its own channel and from the combined image
// alone; the other terms stay 1.00 (the negative control of each other).
TEST(Attribution, AHalfStrengthHighlightReadsHalf) {
  const Image a = render_torus(TorusScene{});
  Image b = a;
  scale_term(b, "specular", 0.5f);
  resum(b);
  for (const Attribution& at : {attribution_of(a, b), attribution_of(a, combined_only(b))}) {
    EXPECT_NE(at.line().find("ambient ×1.00±0.00, diffuse ×1.00±0.00, specular ×0.50±0.00"), std::string::npos)
        << at.line();
    EXPECT_NEAR(at.gain[2], 0.5, 1e-6);
  }
}

// B's own channels where only the ambient one is wrong: ambient ≠ 1, diffuse and
// specular 1.00. And an exact ambient channel is reported exact even when another term
// has the wrong shape, where a fit of the combined image alone blames ambient too.
TEST(Attribution, EachTermIsFittedOnItsOwnChannel) {
  const Image a = render_torus(TorusScene{});
  Image wrong_ambient = a;
  scale_term(wrong_ambient, "ambient", 1.6f);
  resum(wrong_ambient);
  const Attribution at = attribution_of(a, wrong_ambient);
  EXPECT_NE(at.line().find("ambient ×1.60±0.00, diffuse ×1.00±0.00, specular ×1.00±0.00 (each term on its own channel"),
            std::string::npos)
      << at.line();

  TorusScene sharper;
  sharper.shininess = 60.0;  // the highlight of the wrong shape
  const Image other = render_torus(sharper);
  Image wrong_shape = a;
  for (const char* c : {"R", "G", "B"}) {
    const int from = other.channel_index(std::string("specular.") + c);
    edit(wrong_shape, std::string("specular.") + c, [&](int x, int y, float) { return other.at(x, y, from); });
  }
  resum(wrong_shape);
  const Attribution own = attribution_of(a, wrong_shape);
  EXPECT_TRUE(own.determined[0] && own.determined[1]) << own.line();
  EXPECT_NEAR(own.gain[0], 1.0, 1e-9) << own.line();
  EXPECT_NEAR(own.gain[1], 1.0, 1e-9) << own.line();
  EXPECT_GT(std::fabs(own.gain[2] - 1.0), 0.1) << own.line();
  // Negative control: the combined image alone confounds the terms.
  const Attribution combined = attribution_of(a, combined_only(wrong_shape));
  EXPECT_GT(std::fabs(combined.gain[0] - 1.0), 0.01) << combined.line();
}

// The combined image is fitted only for the terms B has no channels for: B with its
// ambient and diffuse channels (exact) and a combined image whose highlight is half.
TEST(Attribution, TheCombinedImageOnlyForTheTermsBLacks) {
  const Image a = render_torus(TorusScene{});
  Image half = a;
  scale_term(half, "specular", 0.5f);
  resum(half);
  Image b(a.width, a.height, {"R", "G", "B", "A", "ambient.R", "ambient.G", "ambient.B", "diffuse.R", "diffuse.G", "diffuse.B"});
  for (std::size_t c = 0; c < b.channels.size(); ++c) {
    const int from = half.channel_index(b.channels[c]);
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) b.at(x, y, static_cast<int>(c)) = half.at(x, y, from);
  }
  const Attribution at = attribution_of(a, b);
  EXPECT_NE(at.line().find("specular ×0.50±0.00 (ambient, diffuse on their own channel; specular from the combined image"),
            std::string::npos)
      << at.line();
}

// A term zero in the reference and a term B lacks altogether are told apart.
TEST(Attribution, ATermNotFittedSaysWhy) {
  TorusScene s;
  s.ks = {0.0, 0.0, 0.0};
  const Image a = render_torus(s);
  Image b(a.width, a.height, {"A", "ambient.R", "ambient.G", "ambient.B", "specular.R", "specular.G", "specular.B"});
  for (std::size_t c = 0; c < b.channels.size(); ++c) {
    const int from = a.channel_index(b.channels[c]);
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) b.at(x, y, static_cast<int>(c)) = a.at(x, y, from);
  }
  const Attribution at = attribution_of(a, b);
  EXPECT_EQ(at.line().rfind("attribution: ambient ×1.00±0.00, diffuse not in B, specular ×— (none in the reference) (", 0), 0u)
      << at.line();
}

// 8-bit B: clamped pixels leave the fit; with fewer than attribution_min_pixels left
// there are no gains and the line says how many there were. Negative control: the
// same image unclamped has gains.
TEST(Attribution, TooFewUnclampedPixelsSaySo) {
  const Image a = render_torus(TorusScene{});
  Image b = combined_only(a);
  b.quantisation = "linear8";
  for (const char* c : {"R", "G", "B"})
    edit(b, c, [](int, int, float v) { return std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f; });
  const Attribution fine = attribution_of(a, b);
  EXPECT_TRUE(fine.unavailable.empty()) << fine.line();
  EXPECT_NEAR(fine.gain[1], 1.0, 0.02) << fine.line();
  Image clamped = b;
  for (const char* c : {"R", "G", "B"}) edit(clamped, c, [](int, int, float) { return 1.0f; });
  const Attribution none = attribution_of(a, clamped);
  ASSERT_TRUE(none.present);
  EXPECT_EQ(none.line(), "attribution: not enough unclamped interior pixels (0 of " +
                             std::to_string(none.interior_pixels) + ")");
  EXPECT_GT(none.interior_pixels, 500);
}

// A term A barely has (a few tiny values) with a B that has nothing to do with it: a
// wild gain is "not determined", never a number like ×-1.6e26.
TEST(Attribution, AWildGainIsNotDetermined) {
  TorusScene s;
  s.ks = {0.0, 0.0, 0.0};
  Image a = render_torus(s);
  edit(a, "specular.G", [](int x, int y, float v) { return x == 32 && y == 20 ? 1e-20f : v; });
  Image b = combined_only(a);
  edit(b, "G", [](int x, int y, float v) { return x == 32 && y == 20 ? v + 0.3f : v; });
  const Attribution at = attribution_of(a, b);
  ASSERT_TRUE(at.fitted[2]) << at.line();
  EXPECT_FALSE(at.determined[2]) << at.line();
  EXPECT_NE(at.line().find("specular not determined"), std::string::npos) << at.line();
  EXPECT_EQ(at.line().find("e+"), std::string::npos) << at.line();
  EXPECT_TRUE(at.determined[0] && at.determined[1]) << at.line();
}

// A failure confined to silhouette pixels says so in the component's reason line; one
// on an interior pixel does not (the negative control).
TEST(ReasonLine, AFailureOnlyOnSilhouettePixelsSaysSo) {
  const Image a = render_torus(TorusScene{});
  const std::vector<std::uint8_t> classes = classify_pixels(a, a, {});
  Image b = a;
  long edge = 0;
  edit(b, "specular.R", [&](int x, int y, float v) {
    const bool is_edge = classes[static_cast<std::size_t>(y) * a.width + x] == 2;
    edge += is_edge ? 1 : 0;
    return is_edge ? v + 0.25f : v;
  });
  const ComparisonResult r = compare_images(a, b, tolerance_preset("exact"));
  const ComponentResult* spec = r.find(Component::specular);
  ASSERT_EQ(spec->verdict, Verdict::fail);
  EXPECT_EQ(spec->interior_fail_pixels(), 0);
  EXPECT_NE(spec->reason.find("; all " + std::to_string(edge) + " failing pixels are silhouette pixels (the interior passes)"),
            std::string::npos)
      << spec->reason;
  edit(b, "specular.R", [](int x, int y, float v) { return x == 32 && y == 20 ? v + 0.25f : v; });
  const ComparisonResult interior = compare_images(a, b, tolerance_preset("exact"));
  EXPECT_EQ(interior.find(Component::specular)->interior_fail_pixels(), 1);
  EXPECT_EQ(interior.find(Component::specular)->reason.find("silhouette"), std::string::npos)
      << interior.find(Component::specular)->reason;
}

// Non-finite values: how many, where, and how many lie where the reference's specular
// is 0 — in one line.
TEST(NonFiniteRefusal, CountsLocatesAndRelatesToTheReference) {
  const Image a = render_torus(TorusScene{});
  const int sr = a.channel_index("specular.R");
  Image b = a;
  long zero_specular = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (a.at(x, y, a.channel_index("A")) == 1.0f && a.at(x, y, sr) == 0.0f) {
        b.at(x, y, b.channel_index("specular.G")) = std::nanf("");
        ++zero_specular;
      }
  ASSERT_GT(zero_specular, 50);
  CompareOptions o;
  o.name_a = "a.exr";
  o.name_b = "b.exr";
  std::string message;
  try {
    compare_images(a, b, tolerance_preset("exact"), o);
  } catch (const InputError& e) {
    message = e.what();
  }
  const std::string n = std::to_string(zero_specular);
  EXPECT_EQ(message.rfind("b.exr: " + n + " non-finite values (" + n + " NaN) in " + n + " pixels within x ", 0), 0u)
      << message;
  EXPECT_NE(message.find("of those pixels all where a.exr's specular is 0"), std::string::npos) << message;
  EXPECT_NE(message.find("pow(c, n) with c < 0?"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  // Negative control: NaN where the reference's specular is not 0 claims no such thing.
  Image lit = a;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (a.at(x, y, sr) > 0.0f) lit.at(x, y, lit.channel_index("specular.G")) = std::nanf("");
  try {
    compare_images(a, lit, tolerance_preset("exact"), o);
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("of those pixels none where a.exr's specular is 0"), std::string::npos) << message;
  EXPECT_EQ(message.find("pow("), std::string::npos) << message;
}

}  // namespace
}  // namespace adsx
