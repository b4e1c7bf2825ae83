// The reference-renderer knobs of the accuracy study: each point is rendered `repeats`
// times with the same options, timed as a whole, and compared once with the ground truth.

#include "accuracy/accuracy.h"
#include "accuracy/accuracy_internal.h"
#include "compare/compare.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace adsx {

const std::vector<std::string>& accuracy_knob_names() {
  static const std::vector<std::string> names = {"samples",        "tessellation", "solver",
                                                 "solver-isolated", "precision",    "specular-model",
                                                 "gouraud"};
  return names;
}

TimingStats timing_stats(std::vector<double> seconds) {
  TimingStats t;
  t.runs = static_cast<int>(seconds.size());
  if (seconds.empty()) return t;
  std::sort(seconds.begin(), seconds.end());
  const std::size_t n = seconds.size();
  t.median_s = n % 2 == 1 ? seconds[n / 2] : 0.5 * (seconds[n / 2 - 1] + seconds[n / 2]);
  t.min_s = seconds.front();
  t.max_s = seconds.back();
  return t;
}

const ErrorRow* AccuracyPoint::find(const std::string& component,
                                    const std::string& pixel_class) const {
  for (const ErrorRow& row : errors)
    if (row.component == component && row.pixel_class == pixel_class) return &row;
  return nullptr;
}

Scene accuracy_base_scene(const Scene& scene, const AccuracyOptions& options) {
  Scene base = scene;
  if (options.width > 0) base.image.width = options.width;
  if (options.height > 0) base.image.height = options.height;
  base.image.sample_pattern = SamplePattern::grid;
  return base;
}

namespace bench_detail {

std::vector<ErrorRow> error_rows(const Image& truth, const Image& image,
                                 const std::vector<Component>& components) {
  CompareOptions options;
  options.components = components;
  options.name_a = "ground truth";
  options.name_b = "render";
  const ComparisonResult result = compare_images(truth, image, tolerance_preset("exact"), options);
  std::vector<ErrorRow> rows;
  for (const ComponentResult& c : result.components) {
    for (const char* cls : {"all", "interior", "edge"}) {
      const ClassMetrics* m = c.find(cls);
      ErrorRow row;
      row.component = component_name(c.component);
      row.pixel_class = cls;
      if (m != nullptr) {
        row.pixels = m->pixels;
        row.rms = m->rms;
        row.max = std::max(m->max.error, 0.0);  // -1 marks an empty class
      }
      rows.push_back(row);
    }
  }
  return rows;
}

bool is_perfect_square(int n) {
  const int root = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  return n >= 1 && root * root == n;
}

}  // namespace bench_detail

namespace {

using bench_detail::error_rows;

struct Measured {
  Image image;
  TimingStats time;
};

Measured measure(const Scene& scene, const RenderOptions& options, int repeats) {
  Measured m;
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const auto start = Clock::now();
    m.image = render(scene, options);
    seconds.push_back(seconds_since(start));
  }
  m.time = timing_stats(std::move(seconds));
  return m;
}

// Everything one knob needs: the scene it starts from, the options, the ground truth.
struct Sweep {
  const Scene& base;
  const AccuracyOptions& options;
  const Image& truth;
  AccuracyReport& report;

  RenderOptions render_options(int spp) const {
    RenderOptions o;
    o.threads = options.threads;
    o.samples_per_pixel = spp;
    return o;
  }
  // Renders, compares with the ground truth, appends the point; returns the image.
  Image add(const std::string& knob, const std::string& setting, const Scene& scene,
            const RenderOptions& o, bool is_default) const {
    Measured m = measure(scene, o, options.repeats);
    AccuracyPoint p;
    p.knob = knob;
    p.setting = setting;
    p.samples_per_pixel = o.samples_per_pixel;
    p.time = m.time;
    p.render_s = m.time.median_s;  // render() in this process: no start-up to pay
    p.errors = error_rows(truth, m.image, all_components());
    p.default_setting = is_default;
    report.points.push_back(std::move(p));
    return std::move(m.image);
  }
};

Scene with_tessellation(const Scene& scene, int rings, int sides) {
  Scene s = scene;
  for (TorusObject& o : s.objects) o.tessellation = Tessellation{rings, sides};
  return s;
}

std::string tessellation_name(int rings, int sides) {
  return std::to_string(rings) + "x" + std::to_string(sides);
}

void sweep_samples(const Sweep& s) {
  for (int spp : {1, 4, 9, 16, 64})
    s.add("samples", std::to_string(spp) + " spp", s.base, s.render_options(spp),
          spp == s.base.image.samples_per_pixel);
}

void sweep_tessellation(const Sweep& s) {
  const int spp = s.options.knob_spp;
  s.add("tessellation", "analytic", s.base, s.render_options(spp), true);
  for (int rings = 8; rings <= 512; rings *= 2)
    s.add("tessellation", tessellation_name(rings, rings / 2),
          with_tessellation(s.base, rings, rings / 2), s.render_options(spp), false);
}

