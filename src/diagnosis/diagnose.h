#pragma once
// The diagnosis of a failing comparison (docs/comparing.md, "Diagnosis"): which
// catalogued mistake (catalogue.h) explains B. Conventions:
//   - `scene` is the scene as the reference renders it for B (the tessellated copy when
//     B drew a mesh); `reference` its reference render; `b` B's image as compare reads
//     it; `tolerances` the unit's; `components` those the comparison judged.
//   - Hypotheses: the correct model with fitted term gains (a term scaled or left out),
//     every catalogue entry that can change this scene and that B can show (rendered by
//     VariantRenderer), and pairs of the entries best on each component. Two
//     continuous fits, a tone curve B ≈ k·A^γ and the light's direction or position,
//     are ranked last and said as measurements, never named.
//   - A hypothesis *explains* B when B compared with its render passes under the unit's
//     own tolerances (the same compare_images). Its residual is the RMS of B minus its
//     render over the interior pixels of the judged components, linear (an 8-bit B
//     decoded, the render clamped to [0, 1] as B's file was).
//   - A hypothesis is *invisible* on the scene when its render passes against the
//     reference itself: the scene cannot tell it from the correct model; it is left out.
//   - Ranking: explaining hypotheses first, then by residual. A mistake is named only
//     when it explains B and no other hypothesis does (or every other one that does
//     leaves at least `clearly_better` times its residual, and is not a simpler form of
//     it); a residual under a tenth of B's own per-value tolerance counts as that floor
//     (B's noise); when two explain B alike, both are named with a scene that tells them apart;
//     when none explains B, "no known mistake explains B (closest: …)".
//   - The scene's conventions (scene/conventions.h) are its model: the entries it
//     adopts are no hypotheses (not_applicable says so), the others are drawn on top of
//     them, and "the correct model" is the scene's. A named mistake that is a
//     convention some scene could adopt is said to be one, with the profile that holds
//     it and the "conventions" value that adopts it.
//   - Deterministic: one thread per render as the renderer's rules, a fixed order.

#include "compare/compare.h"
#include "diagnosis/catalogue.h"
#include "image/image.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx {

struct Hypothesis {
  std::string id;      // "no-renormalise", "blinn-for-phong+gamma-twice", "gains", "tone curve"
  std::string title;   // in words: "interpolated normal not renormalised", "specular ×0.50"
  std::vector<std::string> mistakes;  // catalogue ids (empty: gains, tone curve)
  double residual = 0.0;              // interior RMS, linear
  bool explains = false;              // B passes against it under the unit's tolerances
  std::string failing;                // when not: the first failing component's reason
  double gain[3] = {1.0, 1.0, 1.0};   // "gains": the term gains
};

enum class DiagnosisOutcome {
  none,        // B matches the reference: nothing to explain
  named,       // one hypothesis explains B, clearly better than the rest
  ambiguous,   // several explain B alike on this scene
  unexplained  // no hypothesis explains B
};

struct Diagnosis {
  DiagnosisOutcome outcome = DiagnosisOutcome::none;
  double correct_residual = 0.0;        // of the correct model (the reference)
  std::vector<Hypothesis> ranked;       // best first
  std::vector<std::string> invisible;   // catalogue ids this scene cannot tell from correct
  std::vector<std::string> not_applicable;  // "spot-cone-ignored: the scene has no spot light"
  std::string line;                     // "diagnosis: likely …" / "diagnosis: no known mistake …"
  double seconds = 0.0;
};

struct DiagnoseOptions {
  std::vector<Component> components = all_components();
  int pair_candidates = 4;       // pairs are made of the best this many single entries
  double clearly_better = 3.0;   // a named hypothesis leaves every other explaining one this far behind
  // Diagnostic scenes to suggest when two hypotheses explain B alike: (name, scene).
  std::vector<std::pair<std::string, Scene>> telling_scenes;
};

Diagnosis diagnose(const Scene& scene, const Image& reference, const Image& b, const ToleranceSet& tolerances,
                   const DiagnoseOptions& options = {});

// The render of a hypothesis of diagnose() on the same scene and reference (for reports:
// the reference with the named mistake beside B). Throws InputError for the tone curve.
Image render_hypothesis(const Scene& scene, const Image& reference, const Hypothesis& hypothesis);

// The scene B drew: `written` with the meshes B's file recorded (Image::tessellation,
// written by adsx run for a backend that draws a mesh), or `written` itself; `what`
// names B in messages.
Scene scene_b_drew(const Scene& written, const Image& b, const std::string& what);

// The diagnostic scenes (golden/scenes/diagnostic-*.json) of `folder`, by file name
// without .json, in name order; none when the folder has none.
std::vector<std::pair<std::string, Scene>> load_diagnostic_scenes(const std::string& folder);

// The JSON object of a diagnosis (docs/comparing.md has its keys).
std::string diagnosis_to_json(const Diagnosis& diagnosis);

}  // namespace adsx
