#include "compare/compare.h"

#include "compare/half_ulp.h"
#include "compare/verdict.h"
#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <sstream>

namespace adsx {

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::pass: return "pass";
    case Verdict::warn: return "warn";
    case Verdict::fail: return "fail";
  }
  return "fail";
}

PixelMask PixelMask::from_pixels(std::string name, int width, int height,
                                 const std::vector<std::array<int, 2>>& pixels) {
  PixelMask mask{std::move(name), std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 0)};
  for (const auto& [x, y] : pixels) {
    if (x < 0 || y < 0 || x >= width || y >= height)
      throw InputError("mask " + mask.name + ": pixel (" + std::to_string(x) + ", " +
                       std::to_string(y) + ") is outside the " + std::to_string(width) + "x" +
                       std::to_string(height) + " image");
    mask.inside[static_cast<std::size_t>(y) * width + x] = 1;
  }
  return mask;
}

PixelMask PixelMask::from_predicate(std::string name, int width, int height,
                                    const std::function<bool(int x, int y)>& contains) {
  PixelMask mask{std::move(name), std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height, 0)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      mask.inside[static_cast<std::size_t>(y) * width + x] = contains(x, y) ? 1 : 0;
  return mask;
}

const ClassMetrics* ComponentResult::find(const std::string& class_name) const {
  if (class_name == "judged") return &judged;
  for (const ClassMetrics& m : classes)
    if (m.name == class_name) return &m;
  return nullptr;
}

const ComponentResult* ComparisonResult::find(Component component) const {
  for (const ComponentResult& c : components)
    if (c.component == component) return &c;
  return nullptr;
}

