// The diagnosis: hypotheses, their renders, the ranking (diagnose.h).

#include "diagnosis/diagnose.h"

#include "core/error.h"
#include "core/stopwatch.h"
#include "core/text.h"
#include "diagnosis/variant.h"
#include "scene/load.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace adsx {

namespace {

const char* term_prefix[3] = {"ambient.", "diffuse.", "specular."};
const char* rgb[3] = {"R", "G", "B"};

std::string sci(double v) { return format_double("%.1e", v); }
std::string fixed2(double v) { return format_double("%.2f", v); }

// Each hypothesis's residual per component (by Component; -1 where not measured).
using Parts = std::map<std::string, std::array<double, 5>>;

// What the residual of a hypothesis is measured on: B's channels of the judged
// components, over the interior pixels, as linear light.
class Measure {
 public:
  Measure(const Image& reference, const Image& b, const std::vector<Component>& components) : b_(b) {
    const std::vector<std::uint8_t> classes = classify_pixels(reference, b, {});
    for (std::size_t i = 0; i < classes.size(); ++i)
      if (classes[i] == 1) interior_.push_back(i);
    for (Component c : components) {
      if (c == Component::coverage) continue;
      for (const std::string& name : component_channels(c))
        if (b.has_channel(name)) {
          channels_.push_back(name);
          component_of_.push_back(static_cast<int>(c));
        }
    }
    for (const std::string& name : channels_) {
      std::vector<double> values;
      values.reserve(interior_.size());
      const int k = b.channel_index(name);
      for (std::size_t i : interior_) values.push_back(linear(b.pixels[i * b.channels.size() + k]));
      b_values_.push_back(std::move(values));
    }
  }

  // RMS of B minus the hypothesis's render: over every measured channel, and per
  // component (by Component; -1 where not measured).
  double residual(const Image& h, std::array<double, 5>* by_component = nullptr) const {
    double sum = 0.0;
    long n = 0;
    std::array<double, 5> part_sum{}, part_n{};
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      const int k = h.channel_index(channels_[c]);
      if (k < 0) continue;
      double channel_sum = 0.0;
      for (std::size_t j = 0; j < interior_.size(); ++j) {
        const double d = b_values_[c][j] - clamped(h.pixels[interior_[j] * h.channels.size() + k]);
        channel_sum += d * d;
      }
      sum += channel_sum;
      n += static_cast<long>(interior_.size());
      part_sum[component_of_[c]] += channel_sum;
      part_n[component_of_[c]] += static_cast<double>(interior_.size());
    }
    if (by_component)
      for (int c = 0; c < 5; ++c) (*by_component)[c] = part_n[c] > 0 ? std::sqrt(part_sum[c] / part_n[c]) : -1.0;
    return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  }

  bool has_terms() const {
    for (const std::string& name : channels_)
      if (name.find('.') != std::string::npos) return true;
    return false;
  }
  const std::vector<std::size_t>& interior() const { return interior_; }
  double linear(double v) const { return b_.quantisation == "srgb8" ? srgb_decode(v) : v; }
  // What B's file could hold of a value: 8-bit images clamp to [0, 1].
  double clamped(double v) const { return b_.quantisation.empty() ? v : std::clamp(v, 0.0, 1.0); }

 private:
  const Image& b_;
  std::vector<std::size_t> interior_;
  std::vector<std::string> channels_;
  std::vector<int> component_of_;  // each channel's Component
  std::vector<std::vector<double>> b_values_;
};

// Whether B passes against the hypothesis's render under the unit's tolerances, and if
// not, why (the first failing component's reason).
bool passes(const Image& h, const Image& b, const ToleranceSet& tolerances, const std::vector<Component>& components,
            std::string* failing) {
  CompareOptions options;
  options.components = components;
  const ComparisonResult r = compare_images(h, b, tolerances, options);
  for (const ComponentResult& c : r.components)
    if (c.verdict == Verdict::fail) {
      if (failing) *failing = std::string(component_name(c.component)) + ": " + c.reason;
      return false;
    }
  return true;
}

