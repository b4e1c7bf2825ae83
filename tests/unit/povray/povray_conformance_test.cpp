// Conformance: every golden scene POV-Ray can express, rendered by the reference and by
// POV-Ray, compared per term. Interior pixels (covered in both images, and so are their
// 8 neighbours) must be within 1 half ULP of the reference rounded to half: POV-Ray
// computes in float and writes half, so 1 ULP allows a rounding that float arithmetic
// tips the other way. Coverage may differ only at silhouette pixels (near-tangent rays,
// where POV-Ray's quartic tolerances decide). Negative controls: deliberately wrong
// mappings must fail the same comparison.

#include "common/renderers.h"
#include "exporters/common/process.h"
#include "exporters/povray/runner.h"
#include "povray_test_util.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace adsx {
namespace {

namespace fs = std::filesystem;

// Half ULP tolerance for interior pixels (see the file comment).
constexpr long max_interior_half_ulp = 1;
// Silhouette disagreements allowed, as a fraction of all pixels: rays that graze the
// torus within POV-Ray's root tolerance (1e-4) are a thin band at the outline.
constexpr double max_coverage_mismatch = 0.01;
// Size cap for the test renders: each side at most this many pixels, aspect kept.
constexpr int max_side = 64;

// The binary16 bits of v rounded to nearest even, as a cast to _Float16 gives them
// (which clang 14 lacks on x86): checked against GCC's cast for every non-NaN float.
std::uint16_t half_bits(float v) {
  std::uint32_t f;
  std::memcpy(&f, &v, sizeof f);
  const auto sign = static_cast<std::uint16_t>((f >> 16) & 0x8000u);
  const std::uint32_t magnitude = f & 0x7fffffffu;
  if (magnitude > 0x7f800000u) return sign | 0x7e00u;   // NaN
  if (magnitude >= 0x477ff000u) return sign | 0x7c00u;  // 65520 and up round to inf
  if (magnitude < 0x38800000u)                          // below 2^-14: a subnormal half
    return sign | static_cast<std::uint16_t>(std::nearbyint(std::fabs(v) * 0x1p24f));
  // Round the 13 dropped mantissa bits to nearest even, then rebias the exponent.
  const std::uint32_t rounded = magnitude + 0xfffu + ((magnitude >> 13) & 1u);
  return sign | static_cast<std::uint16_t>((rounded - 0x38000000u) >> 13);
}

// Ordered position of a float's half rounding on the number line (±0 the same place).
long half_place(float v) {
  const std::uint16_t bits = half_bits(v);
  const long magnitude = bits & 0x7fff;
  return (bits & 0x8000) ? -magnitude : magnitude;
}

struct Diff {
  long interior_pixels = 0;
  long interior_over = 0;  // channel values more than max_interior_half_ulp apart
  long worst_ulp = 0;
  long coverage_mismatch = 0;
  long coverage_mismatch_off_edge = 0;  // mismatches where the reference has no edge
  std::string worst_where;
};

Diff diff_images(const Image& ref, const Image& pov) {
  Diff d;
  const int a_ref = ref.channel_index("A"), a_pov = pov.channel_index("A");
  const int w = ref.width, h = ref.height;
  auto covered = [&](int x, int y) {
    return ref.at(x, y, a_ref) == 1.0f && pov.at(x, y, a_pov) == 1.0f;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Coverage at half precision: POV-Ray's alpha of 3 hits in 10 samples is half(0.3).
      if (half_place(ref.at(x, y, a_ref)) != half_place(pov.at(x, y, a_pov))) {
        ++d.coverage_mismatch;
        bool edge = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
            const float here = ref.at(x, y, a_ref);
            edge = edge || ref.at(nx, ny, a_ref) != here || (here != 0.0f && here != 1.0f);
          }
        if (!edge) ++d.coverage_mismatch_off_edge;
      }
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          interior = interior && covered(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1));
      if (!interior) continue;
      ++d.interior_pixels;
      for (const std::string& c : canonical_channels()) {
        if (c == "A" || !pov.has_channel(c)) continue;  // a term POV-Ray cannot express
        const long ulp = std::labs(half_place(ref.at(x, y, ref.channel_index(c))) -
                                   half_place(pov.at(x, y, pov.channel_index(c))));
        if (ulp > max_interior_half_ulp) ++d.interior_over;
        if (ulp > d.worst_ulp) {
          d.worst_ulp = ulp;
          d.worst_where = c + " at (" + std::to_string(x) + ", " + std::to_string(y) + "): ref " +
                          std::to_string(ref.at(x, y, ref.channel_index(c))) + " povray " +
                          std::to_string(pov.at(x, y, pov.channel_index(c)));
        }
      }
    }
  return d;
}