namespace {

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The channels validation needs: those of the compared components, and A for classes.
std::vector<std::string> needed_channels(const CompareOptions& options) {
  std::vector<std::string> names = {"A"};
  for (Component c : options.components)
    for (const std::string& ch : component_channels(c))
      if (std::find(names.begin(), names.end(), ch) == names.end()) names.push_back(ch);
  return names;
}

void check_channels_and_values(const Image& image, const std::string& name,
                               const std::vector<std::string>& channels) {
  for (const std::string& ch : channels) {
    if (!image.has_channel(ch)) {
      std::string component = "coverage";
      for (Component c : all_components())
        for (const std::string& cc : component_channels(c))
          if (cc == ch) component = component_name(c);
      throw InputError(name + ": missing channel " + ch + " (needed for " + component + ")");
    }
  }
  std::vector<int> index;
  for (const std::string& ch : channels) index.push_back(image.channel_index(ch));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (std::size_t k = 0; k < index.size(); ++k) {
        const float v = image.at(x, y, index[k]);
        if (!std::isfinite(v))
          throw InputError(name + ": non-finite value " + format_number(v) + " at pixel (" +
                           std::to_string(x) + ", " + std::to_string(y) + ") channel " +
                           channels[k]);
      }
}

// idiff's value test: fails unless within the absolute OR the relative bound. The
// division is skipped when the absolute bound already accepts (the common case).
bool exceeds(double a, double b, double abs_threshold, double rel_threshold) {
  const double f = std::fabs(a - b);
  if (f <= abs_threshold) return false;
  const double rel = f / ((std::fabs(a) + std::fabs(b)) * 0.5);
  return !(rel <= rel_threshold);
}

struct Accumulator {
  ClassMetrics m;
  double sum = 0.0, sum_sq = 0.0;
  long values = 0;
};

// One pixel's errors over the component's channels, summarised once and then added to
// every set the pixel belongs to.
struct PixelSummary {
  double sum = 0.0, sum_sq = 0.0;
  double max_error = -1.0;
  int max_channel = 0;
  long ulp_max = -1;
  int ulp_channel = 0;
  std::array<long, 4> histogram{};
  bool warned = false, failed = false;
};

void add_pixel(Accumulator& acc, int x, int y, const PixelSummary& s,
               const std::vector<std::string>& names, const float* a, const float* b, bool half) {
  ++acc.m.pixels;
  acc.m.warn_pixels += s.warned ? 1 : 0;
  acc.m.fail_pixels += s.failed ? 1 : 0;
  acc.sum += s.sum;
  acc.sum_sq += s.sum_sq;
  acc.values += static_cast<long>(names.size());
  if (s.max_error > acc.m.max.error) {
    const int c = s.max_channel;
    acc.m.max = MaxError{s.max_error, x, y, names[static_cast<std::size_t>(c)], a[c], b[c]};
  }
  if (!half) return;
  for (std::size_t k = 0; k < 4; ++k) acc.m.ulp.histogram[k] += s.histogram[k];
  if (!acc.m.ulp.present || s.ulp_max > acc.m.ulp.max) {
    acc.m.ulp.present = true;
    acc.m.ulp.max = s.ulp_max;
    acc.m.ulp.x = x;
    acc.m.ulp.y = y;
    acc.m.ulp.channel = names[static_cast<std::size_t>(s.ulp_channel)];
  }
}

ClassMetrics finish(Accumulator& acc, bool half) {
  ClassMetrics m = acc.m;
  m.ulp.present = half;
  if (acc.values > 0) {
    m.mean = acc.sum / static_cast<double>(acc.values);
    m.rms = std::sqrt(acc.sum_sq / static_cast<double>(acc.values));
  }
  m.psnr = m.rms > 0.0 ? 20.0 * std::log10(1.0 / m.rms) : std::numeric_limits<double>::infinity();
  if (m.pixels > 0) {
    m.warn_percent = 100.0 * static_cast<double>(m.warn_pixels) / static_cast<double>(m.pixels);
    m.fail_percent = 100.0 * static_cast<double>(m.fail_pixels) / static_cast<double>(m.pixels);
  }
  return m;
}

// Channel values of one component at one pixel, gathered so the inner loops are plain.
struct ComponentView {
  const Image& image;
  std::vector<int> index;
  void get(int x, int y, float* out) const {
    for (std::size_t c = 0; c < index.size(); ++c) out[c] = image.at(x, y, index[c]);
  }
};

// VK-GL-CTS position deviation: some pixel within 1 px of (x, y) in `other` matches
// `here`'s value at (x, y) within the fail thresholds, for every channel.
bool matches_nearby(const ComponentView& here, const ComponentView& other, int x, int y,
                    const Tolerance& t) {
  float v[3], w[3];
  here.get(x, y, v);
  const std::size_t n = here.index.size();
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int qx = x + dx, qy = y + dy;
      if (qx < 0 || qy < 0 || qx >= other.image.width || qy >= other.image.height) continue;
      other.get(qx, qy, w);
      bool all = true;
      for (std::size_t c = 0; c < n && all; ++c)
        all = !exceeds(v[c], w[c], t.fail, t.fail_relative);
      if (all) return true;
    }
  return false;
}

bool component_is_half(const Image& a, const Image& b, const std::vector<int>& ia,
                       const std::vector<int>& ib) {
  for (std::size_t c = 0; c < ia.size(); ++c) {
    const auto ca = static_cast<std::size_t>(ia[c]), cb = static_cast<std::size_t>(ib[c]);
    if ((ca < a.from_half.size() && a.from_half[ca]) || (cb < b.from_half.size() && b.from_half[cb]))
      return true;
  }
  return false;
}

// What one component needs to measure a pixel.
struct ComponentSetup {
  Component component;
  std::vector<std::string> channels;
  ComponentView va, vb;
  Tolerance t;
  bool half;
};

ComponentSetup setup_component(const Image& a, const Image& b, Component component,
                               const Tolerance& t) {
  ComponentSetup s{component, component_channels(component), {a, {}}, {b, {}}, t, false};
  for (const std::string& ch : s.channels) {
    s.va.index.push_back(a.channel_index(ch));
    s.vb.index.push_back(b.channel_index(ch));
  }
  s.half = component_is_half(a, b, s.va.index, s.vb.index);
  return s;
}