// The correct model with each term scaled: on B's own term channels when it has them,
// else its combined image fitted to the reference's terms (compare/attribution.h).
bool fit_gains(const Image& reference, const Image& b, const Measure& m, double gain[3]) {
  bool any = false;
  for (int t = 0; t < 3; ++t) {
    gain[t] = 1.0;
    double ab = 0.0, aa = 0.0;
    for (int c = 0; c < 3; ++c) {
      const std::string name = std::string(term_prefix[t]) + rgb[c];
      const int kb = b.channel_index(name), ka = reference.channel_index(name);
      if (kb < 0 || ka < 0) continue;
      for (std::size_t i : m.interior()) {
        const double a = reference.pixels[i * reference.channels.size() + ka];
        ab += a * m.linear(b.pixels[i * b.channels.size() + kb]);
        aa += a * a;
      }
    }
    if (aa > 0.0) {
      gain[t] = ab / aa;
      any = true;
    }
  }
  if (any) return true;
  std::vector<std::uint8_t> interior(static_cast<std::size_t>(b.width) * b.height, 0);
  for (std::size_t i : m.interior()) interior[i] = 1;
  const Attribution at = attribute(reference, b, interior);
  if (!at.present) return false;
  for (int t = 0; t < 3; ++t) gain[t] = at.determined[t] ? at.gain[t] : 1.0;
  return true;
}

Image gained(const Image& reference, const double gain[3]) {
  Image h = reference;
  int term[3][3], combined[3];  // channel indices, looked up once
  for (int c = 0; c < 3; ++c) {
    combined[c] = h.channel_index(rgb[c]);
    for (int t = 0; t < 3; ++t) term[c][t] = h.channel_index(std::string(term_prefix[t]) + rgb[c]);
  }
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x)
      for (int c = 0; c < 3; ++c) {
        double sum = 0.0;
        for (int t = 0; t < 3; ++t) {
          const int k = term[c][t];
          if (k < 0) continue;
          h.at(x, y, k) = static_cast<float>(gain[t] * reference.at(x, y, k));
          sum += h.at(x, y, k);
        }
        h.at(x, y, combined[c]) = static_cast<float>(sum);
      }
  return h;
}

std::string gains_title(const double gain[3]) {
  const char* names[3] = {"ambient", "diffuse", "specular"};
  std::string out;
  for (int t = 0; t < 3; ++t)
    if (std::fabs(gain[t] - 1.0) >= 0.005)
      out += std::string(out.empty() ? "" : ", ") + names[t] + " term ×" + fixed2(gain[t]);
  return out;
}

// B ≈ k·A^γ on every colour channel, fitted in log space on the interior values that are
// above 1e-4 in both (and below 1 in an 8-bit B).
bool fit_tone_curve(const Image& reference, const Image& b, const Measure& m, double& k, double& gamma) {
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  long n = 0;
  for (int c = 0; c < 3; ++c) {
    const int ka = reference.channel_index(rgb[c]), kb = b.channel_index(rgb[c]);
    if (ka < 0 || kb < 0) return false;
    for (std::size_t i : m.interior()) {
      const double a = reference.pixels[i * reference.channels.size() + ka];
      const double v = m.linear(b.pixels[i * b.channels.size() + kb]);
      if (!(a > 1e-4 && v > 1e-4) || (!b.quantisation.empty() && v >= 0.999)) continue;
      const double x = std::log(a), y = std::log(v);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
      ++n;
    }
  }
  const double det = static_cast<double>(n) * sxx - sx * sx;
  if (n < 16 || !(std::fabs(det) > 0.0)) return false;
  gamma = (static_cast<double>(n) * sxy - sx * sy) / det;
  k = std::exp((sy - gamma * sx) / static_cast<double>(n));
  return std::isfinite(gamma) && std::isfinite(k);
}

Image toned(const Image& reference, double k, double gamma) {
  Image h = reference;
  const int a = h.channel_index("A");
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x)
      for (int c = 0; c < h.channel_count(); ++c)
        if (c != a) {
          const float v = h.at(x, y, c);
          h.at(x, y, c) = static_cast<float>(v > 0.0f ? k * std::pow(static_cast<double>(v), gamma) : 0.0);
        }
  return h;
}

