#pragma once
// The one interface every backend implements (docs/architecture.md):
// the reference renderer, POV-Ray, Blender, OpenGL. Backends are created by name through
// the registry (src/backends/registry.h); nothing outside a backend's own folder names it.
// Conventions:
// - A Backend is immutable once created: every method is const and may be called from
//   any thread. Its settings (executable, timeout, mode, threads) are fixed at creation.
// - expressibility() says, per component (ambient, diffuse, specular, combined,
//   coverage), whether the backend can render that term of the scene: exact, approximate
//   (with the reason) or not expressible (with the reason). It runs nothing.
// - render() takes a batch of scenes and returns one BackendRun per scene, in order. It
//   never throws for a failing renderer: every run ends as a RunOutcome with a one-line
//   message. It throws InputError only when the work directory cannot be made.
// - The image of an ok run is canonical (image/image.h): A always, plus the channels of
//   every term that is not `not expressible`. Absent terms have no channels, so nothing
//   downstream can mistake a term a backend could not render for a zero image.
// - A backend that renders the tessellated scene (renders_tessellated) is compared with
//   the reference's render of reference_scene(scene): the very triangles it drew.

#include "core/error.h"
#include "exporters/common/expressibility.h"
#include "exporters/common/process.h"
#include "image/components.h"
#include "image/image.h"
#include "scene/scene.h"

#include <array>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace adsx {

// Per component, what a backend can render of one scene.
struct TermSupport {
  std::array<Expressibility, 5> terms;  // indexed by Component

  Expressibility& operator[](Component c) { return terms[static_cast<int>(c)]; }
  const Expressibility& operator[](Component c) const { return terms[static_cast<int>(c)]; }
  // Every component the same.
  static TermSupport all(const Expressibility& x);
  bool renders(Component c) const { return (*this)[c].fidelity != Fidelity::not_expressible; }
  // Some term other than coverage can be rendered (coverage alone is no render).
  bool any() const;
  // The components that cannot be rendered, in all_components() order.
  std::vector<Component> absent() const;
  // The first component that is not exact, as "<component>: <reason>" (just the reason
  // when every problem has the same one); exact when there is none.
  Expressibility first_problem() const;
};

// How a backend is set up; every field has the backend's own default when left empty.
struct BackendSettings {
  std::string executable;       // "": the backend's program, looked up on PATH
  std::string path_list;        // PATH to search; "": this process's PATH
  double timeout_seconds = 0.0;  // 0: the backend's default (each says what it limits)
  std::string mode;             // "": the default mode; each backend lists its modes
  int threads = 0;              // threads the renderer may use; 0: its default
  int processes = 0;            // processes one scene's render may run side by side; 0: its default
  // Negative controls only (tests): the name of a deliberate mistake the backend makes,
  // so a test can show that the comparison sees it. Each backend lists its faults.
  std::string fault;
  // From a backend file (registry.h): the backend's name instead of its registry name,
  // and the opengl backend's user shaders (absolute paths; "" for adsx's own).
  std::string name;
  std::string vertex_shader, fragment_shader;
  std::string shader_uniforms;  // the webgl backend's: "desktop" ("" too) or "webgl-textbook"
  std::string page;             // the webgl backend's: a user's own page (absolute), instead of shaders
  // --sandbox: a backend file's renderer runs under bubblewrap (exporters/command/sandbox.h),
  // never seeing these folders (the suite's goldens, adsx's output folder). adsx's own
  // backends (POV-Ray, Blender, OpenGL) are trusted and not sandboxed (docs/security.md).
  bool sandbox = false;
  std::vector<std::string> sandbox_hidden;
  // adsx grade: a backend file whose renderer writes only the combined image is run once
  // more per term ("isolate_terms": true), so that every term can be graded.
  bool isolate_terms = false;
};

// One scene's render by a backend.
struct BackendRun {
  RunOutcome outcome = RunOutcome::ok;
  std::string message;           // one line: what happened (for ok: a short summary)
  TermSupport terms;             // what was expressible, per component
  Image image;                   // the canonical image when ok (see the top of this file)
  std::string renderer_version;  // as version() reports it, "" when unknown
  double seconds = 0.0;          // wall clock of this scene (a batch's share for batches)
  std::vector<std::string> command_lines;  // as run, for the log and for provenance
  std::vector<std::string> log_paths;
  // What the renderer reports of its own time, for the accuracy study: {term, seconds}
  // with term a component name when the phase renders that term alone (POV-Ray's trace
  // time of each term render), else a free name.
  std::vector<std::pair<std::string, double>> phases;
};

// One setting of a backend's own accuracy knob (anti-aliasing, root finder), for the
// accuracy study (docs/accuracy.md).
struct AccuracyVariant {
  std::string setting;        // e.g. "AA1 n=2 (5 samples)"
  Scene scene;                // the study's base scene as this setting renders it
  std::string mode;           // the backend mode it needs ("" = the default mode)
  int samples_per_pixel = 1;  // camera samples per pixel
  bool is_default = false;    // what the backend does unless told otherwise
};

// How a backend wants a batch: one scene per render() call (the caller may run several
// at once), or the whole batch in one call (one process for all scenes).
enum class Batching { per_scene, whole_batch };

class Backend {
 public:
  explicit Backend(BackendSettings settings) : settings_(std::move(settings)) {}
  virtual ~Backend() = default;
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  // The registry name, e.g. "povray".
  virtual std::string name() const = 0;
  // name, or name:mode for a mode other than the default: what suite.json, golden file
  // names and --backend use.
  std::string spec() const;
  // How reports name this backend's image, e.g. "povray", "reference (1 thread)".
  virtual std::string label() const { return spec(); }
  // The program, e.g. "POV-Ray", "adsx reference": provenance's "renderer".
  virtual std::string renderer_name() const = 0;

