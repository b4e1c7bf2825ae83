#pragma once
// Tolerance sets for `compare` (docs/comparing.md, "Tolerances").
// Conventions:
//   - Thresholds are on linear values of the canonical image: `warn`/`fail` are absolute
//     differences |a - b|; `*_relative` are |a - b| / mean(|a|, |b|) (idiff's definition).
//     A value fails when !(abs <= fail) && !(rel <= fail_relative), so either bound
//     accepts it and NaN never passes. Warn is the same test with the warn numbers.
//   - Percentages are of pixels (a pixel counts once if any channel exceeds), in 0..100.
//   - `hard_max` = +inf and an empty `ulp_max` mean "no limit".
//   - Sets come from named presets or JSON; a bad file or key throws InputError naming
//     the file and the JSON pointer.

#include "image/components.h"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace adsx {

// What to do with edge pixels (silhouettes, coverage boundaries) in the verdict.
enum class EdgePolicy {
  strict,              // judged like every other pixel
  ignore,              // reported, never judged
  position_tolerance,  // judged unless a pixel within 1 px matches (VK-GL-CTS style)
};
const char* edge_policy_name(EdgePolicy policy);

struct Tolerance {
  double warn = 0.0;
  double warn_relative = 0.0;
  double warn_percent = 0.0;  // warn when more than this % of judged pixels warn
  double fail = 0.0;
  double fail_relative = 0.0;
  double fail_percent = 0.0;  // fail when more than this % of judged pixels fail
  double hard_max = std::numeric_limits<double>::infinity();  // fail when any error exceeds
  std::optional<long> ulp_max;  // half ULPs; applied only when a side holds half data
  EdgePolicy edge = EdgePolicy::strict;
  // 8-bit images (Image::quantisation): fail beyond this many code values; replaces
  // warn/fail there (compare.h, "8-bit images").
  double code_values = 1.0;
};

// Geometry: where the two images disagree on coverage (channel A), independently of shading.
struct GeometryTolerance {
  double coverage_threshold = 0.0;  // |A_a - A_b| above this is a disagreement
  long max_pixels = 0;              // more disagreeing pixels than this fails
  bool position_tolerance = false;  // forgive a disagreement matched within 1 px both ways
};

struct ToleranceSet {
  std::string name = "exact";
  Tolerance per_component[5];  // indexed by Component
  GeometryTolerance geometry;

  Tolerance& operator[](Component c) { return per_component[static_cast<int>(c)]; }
  const Tolerance& operator[](Component c) const { return per_component[static_cast<int>(c)]; }
};

// Names of the presets, in documentation order: exact, float, half, mesh, cross.
const std::vector<std::string>& tolerance_preset_names();
// Throws InputError listing the presets when `name` is not one.
ToleranceSet tolerance_preset(const std::string& name);

// Parses a tolerance file (docs/comparing.md); `file` names it in messages.
ToleranceSet parse_tolerances(const std::string& json_text, const std::string& file);
// A preset name, or else a path to a JSON file.
ToleranceSet load_tolerances(const std::string& preset_or_path);

// The set as JSON text (the same schema parse_tolerances reads; +inf written as null).
std::string tolerances_to_json(const ToleranceSet& set);

}  // namespace adsx