// The light that best explains B, for a scene with one directional or positional light
// and no shadows: its direction (a directional light), or its position on the sphere
// about the first object's centre at the light's own distance (a positional one),
// searched over a Fibonacci sphere of 240 directions and refined by a compass search of
// shrinking steps (8° to 0.03°), re-shading at most 1500 interior pixels per try; the plan of the
// best. False when the scene has no such light, or the best is within 2° of the scene's.
bool fit_light(const Scene& scene, const Image& b, const Measure& m, VariantRenderer& renderer, MistakePlan& best,
               std::string& title) {
  if (scene.lights.size() != 1 || scene.effects.shadows || !(scene.effects.diffuse || scene.effects.specular))
    return false;
  const Light light = scene.lights.front();
  if (light.type == LightType::spot || scene.objects.empty()) return false;
  const bool directional = light.type == LightType::directional;
  const Vec3 centre = scene.objects.front().world_from_object.apply_point(Vec3(0.0));
  const Vec3 asked = directional ? -glm::normalize(light.direction) : glm::normalize(light.position - centre);
  const double distance = glm::length(light.position - centre);
  if (!directional && !(distance > 0.0)) return false;
  std::vector<std::size_t> pixels;
  const std::size_t step = std::max<std::size_t>(1, m.interior().size() / 1500);
  for (std::size_t i = 0; i < m.interior().size(); i += step) pixels.push_back(m.interior()[i]);
  if (pixels.size() < 16) return false;
  int kb[3];
  for (int c = 0; c < 3; ++c) kb[c] = b.channel_index(rgb[c]);
  MistakePlan plan = plan_mistakes(scene, {});
  plan.reshade = true;
  const auto place = [&](MistakePlan& p, const Vec3& to_light) {
    if (directional) p.scene.lights.front().direction = -to_light;
    else p.scene.lights.front().position = centre + distance * to_light;
  };
  const auto cost = [&](const Vec3& to_light) {
    place(plan, to_light);
    const std::vector<AdsTerms> terms = renderer.shade_pixels(plan, pixels);
    double sum = 0.0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const Rgb combined = terms[i].ambient + terms[i].diffuse + terms[i].specular;
      for (int c = 0; c < 3; ++c) {
        const double d = m.linear(b.pixels[pixels[i] * b.channels.size() + kb[c]]) - m.clamped(combined[c]);
        sum += d * d;
      }
    }
    return sum;
  };
  Vec3 found = asked;
  double least = cost(asked);
  const int count = 240;
  for (int i = 0; i < count; ++i) {  // the Fibonacci sphere
    const double z = 1.0 - (2.0 * i + 1.0) / count, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = i * 2.399963229728653;  // the golden angle
    const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
    const double c = cost(d);
    if (c < least) least = c, found = d;
  }
  for (double step_deg : {8.0, 3.0, 1.0, 0.3, 0.1, 0.03}) {  // a compass search about the best
    for (int round = 0; round < 3; ++round) {
      const Vec3 u = glm::normalize(glm::cross(found, std::fabs(found.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)));
      const Vec3 v = glm::cross(found, u);
      Vec3 next = found;
      for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4.0, t = step_deg * M_PI / 180.0;
        const Vec3 d = glm::normalize(found + std::tan(t) * (std::cos(a) * u + std::sin(a) * v));
        const double c = cost(d);
        if (c < least) least = c, next = d;
      }
      found = next;
    }
  }
  const double degrees = std::acos(std::clamp(glm::dot(found, asked), -1.0, 1.0)) * 180.0 / M_PI;
  if (degrees < 2.0) return false;
  best = plan;
  place(best, found);
  const Vec3 at = directional ? found : centre + distance * found;
  char text[160];
  std::snprintf(text, sizeof text, "the light %s (%.2f, %.2f, %.2f), %.0f° from the scene's",
                directional ? "from" : "at", at.x, at.y, at.z, degrees);
  title = text;
  return true;
}

// A tenth of B's per-value tolerance on its combined image, as linear light: the
// absolute fail bound, or for an 8-bit B its code values (one code is 1/255 of the
// encoded range; decoded, a code near mid-grey is ~1/255 of linear light too).
double noise_floor(const ToleranceSet& tolerances, const Image& b) {
  const Tolerance& t = tolerances[Component::combined];
  return 0.1 * (b.quantisation.empty() ? t.fail : t.code_values / 255.0);
}

std::string quoted_titles(const std::vector<std::string>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const Mistake* m = find_mistake(ids[i]);
    out += std::string(i == 0 ? "" : " and ") + "\"" + (m ? m->title : ids[i]) + "\"";
  }
  return out;
}

