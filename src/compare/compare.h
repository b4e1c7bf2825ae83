#pragma once
// Per-component comparison of two canonical images (docs/comparing.md is the full
// description).
// Conventions:
//   - Inputs are canonical images (image/image.h); channels are looked up by name.
//     validate_inputs() runs first: same size, every needed channel (those of the
//     components compared, and A) present in both, every needed value finite.
//     Anything else throws InputError with one line naming the file; no arithmetic
//     is ever done on mismatched or non-finite data.
//   - Error of a value: abs = |a - b|, rel = abs / mean(|a|, |b|). Value semantics of
//     thresholds are idiff's (compare/tolerances.h). A pixel counts once in the
//     warn/fail counts when any channel of the component exceeds.
//   - mean and RMS are over (pixels x channels) of the set; PSNR = 20 log10(1 / rms):
//     the peak is 1.0, nominal linear white, fixed so PSNRs compare across scenes
//     (OIIO uses max(1, max |value|)); +inf when rms = 0.
//   - Pixel classes (each pixel in exactly one): interior = A == 1 in both images and
//     every 8-neighbour (inside the image) too, i.e. no neighbour whose coverage differs
//     in either image; edge = the rest of the pixels with A > 0 in either image;
//     background = A == 0 in both; then caller masks, which take pixels out of the
//     other classes (first mask wins). "all" is every pixel. "judged" is the set the
//     verdict looks at (see compare/verdict.h).
//   - Deterministic: one thread, scan order y, x, channel; ties for a maximum keep the
//     first value in scan order.
//   - 8-bit images: when B's quantisation is "srgb8" or "linear8" (image.h), A is encoded
//     the same way (clamped to [0, 1], the transfer function, ×255, rounded) and both are
//     compared in code values: fail beyond Tolerance::code_values (default 1), warn at
//     any difference; A itself (coverage) stays as it is. The result's notes say so.
//   - B without A (a renderer that writes no alpha): B takes A's coverage, so pixel
//     classes come from A alone; coverage is not compared and edge pixels are not judged.
//     The notes say so.

#include "compare/attribution.h"
#include "compare/tolerances.h"
#include "image/image.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace adsx {

enum class Verdict { pass, warn, fail };
const char* verdict_name(Verdict verdict);  // "pass", "warn", "fail"

// A caller-defined pixel class (e.g. "povray_shadow_tolerance"): reported on its own and
// never judged. `inside` has width*height entries, row-major, nonzero = in the class.
struct PixelMask {
  std::string name;
  std::vector<std::uint8_t> inside;

  static PixelMask from_pixels(std::string name, int width, int height,
                               const std::vector<std::array<int, 2>>& pixels);
  static PixelMask from_predicate(std::string name, int width, int height,
                                  const std::function<bool(int x, int y)>& contains);
};

struct CompareOptions {
  std::vector<Component> components = all_components();
  std::vector<PixelMask> masks;
  std::string name_a = "A";   // how messages and reports name the two files
  std::string name_b = "B";
  int list_limit = 20;        // coverage disagreements listed (all are counted)
};

// The largest error of a set and where it is; error < 0 when the set is empty.
struct MaxError {
  double error = -1.0;
  int x = -1, y = -1;
  std::string channel;
  double a = 0.0, b = 0.0;
};

// Half-ULP distances, present when either file stored a channel of the component as half.
struct UlpStats {
  bool present = false;
  long max = 0;
  int x = -1, y = -1;
  std::string channel;
  std::array<long, 4> histogram{};  // values at distance 0, 1, 2, more than 2
};

struct ClassMetrics {
  std::string name;  // all, interior, edge, background, <mask>, judged
  long pixels = 0;
  double mean = 0.0;
  double rms = 0.0;
  double psnr = 0.0;
  MaxError max;
  long warn_pixels = 0;
  long fail_pixels = 0;
  double warn_percent = 0.0;  // of this set's pixels
  double fail_percent = 0.0;
  UlpStats ulp;
};

struct ComponentResult {
  Component component = Component::combined;
  std::vector<std::string> channels;
  bool half = false;                   // either side stored one of its channels as half
  std::vector<ClassMetrics> classes;   // all, interior, edge, background, masks...
  ClassMetrics judged;                 // what the verdict was decided on
  long edge_unjudged = 0;              // edge pixels ignored by the policy
  long position_tolerance_passes = 0;  // edge pixels forgiven by a match within 1 px
  long judged_edge_fail_pixels = 0;    // judged failing pixels that are edge pixels
  long judged_edge_fail_coverage_differs = 0;  // of those, where A differs between the images
  // Judged failing pixels in the interior (the class "interior", which is always judged).
  long interior_fail_pixels() const {
    const ClassMetrics* m = find("interior");
    return m ? m->fail_pixels : 0;
  }
  Verdict verdict = Verdict::pass;
  std::string decided_by;              // the verdict step (compare/verdict.h)
  std::string reason;                  // one line with the numbers
  const ClassMetrics* find(const std::string& class_name) const;
};

struct CoverageDisagreement {
  int x = 0, y = 0;
  double a = 0.0, b = 0.0;
};

struct GeometryResult {
  long disagreements = 0;              // after position tolerance, when enabled
  long raw_disagreements = 0;          // before it
  std::vector<CoverageDisagreement> listed;  // the first list_limit, scan order
};

struct ComparisonResult {
  int width = 0, height = 0;
  std::string name_a, name_b;
  ToleranceSet tolerances;
  std::vector<ComponentResult> components;
  GeometryResult geometry;
  Verdict verdict = Verdict::pass;  // the worst component verdict
  std::string domain = "linear";    // what was compared: "linear", or "srgb8"/"linear8" code values
  Attribution attribution;          // B's combined image by the reference's terms (attribution.h)
  std::vector<std::string> notes;   // one line each: how the comparison departed from the plain one
  const ComponentResult* find(Component component) const;
};

// The components B has, as compare judges them by default: each whose channels B holds
// (coverage when it has A); `absent`, when given, gets the names of the others.
std::vector<Component> components_in(const Image& b, std::vector<std::string>* absent = nullptr);

// Throws InputError (one line) unless the images can be compared (see top of file).
void validate_inputs(const Image& a, const Image& b, const CompareOptions& options = {});

// Validates, measures every component and class, and decides the verdicts.
ComparisonResult compare_images(const Image& a, const Image& b, const ToleranceSet& tolerances,
                                const CompareOptions& options = {});

// Reads both files (image/image.h read_image), names them by path in messages, compares.
ComparisonResult compare_files(const std::string& path_a, const std::string& path_b,
                               const ToleranceSet& tolerances, CompareOptions options = {});

// Pixel class of every pixel (row-major): 0 background, 1 interior, 2 edge, 3 + k for
// options.masks[k]. Exposed for tests and reports; assumes validated inputs.
std::vector<std::uint8_t> classify_pixels(const Image& a, const Image& b,
                                          const std::vector<PixelMask>& masks);

}  // namespace adsx
