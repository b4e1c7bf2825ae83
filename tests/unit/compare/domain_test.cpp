// Comparisons that leave the plain float domain: an 8-bit image is judged in its code
// values, and an image without alpha takes the other side's coverage.

#include "compare/compare.h"
#include "compare/report.h"
#include "synthetic.h"

#include <gtest/gtest.h>

namespace adsx {
namespace {

// The comparison as a record for its table.
ComparisonRecord record_of(const ComparisonResult& r) {
  ComparisonRecord record;
  record.backend_a = "ref";
  record.backend_b = "png";
  record.result = r;
  return record;
}

// `image` as an 8-bit writer would store it and OpenImageIO read it back: code/255.
Image stored_8bit(const Image& image, bool srgb) {
  Image out = image;
  for (int c = 0; c < out.channel_count(); ++c) {
    if (out.channels[static_cast<std::size_t>(c)] == "A") continue;
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) {
        const double v = std::clamp(static_cast<double>(out.at(x, y, c)), 0.0, 1.0);
        out.at(x, y, c) = static_cast<float>(std::round(255.0 * (srgb ? srgb_encode(v) : v)) / 255.0);
      }
  }
  out.quantisation = srgb ? "srgb8" : "linear8";
  return out;
}

TEST(Domain, AnExact8BitImagePassesInCodeValuesAndSaysSo) {
  const Image ref = test::render_torus(test::TorusScene{});
  for (bool srgb : {true, false}) {
    const Image png = stored_8bit(ref, srgb);
    const ComparisonResult r = compare_images(ref, png, tolerance_preset("float"));
    EXPECT_EQ(r.verdict, Verdict::pass) << format_table(record_of(r));
    EXPECT_EQ(r.domain, srgb ? "srgb8" : "linear8");
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_NE(r.notes[0].find(srgb ? "sRGB 8-bit code values" : "linear 8-bit code values"), std::string::npos);
    // The same image judged as float would fail the float preset by far.
    Image as_float = png;
    as_float.quantisation.clear();
    EXPECT_EQ(compare_images(ref, as_float, tolerance_preset("float")).verdict, Verdict::fail);
  }
}

TEST(Domain, OneCodeValueIsForgivenTwoFail) {
  const Image ref = test::render_torus(test::TorusScene{});
  Image png = stored_8bit(ref, true);
  const int g = png.channel_index("diffuse.G");
  png.at(32, 14, g) += 1.0f / 255.0f;  // an interior pixel, one code up
  ComparisonResult r = compare_images(ref, png, tolerance_preset("float"));
  EXPECT_NE(r.find(Component::diffuse)->verdict, Verdict::fail);
  png.at(32, 14, g) += 1.0f / 255.0f;  // two codes
  r = compare_images(ref, png, tolerance_preset("float"));
  EXPECT_EQ(r.find(Component::diffuse)->verdict, Verdict::fail);
  EXPECT_EQ(r.find(Component::ambient)->verdict, Verdict::pass);
  ToleranceSet loose = tolerance_preset("float");
  for (Component c : all_components()) loose[c].code_values = 2.0;
  EXPECT_NE(compare_images(ref, png, loose).find(Component::diffuse)->verdict, Verdict::fail);
}

TEST(Domain, WithoutAlphaCoverageAndEdgesAreNotJudged) {
  const Image ref = test::render_torus(test::TorusScene{});
  std::vector<std::string> rgb;
  for (const std::string& c : ref.channels)
    if (c != "A") rgb.push_back(c);
  Image b(ref.width, ref.height, rgb);
  for (int y = 0; y < ref.height; ++y)
    for (int x = 0; x < ref.width; ++x)
      for (std::size_t k = 0; k < rgb.size(); ++k) b.at(x, y, static_cast<int>(k)) = ref.at(x, y, ref.channel_index(rgb[k]));
  const ComparisonResult r = compare_images(ref, b, tolerance_preset("exact"));
  EXPECT_EQ(r.verdict, Verdict::pass);
  EXPECT_EQ(r.find(Component::coverage), nullptr) << "not compared";
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("has no alpha"), std::string::npos);
  // A wrong interior value is still seen.
  b.at(32, 14, b.channel_index("R")) += 0.5f;
  EXPECT_EQ(compare_images(ref, b, tolerance_preset("exact")).find(Component::combined)->verdict, Verdict::fail);
}

}  // namespace
}  // namespace adsx