Scene shrunk(Scene s) {
  const int side = std::max(s.image.width, s.image.height);
  const int divisor = (side + max_side - 1) / max_side;
  if (divisor > 1 && s.image.width % divisor == 0 && s.image.height % divisor == 0) {
    s.image.width /= divisor;
    s.image.height /= divisor;
  }
  return s;
}

Diff reference_vs_povray(const Scene& scene, const std::string& tag, PovrayFault fault,
                         std::string& failure) {
  PovrayRunOptions o;
  o.scratch_directory = (fs::temp_directory_path() /
                         ("adsx_povray_conf_" + std::to_string(getpid()) + "_" + tag)).string();
  o.timeout_seconds = 120.0;
  o.writer.fault = fault;
  const PovrayRunResult r = run_povray(scene, "", o);
  if (r.outcome != RunOutcome::ok) {
    failure = std::string(to_string(r.outcome)) + ": " + r.message;
    return {};
  }
  RenderOptions ro;
  ro.threads = 2;
  const Image ref = render(scene, ro);
  fs::remove_all(o.scratch_directory);
  return diff_images(ref, r.image);
}

bool povray_available() { return !find_executable("povray").empty(); }

#define ADSX_NEED_POVRAY() ADSX_NEED_RENDERER(povray_available(), "povray not found on PATH", "")

TEST(PovrayConformance, GoldenScenesPerTerm) {
  ADSX_NEED_POVRAY();
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(ADSX_SOURCE_DIR "/golden/scenes"))
    if (e.path().extension() == ".json") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  int compared = 0, partial = 0;
  for (const fs::path& p : paths) {
    Scene scene = shrunk(load_scene(p.string()));
    const TermSupport x = povray_expressibility(scene);
    if (!x.any()) {
      std::cout << "[ note ] " << p.filename().string() << ": not expressible: " << x.first_problem().reason << "\n";
      continue;
    }
    // A term POV-Ray cannot express is left out; the others are compared.
    for (Component c : x.absent()) {
      std::cout << "[ note ] " << p.filename().string() << ": " << component_name(c)
                << " not expressible: " << x[c].reason << "\n";
      if (c != Component::coverage) ++partial;
    }
    std::string failure;
    Diff d = reference_vs_povray(scene, p.stem().string(), PovrayFault::none, failure);
    ASSERT_TRUE(failure.empty()) << p << ": " << failure;
    if (d.interior_pixels <= 50) {
      // Thin objects (thin-grazing) have no interior at the shrunk size: use the scene's own.
      scene = load_scene(p.string());
      d = reference_vs_povray(scene, p.stem().string() + "-full", PovrayFault::none, failure);
      ASSERT_TRUE(failure.empty()) << p << ": " << failure;
    }
    ++compared;
    std::cout << "[ note ] " << p.filename().string() << ": " << scene.image.width << "x"
              << scene.image.height << ", interior " << d.interior_pixels << " px, over "
              << max_interior_half_ulp << " ULP: " << d.interior_over << ", worst " << d.worst_ulp
              << " ULP " << d.worst_where << ", coverage mismatches " << d.coverage_mismatch << "\n";
    EXPECT_GT(d.interior_pixels, 50) << p;
    EXPECT_EQ(d.interior_over, 0) << p << ": worst " << d.worst_ulp << " ULP, " << d.worst_where;
    EXPECT_EQ(d.coverage_mismatch_off_edge, 0) << p;
    EXPECT_LE(d.coverage_mismatch, max_coverage_mismatch * scene.image.width * scene.image.height) << p;
  }
  EXPECT_GE(compared, 3);
  EXPECT_GE(partial, 2);  // two-lights-coloured and classic-materials: their exact terms only
}