std::string named_text(const Hypothesis& h) {
  if (h.mistakes.empty()) return "\"" + h.title + "\"";
  return (h.mistakes.size() > 1 ? "two mistakes, " : "") + quoted_titles(h.mistakes);
}

// What the line adds when mistakes it names are conventions a scene may adopt
// (scene/conventions.h): that they are, the profiles that hold them, and the key:
//   ; "specular not gated on N·L > 0" is a convention of the "textbook" profile: a scene
//   adopts it with "conventions": "textbook", or alone with ["specular-not-gated"]
// "" when none is.
std::string convention_note(const std::vector<std::string>& named) {
  std::vector<std::string> ids;
  for (const std::string& id : named)
    if (find_convention(id) && std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  if (ids.empty()) return "";
  std::vector<std::string> holding;  // the profiles that hold every one of them
  for (const ConventionProfile& p : convention_profiles())
    if (std::all_of(ids.begin(), ids.end(), [&](const std::string& id) {
          return std::find_if(p.ids.begin(), p.ids.end(), [&](const char* x) { return id == x; }) != p.ids.end();
        }))
      holding.emplace_back(p.name);
  const bool one = ids.size() == 1;
  std::string list;
  for (const std::string& id : ids) list += std::string(list.empty() ? "" : ", ") + "\"" + id + "\"";
  list = "[" + list + "]";
  std::string out = "; " + quoted_titles(ids) + (one ? " is " : " are ");
  if (holding.empty()) return out + (one ? "a convention" : "conventions") + " a scene may adopt: \"conventions\": " + list;
  std::string profiles, values;
  for (std::size_t i = 0; i < holding.size(); ++i) {
    const char* separator = i == 0 ? "" : " and ";
    profiles += separator + ("\"" + holding[i] + "\"");
    values += (i == 0 ? "" : " or ") + ("\"" + holding[i] + "\"");
  }
  return out + (one ? "a convention" : "conventions") + " of the " + profiles +
         (holding.size() == 1 ? " profile" : " profiles") + ": a scene adopts " + (one ? "it" : "them") +
         " with \"conventions\": " + values + ", or alone with " + list;
}

// True when every mistake of `simple` is one of `rich`'s: rich is simple plus more.
bool contains(const Hypothesis& rich, const Hypothesis& simple) {
  if (simple.mistakes.empty()) return false;
  return std::all_of(simple.mistakes.begin(), simple.mistakes.end(), [&](const std::string& id) {
    return std::find(rich.mistakes.begin(), rich.mistakes.end(), id) != rich.mistakes.end();
  });
}

// The diagnostic scene on which the two hypotheses' renders differ most.
std::string telling_scene(const Hypothesis& x, const Hypothesis& y, const DiagnoseOptions& options) {
  if (x.mistakes.empty() || y.mistakes.empty()) return "";
  std::string best;
  double best_difference = 0.0;
  for (const auto& [name, scene] : options.telling_scenes) {
    try {
      std::vector<const Mistake*> mx, my;
      for (const std::string& id : x.mistakes) mx.push_back(find_mistake(id));
      for (const std::string& id : y.mistakes) my.push_back(find_mistake(id));
      VariantRenderer renderer(scene);
      const double difference = mean_abs_difference(renderer.render(mx), renderer.render(my));
      if (difference > best_difference) best_difference = difference, best = name;
    } catch (const std::exception&) {  // a scene a mistake cannot be drawn on tells nothing
    }
  }
  return best_difference > 1e-3 ? best : "";
}

// The term gains with the fewest terms off 1 that explain B as well as the full fit
// (within 10 %): an 8-bit B fits ambient ×0.99 from its rounding alone. False when
// none can be fitted or every gain is 1.
bool simplest_gains(const Image& reference, const Image& b, const Measure& m, double simplest[3]) {
  double gain[3];
  if (!fit_gains(reference, b, m, gain)) return false;
  const double full = m.residual(gained(reference, gain));
  int fewest = 4;
  for (int mask = 0; mask < 8; ++mask) {
    double g[3];
    int off = 0;
    for (int t = 0; t < 3; ++t) {
      g[t] = (mask >> t & 1) ? gain[t] : 1.0;
      off += mask >> t & 1;
    }
    if (off < fewest && m.residual(gained(reference, g)) <= 1.1 * full + 1e-12) {
      fewest = off;
      std::copy(g, g + 3, simplest);
    }
  }
  return fewest < 4 && !gains_title(simplest).empty();
}

// The entries pairs are made of. Two mistakes at once often each spoil a term of their
// own (the highlight's form, the diffuse falloff), so each is best on its term and
// neither on the whole: per component, up to n/2 entries that halve its error; then the
// n best overall (a combined-only B has one component).
std::vector<const Mistake*> pair_candidates(const std::vector<const Mistake*>& visible,
                                            const std::vector<Hypothesis>& singles, const Parts& parts,
                                            const std::array<double, 5>& correct_parts, int n) {
  std::vector<const Mistake*> best;
  const auto add = [&](const Mistake* m) {
    if (std::find(best.begin(), best.end(), m) == best.end()) best.push_back(m);
  };
  for (int c = 0; c < 5; ++c) {
    if (!(correct_parts[c] > 0.0)) continue;
    std::vector<const Mistake*> order = visible;
    std::stable_sort(order.begin(), order.end(),
                     [&](const Mistake* x, const Mistake* y) { return parts.at(x->id)[c] < parts.at(y->id)[c]; });
    for (int i = 0; i < n / 2 && i < static_cast<int>(order.size()); ++i)
      if (parts.at(order[i]->id)[c] < 0.5 * correct_parts[c]) add(order[i]);
  }
  const auto residual = [&](const Mistake* m) {
    return std::find_if(singles.begin(), singles.end(), [&](const Hypothesis& h) { return h.id == m->id; })->residual;
  };
  std::vector<const Mistake*> overall = visible;
  std::stable_sort(overall.begin(), overall.end(),
                   [&](const Mistake* x, const Mistake* y) { return residual(x) < residual(y); });
  for (int i = 0; i < n && i < static_cast<int>(overall.size()); ++i) add(overall[i]);
  return best;
}

// Names the hypothesis that explains B, or says that several do or that none does
// (diagnose.h has the rule), and ranks `all` for the report: the chosen one first,
// then the rest, then the descriptive fits. Residuals under `floor` (a tenth of B's own
// per-value tolerance: its noise) count as `floor`, so two hypotheses that both leave
// only noise explain B alike, whatever their ratio.
void decide(std::vector<Hypothesis> all, const std::vector<Hypothesis>& descriptive, double floor,
            const DiagnoseOptions& options, Diagnosis& out) {
  std::stable_sort(all.begin(), all.end(), [](const Hypothesis& x, const Hypothesis& y) {
    if (x.explains != y.explains) return x.explains;
    return x.residual < y.residual;
  });

  // The named one: the best explaining hypothesis, or a simpler one nearly as good.
  const Hypothesis* chosen = nullptr;
  for (const Hypothesis& h : all)
    if (h.explains && (!chosen || h.residual < chosen->residual)) chosen = &h;
  if (chosen)
    for (const Hypothesis& h : all)
      if (h.explains && h.mistakes.size() < chosen->mistakes.size() && contains(*chosen, h) &&
          h.residual <= options.clearly_better * std::max(chosen->residual, floor))
        chosen = &h;

  const std::string correct = "where the correct model leaves " + sci(out.correct_residual);
  if (!chosen) {
    out.outcome = DiagnosisOutcome::unexplained;
    out.line = "diagnosis: no known mistake explains B";
    if (!all.empty())
      out.line += " (closest: " + named_text(all.front()) + ", " + sci(all.front().residual) + " " + correct + ")";
    // What the continuous fits measured: one that explains B, or leaves a tenth of the
    // correct model's residual, is said (as a measurement, not a named mistake).
    for (const Hypothesis& d : descriptive)
      if (d.explains)
        out.line += "; " + d.title + (d.id == "tone curve" ? " explains it: a tone curve on the output"
                                                          : " explains it: is the light moved by a wrong transform?");
      else if (d.residual < 0.1 * out.correct_residual)
        out.line += "; " + d.title + ", comes closest (" + sci(d.residual) + ")";
  } else {
    // Every other explaining hypothesis within clearly_better of it, best first (`all` is
    // sorted), that is not it with one more mistake or a part of it.
    std::vector<const Hypothesis*> rivals;
    for (const Hypothesis& h : all)
      if (&h != chosen && h.explains && !contains(h, *chosen) && !contains(*chosen, h) &&
          h.residual <= options.clearly_better * std::max(chosen->residual, floor) &&
          std::none_of(rivals.begin(), rivals.end(), [&](const Hypothesis* r) { return contains(h, *r); }))
        rivals.push_back(&h);
    const Hypothesis* rival = rivals.empty() ? nullptr : rivals.front();
    if (!rival) {
      out.outcome = DiagnosisOutcome::named;
      out.line = "diagnosis: likely " + named_text(*chosen) + " — explains B to " + sci(chosen->residual) + " " + correct;
      const Hypothesis* next = nullptr;
      for (const Hypothesis& h : all)
        if (&h != chosen && !contains(h, *chosen) && !contains(*chosen, h)) {
          next = &h;
          break;
        }
      if (next) out.line += " (next: " + named_text(*next) + ", " + sci(next->residual) + ")";
      out.line += convention_note(chosen->mistakes);
    } else {
      out.outcome = DiagnosisOutcome::ambiguous;
      std::string others;
      for (std::size_t i = 0; i < rivals.size() && i < 3; ++i)
        others += std::string(i == 0 ? "" : " or ") + named_text(*rivals[i]);
      if (rivals.size() > 3) others += " (and " + std::to_string(rivals.size() - 3) + " more)";
      out.line = "diagnosis: this scene cannot tell " + named_text(*chosen) + " from " + others +
                 " — each explains B (" + sci(chosen->residual) + " and " + sci(rival->residual) + ")";
      const std::string telling = telling_scene(*chosen, *rival, options);
      if (!telling.empty()) out.line += "; " + telling + " would";
      std::vector<std::string> named = chosen->mistakes;
      for (std::size_t i = 0; i < rivals.size() && i < 3; ++i)
        named.insert(named.end(), rivals[i]->mistakes.begin(), rivals[i]->mistakes.end());
      out.line += convention_note(named);
    }
    // The chosen one first, then the ranking as it stands.
    Hypothesis first = *chosen;
    all.erase(all.begin() + (chosen - all.data()));
    all.insert(all.begin(), first);
  }
  all.insert(all.end(), descriptive.begin(), descriptive.end());
  out.ranked = std::move(all);
}

}  // namespace

