#include "compare/compare.h"

#include "image/image.h"
#include "image/non_finite.h"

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

// Runs fn(band, y0, y1) over fixed bands of `band_rows` rows, spread over up to
// hardware_concurrency threads. Callers keep results per band and combine them in band
// order, so nothing depends on the thread count.
template <class Fn>
void for_each_band(int height, int band_rows, Fn&& fn) {
  const int bands = (height + band_rows - 1) / band_rows;
  auto run = [&](int first, int step) {
    for (int band = first; band < bands; band += step)
      fn(band, band * band_rows, std::min(height, (band + 1) * band_rows));
  };
  const int workers =
      std::max(1, std::min(bands, static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(run, w, workers);
  run(0, workers);
  for (std::thread& t : threads) t.join();
}

int band_count(int height, int band_rows) { return (height + band_rows - 1) / band_rows; }

constexpr int band_rows = 32;

// Of the pixels `bad` marks, how many are where `reference`'s term is 0 in every channel
// (its coverage: where it is 0); -1 when the reference lacks the channels.
long where_reference_is_zero(const Image& reference, const NonFinite& bad, const std::vector<std::string>& channels) {
  std::vector<int> index;
  for (const std::string& c : channels) {
    index.push_back(reference.channel_index(c));
    if (index.back() < 0) return -1;
  }
  long n = 0;
  for (int y = 0; y < reference.height; ++y)
    for (int x = 0; x < reference.width; ++x) {
      if (!bad.bad[static_cast<std::size_t>(y) * reference.width + x]) continue;
      bool zero = true;
      for (int i : index) zero = zero && reference.at(x, y, i) == 0.0f;
      n += zero ? 1 : 0;
    }
  return n;
}

// The one line that refuses an image with non-finite values: how many, where, and, when
// the other image (the reference) is known, how many of those pixels lie where its
// specular, its diffuse or its coverage is 0 (measured, nothing more).
std::string non_finite_message(const Image& image, const std::string& name, const std::vector<std::string>& channels,
                               const Image* reference, const std::string& reference_name) {
  const NonFinite bad = find_non_finite(image, channels);
  std::string line = name + ": " + bad.describe();
  if (!reference || reference->width != image.width || reference->height != image.height) return line;
  const long counts[3] = {where_reference_is_zero(*reference, bad, component_channels(Component::specular)),
                          where_reference_is_zero(*reference, bad, component_channels(Component::diffuse)),
                          where_reference_is_zero(*reference, bad, {"A"})};
  const char* what[3] = {"specular", "diffuse", "coverage"};
  std::string of;
  for (int k = 0; k < 3; ++k) {
    const long n = counts[k];
    if (n < 0) continue;
    const long percent = std::lround(100.0 * static_cast<double>(n) / static_cast<double>(bad.pixels));
    of += std::string(of.empty() ? "" : ", ") +
          (n == bad.pixels ? "all" : n == 0 ? "none" : std::to_string(n) + " (" + std::to_string(percent) + "%)") +
          " where " + (of.empty() ? reference_name + "'s " : std::string("its ")) + what[k] + " is 0";
    // Covered pixels, every one without a highlight in the reference: the textbook cause.
    if (k == 0 && n == bad.pixels && counts[2] == 0)
      of += " (a power of a negative highlight cosine, pow(c, n) with c < 0?)";
  }
  if (of.empty()) return line;
  line += "; of those pixels " + of;
  return line;
}

void check_channels_and_values(const Image& image, const std::string& name,
                               const std::vector<std::string>& channels, const Image* reference = nullptr,
                               const std::string& reference_name = "") {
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
  // The first non-finite value of each band, as pixel * channels + k; -1 when none.
  const std::size_t nc = image.channels.size();
  std::vector<long> first_bad(static_cast<std::size_t>(band_count(image.height, band_rows)), -1);
  for_each_band(image.height, band_rows, [&](int band, int y0, int y1) {
    const auto p1 = static_cast<std::size_t>(y1) * image.width;
    for (std::size_t p = static_cast<std::size_t>(y0) * image.width; p < p1; ++p)
      for (std::size_t k = 0; k < index.size(); ++k)
        if (!std::isfinite(image.pixels[p * nc + static_cast<std::size_t>(index[k])])) {
          first_bad[static_cast<std::size_t>(band)] = static_cast<long>(p * index.size() + k);
          return;
        }
  });
  for (const long bad : first_bad)
    if (bad >= 0) throw InputError(non_finite_message(image, name, channels, reference, reference_name));
}

// idiff's value test: fails unless within the absolute OR the relative bound. The
// division is skipped when the absolute bound already accepts (the common case).
bool exceeds(double a, double b, double abs_threshold, double rel_threshold) {
  const double f = std::fabs(a - b);
  if (f <= abs_threshold) return false;
  const double rel = f / ((std::fabs(a) + std::fabs(b)) * 0.5);
  return !(rel <= rel_threshold);
}

// Sums over a set of pixels. A maximum keeps the earliest pixel in scan order among
// equals, so sets merge in any order to the same numbers.
struct Accumulator {
  long pixels = 0, warn_pixels = 0, fail_pixels = 0, values = 0;
  double sum = 0.0, sum_sq = 0.0;
  double max_error = -1.0;
  long max_at = -1;  // y * width + x of the maximum, -1 before the first pixel
  int max_channel = 0;
  float max_a = 0.0f, max_b = 0.0f;
  long ulp_max = -1;
  long ulp_at = -1;
  int ulp_channel = 0;
  std::array<long, 4> histogram{};  // half-ULP distances 0, 1, 2, more
};

bool replaces(double value, long at, double best, long best_at) {
  return value > best || (value == best && at < best_at);
}

// One pixel's errors over the component's channels, summarised once and then added to
// the set the pixel belongs to.
struct PixelSummary {
  double sum = 0.0, sum_sq = 0.0;
  double max_error = -1.0;
  int max_channel = 0;
  long ulp_max = -1;
  int ulp_channel = 0;
  std::array<long, 4> histogram{};
  bool warned = false, failed = false;
};

void add_pixel(Accumulator& acc, long at, const PixelSummary& s, int n, const float* a,
               const float* b) {
  ++acc.pixels;
  acc.warn_pixels += s.warned ? 1 : 0;
  acc.fail_pixels += s.failed ? 1 : 0;
  acc.sum += s.sum;
  acc.sum_sq += s.sum_sq;
  acc.values += n;
  if (s.max_error > acc.max_error) {  // pixels arrive in scan order within a set
    acc.max_error = s.max_error;
    acc.max_at = at;
    acc.max_channel = s.max_channel;
    acc.max_a = a[s.max_channel];
    acc.max_b = b[s.max_channel];
  }
  if (s.ulp_max < 0) return;  // not a half component
  for (std::size_t k = 0; k < 4; ++k) acc.histogram[k] += s.histogram[k];
  if (s.ulp_max > acc.ulp_max) {
    acc.ulp_max = s.ulp_max;
    acc.ulp_at = at;
    acc.ulp_channel = s.ulp_channel;
  }
}

void merge(Accumulator& into, const Accumulator& from) {
  into.pixels += from.pixels;
  into.warn_pixels += from.warn_pixels;
  into.fail_pixels += from.fail_pixels;
  into.sum += from.sum;
  into.sum_sq += from.sum_sq;
  into.values += from.values;
  if (from.max_at >= 0 && replaces(from.max_error, from.max_at, into.max_error, into.max_at)) {
    into.max_error = from.max_error;
    into.max_at = from.max_at;
    into.max_channel = from.max_channel;
    into.max_a = from.max_a;
    into.max_b = from.max_b;
  }
  for (std::size_t k = 0; k < 4; ++k) into.histogram[k] += from.histogram[k];
  if (from.ulp_at >= 0 && replaces(static_cast<double>(from.ulp_max), from.ulp_at,
                                   static_cast<double>(into.ulp_max), into.ulp_at)) {
    into.ulp_max = from.ulp_max;
    into.ulp_at = from.ulp_at;
    into.ulp_channel = from.ulp_channel;
  }
}

ClassMetrics finish(const Accumulator& acc, std::string name,
                    const std::vector<std::string>& channels, int width, bool half) {
  ClassMetrics m;
  m.name = std::move(name);
  m.pixels = acc.pixels;
  m.warn_pixels = acc.warn_pixels;
  m.fail_pixels = acc.fail_pixels;
  if (acc.max_at >= 0) {
    m.max = MaxError{acc.max_error, static_cast<int>(acc.max_at % width),
                     static_cast<int>(acc.max_at / width),
                     channels[static_cast<std::size_t>(acc.max_channel)], acc.max_a, acc.max_b};
  }
  m.ulp.present = half;
  m.ulp.histogram = acc.histogram;
  if (half && acc.ulp_at >= 0) {
    m.ulp.max = acc.ulp_max;
    m.ulp.x = static_cast<int>(acc.ulp_at % width);
    m.ulp.y = static_cast<int>(acc.ulp_at / width);
    m.ulp.channel = channels[static_cast<std::size_t>(acc.ulp_channel)];
  }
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

// Where one component's channels are in one image (at most three of them).
struct ComponentView {
  const Image& image;
  int n = 0;
  std::array<int, 3> index{};
  void get(int x, int y, float* out) const {
    const float* px = &image.pixels[(static_cast<std::size_t>(y) * image.width + x) * image.channels.size()];
    for (int c = 0; c < n; ++c) out[c] = px[index[static_cast<std::size_t>(c)]];
  }
};

// VK-GL-CTS position deviation: some pixel within 1 px of (x, y) in `other` matches
// `here`'s value at (x, y) within the fail thresholds, for every channel.
bool matches_nearby(const ComponentView& here, const ComponentView& other, int x, int y,
                    const Tolerance& t) {
  float v[3], w[3];
  here.get(x, y, v);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int qx = x + dx, qy = y + dy;
      if (qx < 0 || qy < 0 || qx >= other.image.width || qy >= other.image.height) continue;
      other.get(qx, qy, w);
      bool all = true;
      for (int c = 0; c < here.n && all; ++c) all = !exceeds(v[c], w[c], t.fail, t.fail_relative);
      if (all) return true;
    }
  return false;
}

bool component_is_half(const Image& a, const Image& b, const ComponentView& va,
                       const ComponentView& vb) {
  for (int c = 0; c < va.n; ++c) {
    const auto ca = static_cast<std::size_t>(va.index[static_cast<std::size_t>(c)]);
    const auto cb = static_cast<std::size_t>(vb.index[static_cast<std::size_t>(c)]);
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
  int alpha_a = -1, alpha_b = -1;  // A in each image, to tell the edge pixels where coverage differs
};

ComponentSetup setup_component(const Image& a, const Image& b, Component component,
                               const Tolerance& t) {
  ComponentSetup s{component, component_channels(component), {a}, {b}, t, false};
  s.va.n = s.vb.n = static_cast<int>(s.channels.size());
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    s.va.index[c] = a.channel_index(s.channels[c]);
    s.vb.index[c] = b.channel_index(s.channels[c]);
  }
  s.half = component_is_half(a, b, s.va, s.vb);
  s.alpha_a = a.channel_index("A");
  s.alpha_b = b.channel_index("A");
  return s;
}

// Sums of one component over a band of rows, one set per pixel class (the values of
// classify_pixels: 0 background, 1 interior, 2 edge, 3 + k mask k) and the edge pixels
// that position tolerance did not pass.
struct ComponentSums {
  std::vector<Accumulator> by_class;
  Accumulator edge_judged;
  long position_tolerance_passes = 0;
  long edge_fail_coverage_differs = 0;  // judged failing edge pixels whose A differs between the images
  explicit ComponentSums(std::size_t masks) : by_class(3 + masks) {}
};

PixelSummary summarise_pixel(const ComponentSetup& s, const float* pa, const float* pb) {
  PixelSummary px;
  for (int c = 0; c < s.va.n; ++c) {
    const double f = std::fabs(static_cast<double>(pa[c]) - static_cast<double>(pb[c]));
    px.sum += f;
    px.sum_sq += f * f;
    if (f > px.max_error) {
      px.max_error = f;
      px.max_channel = c;
    }
    if (s.half) {
      const long u = half_ulp_distance(pa[c], pb[c]);
      ++px.histogram[static_cast<std::size_t>(std::min(u, 3L))];
      if (u > px.ulp_max) {
        px.ulp_max = u;
        px.ulp_channel = c;
      }
    }
    px.warned = px.warned || exceeds(pa[c], pb[c], s.t.warn, s.t.warn_relative);
    px.failed = px.failed || exceeds(pa[c], pb[c], s.t.fail, s.t.fail_relative);
  }
  return px;
}

void measure_pixel(const ComponentSetup& s, const float* row_a, const float* row_b, int x,
                   int y, int cls, ComponentSums& sums) {
  float pa[3], pb[3];
  for (int c = 0; c < s.va.n; ++c) {
    pa[c] = row_a[s.va.index[static_cast<std::size_t>(c)]];
    pb[c] = row_b[s.vb.index[static_cast<std::size_t>(c)]];
  }
  const PixelSummary px = summarise_pixel(s, pa, pb);
  const long at = static_cast<long>(y) * s.va.image.width + x;
  add_pixel(sums.by_class[static_cast<std::size_t>(cls)], at, px, s.va.n, pa, pb);
  if (cls != 2 || s.t.edge == EdgePolicy::ignore) return;
  const bool coverage_differs =
      s.alpha_a >= 0 && s.alpha_b >= 0 && row_a[s.alpha_a] != row_b[s.alpha_b];
  if (s.t.edge != EdgePolicy::position_tolerance) {
    sums.edge_fail_coverage_differs += px.failed && coverage_differs ? 1 : 0;
    return;
  }
  if ((px.warned || px.failed) && matches_nearby(s.va, s.vb, x, y, s.t) &&
      matches_nearby(s.vb, s.va, x, y, s.t)) {
    ++sums.position_tolerance_passes;
    return;
  }
  sums.edge_fail_coverage_differs += px.failed && coverage_differs ? 1 : 0;
  add_pixel(sums.edge_judged, at, px, s.va.n, pa, pb);
}

ComponentResult finish_component(const ComponentSetup& setup, const ComponentSums& total,
                                 const std::vector<PixelMask>& masks) {
  ComponentResult r;
  r.component = setup.component;
  r.channels = setup.channels;
  r.half = setup.half;
  const int width = setup.va.image.width;
  const auto metrics = [&](const Accumulator& acc, std::string name) {
    return finish(acc, std::move(name), r.channels, width, r.half);
  };
  Accumulator all;
  for (const Accumulator& acc : total.by_class) merge(all, acc);
  r.classes.push_back(metrics(all, "all"));
  r.classes.push_back(metrics(total.by_class[1], "interior"));
  r.classes.push_back(metrics(total.by_class[2], "edge"));
  r.classes.push_back(metrics(total.by_class[0], "background"));
  for (std::size_t k = 0; k < masks.size(); ++k)
    r.classes.push_back(metrics(total.by_class[3 + k], masks[k].name));
  // Caller masks are reported, never judged; edge pixels as the policy says.
  Accumulator judged = total.by_class[0];
  merge(judged, total.by_class[1]);
  switch (setup.t.edge) {
    case EdgePolicy::ignore: r.edge_unjudged = total.by_class[2].pixels; break;
    case EdgePolicy::position_tolerance:
      merge(judged, total.edge_judged);
      r.judged_edge_fail_pixels = total.edge_judged.fail_pixels;
      break;
    default:
      merge(judged, total.by_class[2]);
      r.judged_edge_fail_pixels = total.by_class[2].fail_pixels;
      break;
  }
  r.judged_edge_fail_coverage_differs = total.edge_fail_coverage_differs;
  r.judged = metrics(judged, "judged");
  r.position_tolerance_passes = total.position_tolerance_passes;
  return r;
}

// All components over all pixels, in fixed bands of rows spread over threads. The sums
// of a band do not depend on which thread made them and bands merge in order, so the
// numbers are the same for every thread count.
std::vector<ComponentResult> measure_components(const Image& a, const Image& b,
                                                const std::vector<ComponentSetup>& setups,
                                                const std::vector<std::uint8_t>& classes,
                                                const std::vector<PixelMask>& masks) {
  std::vector<std::vector<ComponentSums>> sums(
      static_cast<std::size_t>(band_count(a.height, band_rows)));
  const std::size_t nca = a.channels.size(), ncb = b.channels.size();
  for_each_band(a.height, band_rows, [&](int band, int y0, int y1) {
    std::vector<ComponentSums> local(setups.size(), ComponentSums(masks.size()));
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < a.width; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * a.width + x;
        const int cls = classes[p];
        for (std::size_t k = 0; k < setups.size(); ++k)
          measure_pixel(setups[k], &a.pixels[p * nca], &b.pixels[p * ncb], x, y, cls, local[k]);
      }
    sums[static_cast<std::size_t>(band)] = std::move(local);
  });
  std::vector<ComponentResult> results;
  for (std::size_t k = 0; k < setups.size(); ++k) {
    ComponentSums total(masks.size());
    for (const auto& band : sums) {
      for (std::size_t i = 0; i < total.by_class.size(); ++i)
        merge(total.by_class[i], band[k].by_class[i]);
      merge(total.edge_judged, band[k].edge_judged);
      total.position_tolerance_passes += band[k].position_tolerance_passes;
      total.edge_fail_coverage_differs += band[k].edge_fail_coverage_differs;
    }
    results.push_back(finish_component(setups[k], total, masks));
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

std::vector<Component> components_in(const Image& b, std::vector<std::string>* absent) {
  std::vector<Component> out;
  for (Component c : all_components()) {
    const std::string& first = component_channels(c).front();
    if (c == Component::coverage ? b.has_channel("A") : b.has_channel(first)) out.push_back(c);
    else if (absent) absent->push_back(component_name(c));
  }
  return out;
}

void validate_inputs(const Image& a, const Image& b, const CompareOptions& options) {
  if (a.width <= 0 || a.height <= 0) throw InputError(options.name_a + ": image has no pixels");
  if (b.width <= 0 || b.height <= 0) throw InputError(options.name_b + ": image has no pixels");
  if (a.width != b.width || a.height != b.height)
    throw InputError("image sizes differ: " + options.name_a + " is " + std::to_string(a.width) +
                     "x" + std::to_string(a.height) + ", " + options.name_b + " is " +
                     std::to_string(b.width) + "x" + std::to_string(b.height));
  const std::vector<std::string> channels = needed_channels(options);
  check_channels_and_values(a, options.name_a, channels);
  check_channels_and_values(b, options.name_b, channels, &a, options.name_a);
  const std::size_t expected = static_cast<std::size_t>(a.width) * a.height;
  for (const PixelMask& mask : options.masks)
    if (mask.inside.size() != expected)
      throw InputError("mask " + mask.name + " has " + std::to_string(mask.inside.size()) +
                       " entries, expected " + std::to_string(expected) + " (width x height)");
}

std::vector<std::uint8_t> classify_pixels(const Image& a, const Image& b,
                                          const std::vector<PixelMask>& masks) {
  const int w = a.width, h = a.height;
  const std::size_t nca = a.channels.size(), ncb = b.channels.size();
  const auto ca = static_cast<std::size_t>(a.channel_index("A"));
  const auto cb = static_cast<std::size_t>(b.channel_index("A"));
  // First where each pixel is covered (bit 0) and fully covered in both images (bit 1),
  // then interior = fully covered with no neighbour that is not.
  std::vector<std::uint8_t> state(static_cast<std::size_t>(w) * h);
  for_each_band(h, band_rows, [&](int, int y0, int y1) {
    for (std::size_t p = static_cast<std::size_t>(y0) * w; p < static_cast<std::size_t>(y1) * w; ++p) {
      const float aa = a.pixels[p * nca + ca], ab = b.pixels[p * ncb + cb];
      state[p] = static_cast<std::uint8_t>(((aa > 0.0f || ab > 0.0f) ? 1 : 0) |
                                           ((aa == 1.0f && ab == 1.0f) ? 2 : 0));
    }
  });
  std::vector<std::uint8_t> cls(state.size(), 0);
  for_each_band(h, band_rows, [&](int, int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + x;
        if (!(state[p] & 1)) continue;  // background
        bool all_full = true;
        for (int qy = std::max(0, y - 1); qy <= std::min(h - 1, y + 1) && all_full; ++qy)
          for (int qx = std::max(0, x - 1); qx <= std::min(w - 1, x + 1) && all_full; ++qx)
            all_full = (state[static_cast<std::size_t>(qy) * w + qx] & 2) != 0;
        cls[p] = all_full ? 1 : 2;
      }
  });
  for (std::size_t k = masks.size(); k-- > 0;)  // reverse, so the first mask wins
    for (std::size_t p = 0; p < cls.size(); ++p)
      if (masks[k].inside[p]) cls[p] = static_cast<std::uint8_t>(3 + k);
  return cls;
}

namespace {

// 8-bit code value of a linear value, as an 8-bit writer makes it.
float code_value(float linear, bool srgb) {
  const double v = std::clamp(static_cast<double>(linear), 0.0, 1.0);
  return static_cast<float>(std::round(255.0 * (srgb ? srgb_encode(v) : v)));
}

// The two images and the tolerances a comparison works on, after the departures the
// top of compare.h describes; `notes` says which were taken.
struct Domain {
  Image a, b;
  ToleranceSet tolerances;
  CompareOptions options;
  std::string name = "linear";
  std::vector<std::string> notes;
};

Domain comparison_domain(const Image& a, const Image& b, const ToleranceSet& tolerances,
                         const CompareOptions& options) {
  Domain d{a, b, tolerances, options, "linear", {}};
  if (!b.has_channel("A") && a.has_channel("A")) {
    Image with = b;
    const int from = a.channel_index("A");
    std::vector<std::string> names = b.channels;
    names.push_back("A");
    Image out(b.width, b.height, names);
    const std::size_t nb = b.channels.size(), n = names.size();
    for (std::size_t p = 0; p < static_cast<std::size_t>(b.width) * b.height; ++p) {
      for (std::size_t k = 0; k < nb; ++k) out.pixels[p * n + k] = b.pixels[p * nb + k];
      out.pixels[p * n + nb] = a.pixels[p * a.channels.size() + static_cast<std::size_t>(from)];
    }
    out.from_half = b.from_half;
    out.from_half.push_back(false);
    out.quantisation = b.quantisation;
    d.b = std::move(out);
    d.options.components.erase(std::remove(d.options.components.begin(), d.options.components.end(),
                                           Component::coverage),
                               d.options.components.end());
    for (Component c : all_components()) d.tolerances[c].edge = EdgePolicy::ignore;
    d.tolerances.geometry.max_pixels = std::numeric_limits<long>::max();
    d.notes.push_back(options.name_b + " has no alpha: its coverage is taken from " + options.name_a +
                      ", so coverage and edge pixels are not judged");
  }
  const std::string& q = d.b.quantisation;
  if (q != "srgb8" && q != "linear8") return d;
  const bool srgb = q == "srgb8";
  const auto encode = [&](Image& image, bool from_linear) {
    for (int c = 0; c < image.channel_count(); ++c) {
      if (image.channels[static_cast<std::size_t>(c)] == "A") continue;
      for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
          float& v = image.at(x, y, c);
          v = from_linear ? code_value(v, srgb) : static_cast<float>(std::round(255.0 * v));
        }
    }
    image.from_half.assign(image.channels.size(), false);
  };
  encode(d.a, true);
  encode(d.b, false);
  d.name = q;
  for (Component c : all_components()) {
    if (c == Component::coverage) continue;
    Tolerance& t = d.tolerances[c];
    t.fail = t.code_values;
    t.fail_relative = 0.0;
    t.warn = 0.0;
    t.warn_relative = 0.0;
    t.hard_max = std::numeric_limits<double>::infinity();
    t.ulp_max.reset();
  }
  d.notes.push_back(std::string("compared in ") + (srgb ? "sRGB" : "linear") + " 8-bit code values, as " +
                    options.name_b + " was stored: " + options.name_a +
                    " clamped to [0, 1]" + (srgb ? ", sRGB-encoded" : "") +
                    " and rounded; fail beyond " + format_number(tolerances[Component::combined].code_values) +
                    " code value(s)");
  return d;
}

ComparisonResult compare_in_domain(const Image& a, const Image& b, const ToleranceSet& tolerances,
                                   const CompareOptions& options);

}  // namespace

ComparisonResult compare_images(const Image& a, const Image& b, const ToleranceSet& tolerances,
                                const CompareOptions& options) {
  ComparisonResult r;
  const Image* b_with_coverage = &b;
  Domain d;
  if (a.width == b.width && a.height == b.height && a.width > 0 && a.height > 0 &&
      (!b.has_channel("A") || !b.quantisation.empty())) {
    d = comparison_domain(a, b, tolerances, options);
    r = compare_in_domain(d.a, d.b, d.tolerances, d.options);
    r.domain = d.name;
    r.notes = d.notes;
    b_with_coverage = &d.b;  // its A is b's or a's; classification reads nothing else
  } else {
    r = compare_in_domain(a, b, tolerances, options);
  }
  // Attribution in linear values, over the pixels the comparison called interior.
  if (b_with_coverage->has_channel("A")) {
    std::vector<std::uint8_t> interior = classify_pixels(a, *b_with_coverage, {});
    for (std::uint8_t& c : interior) c = c == 1;
    r.attribution = attribute(a, b, interior);
  }
  return r;
}

namespace {

// For a failing component whose judged failing pixels are all edge pixels, the clause
// its reason line ends with: "; all 89 failing pixels are silhouette pixels (the
// interior passes)", or "…: 80 on the silhouette, 9 where the coverage differs".
std::string edge_only_clause(const ComponentResult& r) {
  if (r.verdict != Verdict::fail || r.component == Component::coverage) return "";
  const long failing = r.judged.fail_pixels, edge = r.judged_edge_fail_pixels;
  if (failing <= 0 || edge != failing) return "";
  const long differs = r.judged_edge_fail_coverage_differs, silhouette = edge - differs;
  std::string s = "; all " + std::to_string(failing) + " failing pixel" + (failing == 1 ? " is" : "s are") + " ";
  if (differs == 0) s += std::string("silhouette pixel") + (failing == 1 ? "" : "s");
  else if (silhouette == 0) s += "where the two images' coverage differs";
  else s += "edge pixels: " + std::to_string(silhouette) + " on the silhouette, " + std::to_string(differs) +
            " where the coverage differs";
  return s + " (the interior passes)";
}

ComparisonResult compare_in_domain(const Image& a, const Image& b, const ToleranceSet& tolerances,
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
  std::vector<ComponentResult> measured = measure_components(a, b, setups, classes, options.masks);
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const Component c = options.components[i];
    ComponentResult cr = std::move(measured[i]);
    const VerdictDecision d = decide_verdict(c, cr.judged, tolerances[c], cr.half,
                                             result.geometry, tolerances.geometry);
    cr.verdict = d.verdict;
    cr.decided_by = d.decided_by;
    cr.reason = d.reason + edge_only_clause(cr);
    result.verdict = std::max(result.verdict, cr.verdict);
    result.components.push_back(std::move(cr));
  }
  return result;
}

}  // namespace

ComparisonResult compare_files(const std::string& path_a, const std::string& path_b,
                               const ToleranceSet& tolerances, CompareOptions options) {
  const Image a = read_image(path_a);
  const Image b = read_image(path_b);
  options.name_a = path_a;
  options.name_b = path_b;
  return compare_images(a, b, tolerances, options);
}

}  // namespace adsx