const char* solver_name(TorusSolver solver) {
  switch (solver) {
    case TorusSolver::closed_form: return "closed_form";
    case TorusSolver::closed_form_newton: return "closed_form_newton";
    case TorusSolver::robust: return "robust";
  }
  return "?";
}

// Against the ground truth, and (isolated) against robust at the same sampling, so that
// a lost root shows up as a coverage difference instead of drowning in sampling error.
void sweep_solver(const Sweep& s, bool against_truth, bool isolated) {
  const TorusSolver solvers[] = {TorusSolver::robust, TorusSolver::closed_form,
                                 TorusSolver::closed_form_newton};
  Image robust;
  for (TorusSolver solver : solvers) {
    RenderOptions o = s.render_options(s.options.knob_spp);
    o.solver = solver;
    const bool is_default = solver == TorusSolver::robust;
    const std::size_t index = s.report.points.size();
    Image image = s.add("solver", solver_name(solver), s.base, o, is_default);
    AccuracyPoint point = s.report.points[index];
    if (!against_truth) s.report.points.pop_back();
    if (solver == TorusSolver::robust) robust = image;
    if (!isolated) continue;
    point.knob = "solver-isolated";
    point.reference = "robust@" + std::to_string(s.options.knob_spp) + "spp";
    point.errors = error_rows(robust, image, all_components());
    s.report.points.push_back(std::move(point));
  }
}

// The intersection in double (the reference) and in float (render.h, Precision), at the
// knob sampling; a note counts the pixels whose coverage the two disagree on, the rays
// float loses or invents.
void sweep_precision(const Sweep& s) {
  RenderOptions o = s.render_options(s.options.knob_spp);
  const Image d = s.add("precision", "double", s.base, o, true);
  o.precision = Precision::float32;
  const Image f = s.add("precision", "float", s.base, o, false);
  const int a = d.channel_index("A");
  long lost = 0, invented = 0, partial = 0;
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x) {
      const float ad = d.at(x, y, a), af = f.at(x, y, a);
      if (ad == af) continue;
      if (af == 0.0f) ++lost;
      else if (ad == 0.0f) ++invented;
      else ++partial;
    }
  s.report.notes.push_back("precision: float's coverage differs from double's on " +
                           std::to_string(lost + invented + partial) + " pixels (" + std::to_string(lost) +
                           " covered only in double, " + std::to_string(invented) + " only in float, " +
                           std::to_string(partial) + " partly) at " + std::to_string(s.options.knob_spp) +
                           " spp; float solves the tori without certificates (geometry/torus_float.h), on the "
                           "scalar path (no packets, no coherent path), so its time is not a float SIMD path's");
}

// Blinn–Phong with exponent 4n matches Phong with exponent n near the highlight centre:
// in the plane of incidence the half-vector angle is half the reflection angle, and
// cos^(4n)(θ/2) ≈ exp(−nθ²/2) ≈ cos^n(θ).
void sweep_specular_model(const Sweep& s) {
  if (!s.base.effects.specular) {
    s.report.notes.push_back("specular-model: the scene has no specular term; not measured");
    return;
  }
  const bool phong = s.base.specular_model == SpecularModel::phong;
  const SpecularModel other = phong ? SpecularModel::blinn_phong : SpecularModel::phong;
  const double matched_factor = phong ? 4.0 : 0.25;
  const RenderOptions o = s.render_options(s.options.knob_spp);
  const std::string own = phong ? "phong n" : "blinn n";
  s.add("specular-model", own, s.base, o, true);
  Scene matched = s.base, unmatched = s.base;
  matched.specular_model = other;
  unmatched.specular_model = other;
  for (Material& m : matched.materials) m.shininess *= matched_factor;
  s.add("specular-model", phong ? "blinn 4n (matched)" : "phong n/4 (matched)", matched, o,
        false);
  s.add("specular-model", phong ? "blinn n (unmatched)" : "phong n (unmatched)", unmatched, o,
        false);
  s.report.notes.push_back(
      "specular-model: matching rule Blinn exponent = 4 x Phong exponent (in the plane of "
      "incidence the half-vector angle is half the reflection angle, so cos^(4n)(t/2) ~ "
      "exp(-n t^2/2) ~ cos^n(t)); the ground truth uses the scene's own model");
}

void sweep_gouraud(const Sweep& s) {
  const RenderOptions o = s.render_options(s.options.knob_spp);
  for (int rings : {16, 32, 64}) {
    Scene mesh = with_tessellation(s.base, rings, rings / 2);
    const std::string name = tessellation_name(rings, rings / 2);
    mesh.interpolation = Interpolation::per_pixel;
    s.add("gouraud", name + " per-pixel", mesh, o, true);
    mesh.interpolation = Interpolation::gouraud;
    s.add("gouraud", name + " gouraud", mesh, o, false);
  }
}