Diagnosis diagnose(const Scene& scene, const Image& reference, const Image& b, const ToleranceSet& tolerances,
                   const DiagnoseOptions& options) {
  const Clock::time_point start = Clock::now();
  CompareOptions checked;
  checked.components = options.components;
  checked.name_a = "the reference";
  validate_inputs(reference, b, checked);  // the same size, the channels, finite values
  if (scene.image.width != reference.width || scene.image.height != reference.height)
    throw InputError("the scene " + scene.name + " renders " + std::to_string(scene.image.width) + "x" +
                     std::to_string(scene.image.height) + ", but the reference is " + std::to_string(reference.width) +
                     "x" + std::to_string(reference.height));
  Diagnosis out;
  const Measure measure(reference, b, options.components);
  out.correct_residual = measure.residual(reference);
  if (passes(reference, b, tolerances, options.components, nullptr)) {
    out.line = "diagnosis: B matches the reference";
    out.seconds = seconds_since(start);
    return out;
  }
  std::vector<Hypothesis> singles, descriptive;
  Parts parts;
  // A hypothesis that leaves more than half of the correct model's residual explains too
  // little of B to be named: it is not compared (the comparison is most of the cost).
  const auto judge = [&](Hypothesis h, const Image& image) {
    h.residual = measure.residual(image, &parts[h.id]);
    if (h.residual > 0.5 * out.correct_residual) h.failing = "leaves more than half of the correct model's residual";
    else h.explains = passes(image, b, tolerances, options.components, &h.failing);
    return h;
  };

  double gain[3];
  if (simplest_gains(reference, b, measure, gain)) {
    Hypothesis h{"gains", gains_title(gain), {}, 0, false, "", {gain[0], gain[1], gain[2]}};
    singles.push_back(judge(h, gained(reference, gain)));
  }

  VariantRenderer renderer(scene);
  std::vector<const Mistake*> visible;
  for (const Mistake& m : mistake_catalogue()) {
    const std::string id = m.id;
    // The scene's own model: no mistake there.
    std::string why = scene.conventions.has(id) ? "the scene adopts it as a convention" : m.not_applicable(scene);
    if (why.empty() && m.not_shown_by)
      if (const char* not_shown = m.not_shown_by(b)) why = not_shown;
    if (!why.empty()) {
      out.not_applicable.push_back(id + ": " + why);
      continue;
    }
    const Image image = renderer.render({&m});
    if (passes(reference, image, tolerances, options.components, nullptr)) {
      out.invisible.push_back(id);
      continue;
    }
    singles.push_back(judge({id, m.title, {id}, 0, false, ""}, image));
    visible.push_back(&m);
  }

  std::array<double, 5> correct_parts{};
  measure.residual(reference, &correct_parts);
  const std::vector<const Mistake*> best =
      pair_candidates(visible, singles, parts, correct_parts, options.pair_candidates);
  std::vector<Hypothesis> pairs;
  for (std::size_t i = 0; i < best.size(); ++i)
    for (std::size_t j = i + 1; j < best.size(); ++j) {
      MistakePlan plan;
      try {
        plan = plan_mistakes(scene, {best[i], best[j]});
      } catch (const std::exception&) {
        continue;  // the two change the same thing
      }
      const std::string id = std::string(best[i]->id) + "+" + best[j]->id;
      pairs.push_back(judge({id, std::string(best[i]->title) + " and " + best[j]->title, {best[i]->id, best[j]->id},
                             0, false, ""},
                            renderer.render(plan)));
    }

  double k = 1.0, gamma = 1.0;
  if (fit_tone_curve(reference, b, measure, k, gamma) && (std::fabs(gamma - 1.0) > 0.02 || std::fabs(k - 1.0) > 0.02))
    descriptive.push_back(judge({"tone curve", "B ≈ " + fixed2(k) + "·A^" + fixed2(gamma) + " on every channel", {}, 0,
                                 false, ""},
                                toned(reference, k, gamma)));

  MistakePlan light_plan;
  std::string light_title;
  if (fit_light(scene, b, measure, renderer, light_plan, light_title))
    descriptive.push_back(judge({"light fit", light_title, {}, 0, false, ""}, renderer.render(light_plan)));

  std::vector<Hypothesis> all = singles;
  all.insert(all.end(), pairs.begin(), pairs.end());
  decide(std::move(all), descriptive, noise_floor(tolerances, b), options, out);
  out.seconds = seconds_since(start);
  return out;
}