  virtual TermSupport expressibility(const Scene& scene) const = 0;

  // True when the backend draws the tessellated scene; then reference_scene gives it.
  // reference_scene may only give analytic tori a tessellation (tessellated_scene):
  // the suite renders one reference per distinct tessellation_key (scene/scene.h).
  virtual bool renders_tessellated() const { return false; }
  virtual Scene reference_scene(const Scene& scene) const { return scene; }
  // What a golden of this backend is compared with, in words (provenance).
  virtual std::string compared_with() const;

  // The exact version of the renderer, e.g. "POV-Ray 3.7.0.10"; "" when it is missing.
  // May run the program (a second or so): call it once per run.
  virtual std::string version() const = 0;
  // More about the machine the bits came from (CPU features for a JIT rasteriser):
  // recorded in provenance, never part of staleness. "" by default.
  virtual std::string machine_details() const { return ""; }
  // False when the same renderer version gives other bits on another CPU: its goldens
  // are then re-checked under the suite's tolerance, never by their bits.
  virtual bool reproducible_across_machines() const { return true; }

  // Writes into `dir` (which exists) what a person needs to render the scene by hand;
  // returns the files written. Throws InputError when no term is expressible.
  virtual std::vector<std::string> export_scene(const Scene& scene, const std::string& dir) const = 0;

  // The settings of the backend's accuracy knob on `base`; by default one: the scene at
  // one sample per pixel. Empty for the reference, whose knobs the study sweeps itself.
  virtual std::vector<AccuracyVariant> accuracy_variants(const Scene& base) const;

  virtual Batching batching() const { return Batching::per_scene; }
  // Renders the batch; `work_dir` holds everything the runs write (created if missing),
  // one subdirectory per scene index at most.
  virtual std::vector<BackendRun> render(const std::vector<Scene>& scenes,
                                         const std::string& work_dir) const = 0;

  const BackendSettings& settings() const { return settings_; }

 protected:
  // The executable setting, or `default_name` when it is empty.
  std::string executable_or(const std::string& default_name) const {
    return settings_.executable.empty() ? default_name : settings_.executable;
  }
  // For constructors of backends that run no user shaders: InputError when given some.
  static void refuse_shaders(const BackendSettings& settings, const std::string& name) {
    if (!settings.vertex_shader.empty() || !settings.fragment_shader.empty())
      throw InputError(name + ": runs no user shaders (only the opengl and webgl backends do)");
  }
  // For render(): runs that stop before the renderer, one per scene, when no term of
  // the scene is expressible; returns false then.
  static bool refuse_if_inexpressible(const TermSupport& terms, BackendRun& run);

 private:
  BackendSettings settings_;
};

// Marks the lit terms of the scene (diffuse, specular and so combined, as far as the
// effect set has them) not expressible with `reason`; ambient and coverage stay. For a
// backend that can draw the geometry but not light it the scene's way (Gouraud).
void lit_terms_not_expressible(TermSupport& terms, const Scene& scene, const std::string& reason);

// The light types a backend draws: a light of any other type makes the terms it lights
// (diffuse, specular; its ambient colour is type-free) not expressible, naming the type.
// A light type adsx learns is thus left out of a backend until that backend is taught it,
// never drawn as another type (docs/architecture.md, "Adding a light type").
void undrawn_light_types_not_expressible(TermSupport& terms, const Scene& scene,
                                         std::initializer_list<LightType> drawn, const std::string& backend);

// The scene's conventions (scene/conventions.h) a backend cannot draw: each adopted one
// that `drawn` lacks and that changes this scene makes the terms it changes not
// expressible (the specular term and combined, or every lit term for one-sided), naming
// the convention and `backend`. The Blinn–Phong exponent ×3 changes only Blinn–Phong
// scenes; a backend that writes model_shininess draws it.
void undrawn_conventions_not_expressible(TermSupport& terms, const Scene& scene, const Conventions& drawn,
                                         const std::string& backend);

// The tessellation a mesh-only backend (Blender, OpenGL) gives an analytic torus: 96×48
// keeps the faceting error of the silhouette below a pixel at 512² and builds in ~0.1 s
// (9216 triangles).
inline constexpr Tessellation default_mesh_tessellation{96, 48};

// The scene with every analytic torus replaced by the mesh torus of `for_analytic`;
// objects that have a tessellation keep it. What a mesh-only backend draws.
Scene tessellated_scene(const Scene& scene, const Tessellation& for_analytic);
// A mesh-only backend's compared_with: "reference render of the tessellated scene
// (objects without a tessellation get 96x48)", then ", under the tolerance: <why>" when
// `why` is given.
std::string tessellated_comparison(const Tessellation& for_analytic, const std::string& why = "");

// Removes the channels of every component `terms` cannot render (A is kept): what
// render() does to an image made with all channels.
void keep_rendered_terms(Image& image, const TermSupport& terms);

// The metadata of a run, as JSON (`adsx run` writes it next to the EXR): backend spec,
// renderer and version, outcome, message, per component the fidelity and reason, the
// scene's effect set and the tessellation of every object of the compared scene.
std::string backend_run_json(const Backend& backend, const Scene& scene, const BackendRun& run);

// The name of the file (golden images, unit folders) of a backend spec: ':' → '-'.
std::string backend_file_stem(const std::string& spec);

// "name:mode" → {"name", "mode"}; "name" → {"name", ""}.
std::pair<std::string, std::string> split_backend_spec(const std::string& spec);

}  // namespace adsx