// Every renderer on one chart (knob "renderers"): each one's default and its
// anti-aliasing settings, all against the analytic ground truth, timed per image as a
// user waits for one (a process per image for the peers): the reference's samples,
// POV-Ray's anti-aliasing (its own root finder), Blender's one run per scene, the GL
// child's sample passes on its default mesh.
void add_renderers_chart(AccuracyReport& report) {
  const auto wanted = [](const AccuracyPoint& p) -> std::string {
    if (p.knob == "samples") return "reference";
    if (p.knob == "povray" && p.setting.find("sturm") == std::string::npos) return "povray";
    if (p.knob == "blender-vs-analytic" && p.setting == "per process") return "blender";
    if (p.knob == "opengl-vs-analytic" &&
        (p.setting == "per process" || p.setting.find(" passes") != std::string::npos))
      return "opengl";
    return "";
  };
  std::vector<AccuracyPoint> chart;
  bool peers = false;  // the chart needs a renderer besides the reference
  std::vector<std::string> partial;  // renderers that leave a term out: no combined error
  for (const AccuracyPoint& p : report.points) {
    const std::string renderer = wanted(p);
    if (renderer.empty()) continue;
    if (p.find("combined", "all") == nullptr) {
      if (std::find(partial.begin(), partial.end(), renderer) == partial.end()) partial.push_back(renderer);
      continue;
    }
    peers = peers || renderer != "reference";
    AccuracyPoint c = p;
    c.knob = "renderers";
    c.setting = renderer + " " + (p.setting == "per process" ? "default" : p.setting);
    c.table_only = false;
    chart.push_back(std::move(c));
  }
  for (const std::string& renderer : partial)
    report.notes.push_back("renderers: " + renderer + " renders only some terms of this scene (no combined "
                           "error), so it is not on the chart");
  if (peers) report.points.insert(report.points.end(), chart.begin(), chart.end());
}

void check_options(const AccuracyOptions& o) {
  if (o.repeats < 1 || o.peer_repeats < 1)
    throw InputError("bench accuracy: --repeats must be >= 1, got " + std::to_string(o.repeats));
  if (!bench_detail::is_perfect_square(o.ground_truth_spp) ||
      !bench_detail::is_perfect_square(o.knob_spp))
    throw InputError("bench accuracy: sample counts must be perfect squares (1, 4, 9, ...)");
  if (o.width < 0 || o.height < 0)
    throw InputError("bench accuracy: image size must be >= 0 (0 keeps the scene's)");
  for (const std::string& knob : o.knobs)
    if (std::find(accuracy_knob_names().begin(), accuracy_knob_names().end(), knob) ==
        accuracy_knob_names().end())
    {
      std::string names;
      for (const std::string& n : accuracy_knob_names()) names += (names.empty() ? "" : ", ") + n;
      throw InputError("bench accuracy: unknown knob '" + knob + "' (" + names + ")");
    }
}

}  // namespace

AccuracyReport run_accuracy_study(const Scene& scene, const AccuracyOptions& options) {
  check_options(options);
  const Scene base = accuracy_base_scene(scene, options);
  AccuracyReport report;
  report.scene_name = scene.name;
  report.width = base.image.width;
  report.height = base.image.height;
  report.threads = options.threads;
  report.repeats = options.repeats;
  report.ground_truth_spp = options.ground_truth_spp;
  report.knob_spp = options.knob_spp;

  RenderOptions truth_options;
  truth_options.threads = options.threads;
  truth_options.samples_per_pixel = options.ground_truth_spp;
  const Measured truth = measure(base, truth_options, 1);
  report.ground_truth_time = truth.time;

  const auto wanted = [&](const std::string& knob) {
    return options.knobs.empty() ||
           std::find(options.knobs.begin(), options.knobs.end(), knob) != options.knobs.end();
  };
  const Sweep sweep{base, options, truth.image, report};
  const bool analytic = std::any_of(base.objects.begin(), base.objects.end(),
                                    [](const TorusObject& o) { return !o.tessellation; });
  const auto applies = [&](const std::string& knob) {
    if (!wanted(knob)) return false;
    if (analytic) return true;
    report.notes.push_back(knob + ": every object is a mesh, and the knob varies how analytic tori are "
                                  "solved; not measured");
    return false;
  };
  if (wanted("samples")) sweep_samples(sweep);
  if (wanted("tessellation")) sweep_tessellation(sweep);
  const bool solver = applies("solver"), isolated = applies("solver-isolated");
  if (solver || isolated) sweep_solver(sweep, solver, isolated);
  if (applies("precision")) sweep_precision(sweep);
  if (wanted("specular-model")) sweep_specular_model(sweep);
  if (wanted("gouraud")) sweep_gouraud(sweep);
  bench_detail::run_peers(base, truth.image, options, report);
  add_renderers_chart(report);
  return report;
}

}  // namespace adsx