// The control scene: asymmetric in x (so a mirror shows), Blinn (so roughness shows),
// wide image (so a vertical/horizontal fov mix-up shows).
Scene control_scene() {
  return test::scene_from_json(
      test::basic_scene_json(64, 40, R"("shading": { "specular": "blinn-phong" },)"));
}

TEST(PovrayConformance, ControlSceneConforms) {
  ADSX_NEED_POVRAY();
  std::string failure;
  const Diff d = reference_vs_povray(control_scene(), "control", PovrayFault::none, failure);
  ASSERT_TRUE(failure.empty()) << failure;
  EXPECT_GT(d.interior_pixels, 200);
  EXPECT_EQ(d.interior_over, 0) << d.worst_where;
}

// The mesh torus (mesh2 from make_torus_mesh) and grid+centre anti-aliasing (POV-Ray's
// method 1 at threshold 0) conform the same way.
TEST(PovrayConformance, MeshAndAntialiasingConform) {
  ADSX_NEED_POVRAY();
  std::string mesh = test::basic_scene_json(64, 40);
  const std::string material = "\"material\": \"m\"";
  mesh.replace(mesh.find(material), material.size(),
               R"("material": "m", "tessellation": { "rings": 32, "sides": 16 })");
  std::string aa = test::basic_scene_json(48, 32);
  aa.replace(aa.find("\"height\": 32"), 12,
             R"("height": 32, "samples_per_pixel": 9, "sample_pattern": "grid+centre")");
  const std::pair<const char*, std::string> cases[] = {{"mesh", mesh}, {"aa", aa}};
  for (const auto& [tag, json] : cases) {
    std::string failure;
    const Diff d = reference_vs_povray(test::scene_from_json(json), tag, PovrayFault::none, failure);
    ASSERT_TRUE(failure.empty()) << tag << ": " << failure;
    std::cout << "[ note ] " << tag << ": interior " << d.interior_pixels << " px, over "
              << d.interior_over << ", worst " << d.worst_ulp << " ULP " << d.worst_where
              << ", coverage mismatches " << d.coverage_mismatch << "\n";
    EXPECT_GT(d.interior_pixels, 200) << tag;
    EXPECT_EQ(d.interior_over, 0) << tag << ": " << d.worst_where;
    EXPECT_EQ(d.coverage_mismatch_off_edge, 0) << tag;
  }
}

TEST(PovrayConformance, WrongMappingsFail) {
  ADSX_NEED_POVRAY();
  const PovrayFault faults[] = {PovrayFault::roughness_not_inverted, PovrayFault::fov_not_converted,
                                PovrayFault::handedness_not_flipped};
  for (PovrayFault fault : faults) {
    std::string failure;
    const Diff d = reference_vs_povray(control_scene(), "fault" + std::to_string(static_cast<int>(fault)),
                                       fault, failure);
    ASSERT_TRUE(failure.empty()) << failure;
    const bool fails = d.interior_over > 0 || d.coverage_mismatch_off_edge > 0;
    EXPECT_TRUE(fails) << "fault " << static_cast<int>(fault) << " passed conformance";
    std::cout << "[ note ] fault " << static_cast<int>(fault) << ": interior over " << d.interior_over
              << " of " << d.interior_pixels << ", coverage mismatches " << d.coverage_mismatch << "\n";
  }
}

}  // namespace
}  // namespace adsx