// Sums of one component over a band of rows: 0 all, 1 interior, 2 edge, 3 background,
// 4 + k mask k, and the judged set.
struct ComponentSums {
  std::vector<Accumulator> acc;
  Accumulator judged;
  long edge_unjudged = 0, position_tolerance_passes = 0;
  explicit ComponentSums(const std::vector<PixelMask>& masks) : acc(4 + masks.size()) {
    static const char* fixed[] = {"all", "interior", "edge", "background"};
    for (std::size_t i = 0; i < acc.size(); ++i) acc[i].m.name = i < 4 ? fixed[i] : masks[i - 4].name;
    judged.m.name = "judged";
  }
};

PixelSummary summarise_pixel(const ComponentSetup& s, const float* pa, const float* pb) {
  PixelSummary px;
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    const double f = std::fabs(static_cast<double>(pa[c]) - static_cast<double>(pb[c]));
    px.sum += f;
    px.sum_sq += f * f;
    if (f > px.max_error) {
      px.max_error = f;
      px.max_channel = static_cast<int>(c);
    }
    if (s.half) {
      const long u = half_ulp_distance(pa[c], pb[c]);
      ++px.histogram[static_cast<std::size_t>(std::min(u, 3L))];
      if (u > px.ulp_max) {
        px.ulp_max = u;
        px.ulp_channel = static_cast<int>(c);
      }
    }
    px.warned = px.warned || exceeds(pa[c], pb[c], s.t.warn, s.t.warn_relative);
    px.failed = px.failed || exceeds(pa[c], pb[c], s.t.fail, s.t.fail_relative);
  }
  return px;
}

void measure_pixel(const ComponentSetup& s, int x, int y, int cls, ComponentSums& sums) {
  static const int class_slot[] = {3, 1, 2};  // background, interior, edge
  float pa[3], pb[3];
  s.va.get(x, y, pa);
  s.vb.get(x, y, pb);
  const PixelSummary px = summarise_pixel(s, pa, pb);
  const std::size_t slot = cls < 3 ? class_slot[cls] : 4 + (cls - 3);
  add_pixel(sums.acc[0], x, y, px, s.channels, pa, pb, s.half);
  add_pixel(sums.acc[slot], x, y, px, s.channels, pa, pb, s.half);
  if (cls >= 3) return;  // caller masks are reported, never judged
  if (cls == 2 && s.t.edge == EdgePolicy::ignore) {
    ++sums.edge_unjudged;
    return;
  }
  if (cls == 2 && s.t.edge == EdgePolicy::position_tolerance && (px.warned || px.failed) &&
      matches_nearby(s.va, s.vb, x, y, s.t) && matches_nearby(s.vb, s.va, x, y, s.t)) {
    ++sums.position_tolerance_passes;
    return;
  }
  add_pixel(sums.judged, x, y, px, s.channels, pa, pb, s.half);
}

// Adds a later band's sums; strict comparisons keep the first maximum in scan order.
void merge(Accumulator& into, const Accumulator& from) {
  into.m.pixels += from.m.pixels;
  into.m.warn_pixels += from.m.warn_pixels;
  into.m.fail_pixels += from.m.fail_pixels;
  into.sum += from.sum;
  into.sum_sq += from.sum_sq;
  into.values += from.values;
  if (from.m.max.error > into.m.max.error) into.m.max = from.m.max;
  for (std::size_t k = 0; k < 4; ++k) into.m.ulp.histogram[k] += from.m.ulp.histogram[k];
  if (from.m.ulp.present && (!into.m.ulp.present || from.m.ulp.max > into.m.ulp.max)) {
    const auto histogram = into.m.ulp.histogram;
    into.m.ulp = from.m.ulp;
    into.m.ulp.histogram = histogram;
  }
}