Image render_hypothesis(const Scene& scene, const Image& reference, const Hypothesis& h) {
  if (h.id == "gains") return gained(reference, h.gain);
  if (h.mistakes.empty()) throw InputError("the hypothesis \"" + h.id + "\" has no render");
  std::vector<const Mistake*> mistakes;
  for (const std::string& id : h.mistakes) mistakes.push_back(find_mistake(id));
  return VariantRenderer(scene).render(mistakes);
}

Scene scene_b_drew(const Scene& written, const Image& b, const std::string& what) {
  if (b.tessellation.empty() || b.tessellation == tessellation_key(written)) return written;
  return with_tessellation_key(written, b.tessellation, what + ": its recorded meshes (adsx:tessellation)");
}

std::vector<std::pair<std::string, Scene>> load_diagnostic_scenes(const std::string& folder) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, Scene>> out;
  std::error_code ec;
  if (folder.empty() || !fs::is_directory(folder, ec)) return out;
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
    if (e.path().extension() == ".json" && e.path().filename().string().rfind("diagnostic-", 0) == 0)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) out.emplace_back(f.stem().string(), load_scene(f.string()));
  return out;
}

std::string diagnosis_to_json(const Diagnosis& d) {
  const char* outcomes[] = {"none", "named", "ambiguous", "unexplained"};
  nlohmann::ordered_json j;
  j["outcome"] = outcomes[static_cast<int>(d.outcome)];
  j["line"] = d.line;
  j["correct_residual"] = d.correct_residual;
  j["ranked"] = nlohmann::ordered_json::array();
  for (const Hypothesis& h : d.ranked) {
    nlohmann::ordered_json e;
    e["id"] = h.id;
    e["title"] = h.title;
    e["mistakes"] = h.mistakes;
    e["residual"] = h.residual;
    e["explains"] = h.explains;
    if (!h.failing.empty()) e["failing"] = h.failing;
    j["ranked"].push_back(e);
  }
  j["invisible"] = d.invisible;
  j["not_applicable"] = d.not_applicable;
  j["seconds"] = d.seconds;
  return j.dump(2);
}

}  // namespace adsx