// All components over all pixels, in fixed bands of rows spread over threads. The sums
// of a band do not depend on which thread made them and bands merge in order, so the
// numbers are the same for every thread count.
std::vector<ComponentResult> measure_components(const Image& a,
                                                const std::vector<ComponentSetup>& setups,
                                                const std::vector<std::uint8_t>& classes,
                                                const std::vector<PixelMask>& masks) {
  constexpr int band_rows = 32;
  const int bands = (a.height + band_rows - 1) / band_rows;
  std::vector<std::vector<ComponentSums>> sums(static_cast<std::size_t>(bands));
  auto run_band = [&](int band) {
    std::vector<ComponentSums> local(setups.size(), ComponentSums(masks));
    const int y1 = std::min(a.height, (band + 1) * band_rows);
    for (int y = band * band_rows; y < y1; ++y)
      for (int x = 0; x < a.width; ++x) {
        const int cls = classes[static_cast<std::size_t>(y) * a.width + x];
        for (std::size_t k = 0; k < setups.size(); ++k) measure_pixel(setups[k], x, y, cls, local[k]);
      }
    sums[static_cast<std::size_t>(band)] = std::move(local);
  };
  const int workers = std::max(1, std::min(bands, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w)
    threads.emplace_back([&, w] {
      for (int band = w; band < bands; band += workers) run_band(band);
    });
  for (int band = 0; band < bands; band += workers) run_band(band);
  for (std::thread& t : threads) t.join();

  std::vector<ComponentResult> results;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    ComponentSums total(masks);
    for (const auto& band : sums) {
      for (std::size_t i = 0; i < total.acc.size(); ++i) merge(total.acc[i], band[k].acc[i]);
      merge(total.judged, band[k].judged);
      total.edge_unjudged += band[k].edge_unjudged;
      total.position_tolerance_passes += band[k].position_tolerance_passes;
    }
    ComponentResult r;
    r.component = setups[k].component;
    r.channels = setups[k].channels;
    r.half = setups[k].half;
    for (Accumulator& ac : total.acc) r.classes.push_back(finish(ac, r.half));
    r.judged = finish(total.judged, r.half);
    r.edge_unjudged = total.edge_unjudged;
    r.position_tolerance_passes = total.position_tolerance_passes;
    results.push_back(std::move(r));
  }
  return results;
}

bool coverage_matches_nearby(const Image& here, int ch_here, const Image& other, int ch_other,
                             int x, int y, double threshold) {
  const double v = here.at(x, y, ch_here);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int qx = x + dx, qy = y + dy;
      if (qx < 0 || qy < 0 || qx >= other.width || qy >= other.height) continue;
      if (std::fabs(v - other.at(qx, qy, ch_other)) <= threshold) return true;
    }
  return false;
}

GeometryResult measure_geometry(const Image& a, const Image& b, const GeometryTolerance& g,
                                int list_limit) {
  GeometryResult result;
  const int ca = a.channel_index("A"), cb = b.channel_index("A");
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const double va = a.at(x, y, ca), vb = b.at(x, y, cb);
      if (!(std::fabs(va - vb) > g.coverage_threshold)) continue;
      ++result.raw_disagreements;
      if (g.position_tolerance &&
          coverage_matches_nearby(a, ca, b, cb, x, y, g.coverage_threshold) &&
          coverage_matches_nearby(b, cb, a, ca, x, y, g.coverage_threshold))
        continue;
      ++result.disagreements;
      if (static_cast<int>(result.listed.size()) < list_limit)
        result.listed.push_back({x, y, va, vb});
    }
  return result;
}

}  // namespace

void validate_inputs(const Image& a, const Image& b, const CompareOptions& options) {
  if (a.width <= 0 || a.height <= 0) throw InputError(options.name_a + ": image has no pixels");
  if (b.width <= 0 || b.height <= 0) throw InputError(options.name_b + ": image has no pixels");
  if (a.width != b.width || a.height != b.height)
    throw InputError("image sizes differ: " + options.name_a + " is " + std::to_string(a.width) +
                     "x" + std::to_string(a.height) + ", " + options.name_b + " is " +
                     std::to_string(b.width) + "x" + std::to_string(b.height));
  const std::vector<std::string> channels = needed_channels(options);
  check_channels_and_values(a, options.name_a, channels);
  check_channels_and_values(b, options.name_b, channels);
  const std::size_t expected = static_cast<std::size_t>(a.width) * a.height;
  for (const PixelMask& mask : options.masks)
    if (mask.inside.size() != expected)
      throw InputError("mask " + mask.name + " has " + std::to_string(mask.inside.size()) +
                       " entries, expected " + std::to_string(expected) + " (width x height)");
}

std::vector<std::uint8_t> classify_pixels(const Image& a, const Image& b,
                                          const std::vector<PixelMask>& masks) {
  const int w = a.width, h = a.height;
  const int ca = a.channel_index("A"), cb = b.channel_index("A");
  std::vector<std::uint8_t> cls(static_cast<std::size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float aa = a.at(x, y, ca), ab = b.at(x, y, cb);
      std::uint8_t c = (aa > 0.0f || ab > 0.0f) ? 2 : 0;
      if (aa == 1.0f && ab == 1.0f) {
        // Interior only if no neighbour's coverage differs from 1 in either image.
        bool all_full = true;
        for (int dy = -1; dy <= 1 && all_full; ++dy)
          for (int dx = -1; dx <= 1 && all_full; ++dx) {
            const int qx = x + dx, qy = y + dy;
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            all_full = a.at(qx, qy, ca) == 1.0f && b.at(qx, qy, cb) == 1.0f;
          }
        c = all_full ? 1 : 2;
      }
      cls[static_cast<std::size_t>(y) * w + x] = c;
    }
  for (std::size_t k = masks.size(); k-- > 0;)  // reverse, so the first mask wins
    for (std::size_t p = 0; p < cls.size(); ++p)
      if (masks[k].inside[p]) cls[p] = static_cast<std::uint8_t>(3 + k);
  return cls;
}

ComparisonResult compare_images(const Image& a, const Image& b, const ToleranceSet& tolerances,
                                const CompareOptions& options) {
  validate_inputs(a, b, options);
  if (options.masks.size() > 250) throw InputError("at most 250 pixel masks are supported");
  ComparisonResult result;
  result.width = a.width;
  result.height = a.height;
  result.name_a = options.name_a;
  result.name_b = options.name_b;
  result.tolerances = tolerances;
  const std::vector<std::uint8_t> classes = classify_pixels(a, b, options.masks);
  result.geometry = measure_geometry(a, b, tolerances.geometry, options.list_limit);
  std::vector<ComponentSetup> setups;
  for (Component c : options.components) setups.push_back(setup_component(a, b, c, tolerances[c]));
  std::vector<ComponentResult> measured = measure_components(a, setups, classes, options.masks);
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const Component c = options.components[i];
    ComponentResult cr = std::move(measured[i]);
    const VerdictDecision d = decide_verdict(c, cr.judged, tolerances[c], cr.half,
                                             result.geometry, tolerances.geometry);
    cr.verdict = d.verdict;
    cr.decided_by = d.decided_by;
    cr.reason = d.reason;
    result.verdict = std::max(result.verdict, cr.verdict);
    result.components.push_back(std::move(cr));
  }
  return result;
}

ComparisonResult compare_files(const std::string& path_a, const std::string& path_b,
                               const ToleranceSet& tolerances, CompareOptions options) {
  const Image a = read_image(path_a);
  const Image b = read_image(path_b);
  options.name_a = path_a;
  options.name_b = path_b;
  return compare_images(a, b, tolerances, options);
}

}  // namespace adsx
