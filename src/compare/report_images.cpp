// Images of a report: thumbnails, heat maps and difference EXRs. The heat maps' colours
// come from OpenImageIO (color_map, through the plugin of image/oiio_plugin.h); files
// are written through image/image.h so every write is atomic.

#include "compare/report.h"

#include "compare/oiio_check.h"

#include "core/error.h"

#include "image/oiio_plugin.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace adsx {

namespace fs = std::filesystem;

namespace {

// The component's channels of `image`, contiguous and in the component's order.
std::vector<float> component_pixels(const Image& image, Component component) {
  const std::vector<std::string>& names = component_channels(component);
  const std::size_t n = names.size(), nc = image.channels.size();
  std::vector<float> data(static_cast<std::size_t>(image.width) * image.height * n);
  std::vector<std::size_t> index;
  for (const std::string& ch : names) index.push_back(static_cast<std::size_t>(image.channel_index(ch)));
  for (std::size_t p = 0, k = 0; p < data.size() / n; ++p)
    for (std::size_t c = 0; c < n; ++c) data[k++] = image.pixels[p * nc + index[c]];
  return data;
}

// Per pixel, the largest |a - b| over the component's channels; `largest` its maximum.
// A picture's values, read in place: the judged numbers come from compare_images and
// its OpenImageIO cross-check, and copying both images per component into OpenImageIO
// buffers cost most of a unit's report.
std::vector<float> max_abs(const Image& a, const Image& b, Component component, double& largest) {
  const std::vector<std::string>& names = component_channels(component);
  std::vector<std::size_t> in_a, in_b;
  for (const std::string& ch : names) {
    in_a.push_back(static_cast<std::size_t>(a.channel_index(ch)));
    in_b.push_back(static_cast<std::size_t>(b.channel_index(ch)));
  }
  const std::size_t na = a.channels.size(), nb = b.channels.size();
  std::vector<float> out(static_cast<std::size_t>(a.width) * a.height);
  largest = 0.0;
  for (std::size_t p = 0; p < out.size(); ++p) {
    float m = 0.0f;
    for (std::size_t c = 0; c < names.size(); ++c)
      m = std::max(m, std::fabs(a.pixels[p * na + in_a[c]] - b.pixels[p * nb + in_b[c]]));
    out[p] = m;
    largest = std::max(largest, static_cast<double>(m));
  }
  return out;
}

// OpenImageIO's "inferno" at 1025 evenly spaced values, asked once; between them a heat
// map interpolates linearly, as OpenImageIO does between its own knots: measured within
// 1.2e-7 of its mapping over 2^20 + 1 values (OIIO 2.4.7), at a fraction of the cost of
// a pass through an ImageBuf per map.
class HeatColours {
 public:
  static const HeatColours& get() {
    static const HeatColours colours;
    return colours;
  }
  // The colour of `v` in [0, 1] (clamped) into rgb[0..2].
  void colour(float v, float* rgb) const {
    const float t = std::clamp(v, 0.0f, 1.0f) * static_cast<float>(steps);
    const int k = std::min(static_cast<int>(t), steps - 1);
    const float f = t - static_cast<float>(k);
    for (int c = 0; c < 3; ++c) rgb[c] = table_[3 * k + c] + f * (table_[3 * (k + 1) + c] - table_[3 * k + c]);
  }

 private:
  static constexpr int steps = 1024;
  HeatColours() : table_(3 * (steps + 1)) {
    std::vector<float> values(steps + 1);
    for (int k = 0; k <= steps; ++k) values[static_cast<std::size_t>(k)] = static_cast<float>(k) / steps;
    if (const char* error = oiio_plugin().colour_map(values.data(), steps + 1, 1, "inferno", table_.data()))
      throw InputError(std::string("colour map failed: ") + error);
  }
  std::vector<float> table_;
};

// Writes the heat map of `component`; returns its scale (the error mapped to 1).
double write_heat_map(const Image& a, const Image& b, Component component,
                      const std::string& path) {
  double largest = 0.0;
  const std::vector<float> difference = max_abs(a, b, component, largest);
  const double scale = largest > 0.0 ? largest : 1.0;  // equal images: all black
  const HeatColours& colours = HeatColours::get();
  Image heat(a.width, a.height, {"R", "G", "B"});
  for (std::size_t p = 0; p < difference.size(); ++p)
    colours.colour(static_cast<float>(difference[p] / scale), &heat.pixels[3 * p]);
  write_png_encoded(heat, path);  // the colour map's values are sRGB already
  return scale;
}

void write_thumbnail(const Image& image, Component component, const std::string& path) {
  const std::vector<std::string>& ch = component_channels(component);
  // A report's working images: written fast.
  if (ch.size() == 1) write_png_preview(image, path, 1.0, ch[0], ch[0], ch[0], true);
  else write_png_preview(image, path, 1.0, ch[0], ch[1], ch[2], true);
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError(dir + ": cannot create directory");
}

// B as linear light for its pictures: an 8-bit sRGB image holds code/255 values (compare
// judges it in code values), which shown as linear would be sRGB-encoded twice, and
// whose difference from A would mix encodings.
Image linear_for_pictures(const Image& image) {
  Image linear = image;
  const std::size_t n = image.channels.size();
  for (std::size_t c = 0; c < n; ++c) {
    if (image.channels[c] == "A") continue;  // coverage is not light
    for (std::size_t p = c; p < linear.pixels.size(); p += n)
      linear.pixels[p] = static_cast<float>(srgb_decode(linear.pixels[p]));
  }
  return linear;
}

}  // namespace

std::vector<float> max_abs_difference(const Image& a, const Image& b, Component component) {
  double largest = 0.0;
  return max_abs(a, b, component, largest);
}

void write_report_images(const Image& a, const Image& b_as_read, ComparisonRecord& record,
                         const std::string& dir, const std::string& prefix, SharedFiles* shared_a) {
  make_directory(dir);
  const bool srgb8 = b_as_read.quantisation == "srgb8";
  const Image linear = srgb8 ? linear_for_pictures(b_as_read) : Image{};
  const Image& b = srgb8 ? linear : b_as_read;
  record.images.clear();
  for (const ComponentResult& cr : record.result.components) {
    const std::string name = prefix + component_name(cr.component);
    const std::string base = (fs::path(dir) / name).string();
    ComponentImages img;
    img.component = cr.component;
    img.a_png = base + ".a.png";
    img.b_png = base + ".b.png";
    img.diff_png = base + ".diff.png";
    const auto write_a = [&](const std::string& path) { write_thumbnail(a, cr.component, path); };
    if (shared_a) shared_a->make(name + ".a.png", img.a_png, write_a);
    else write_a(img.a_png);
    write_thumbnail(b, cr.component, img.b_png);
    img.diff_scale = write_heat_map(a, b, cr.component, img.diff_png);
    record.images.push_back(img);
  }
}

std::vector<std::string> write_difference_images(const Image& a, const Image& b,
                                                 const ComparisonResult& result,
                                                 const std::string& dir) {
  make_directory(dir);
  std::vector<std::string> written;
  for (const ComponentResult& cr : result.components) {
    const std::string base = (fs::path(dir) / component_name(cr.component)).string();
    Image diff(a.width, a.height, cr.channels);
    for (std::size_t c = 0; c < cr.channels.size(); ++c) {
      const int ia = a.channel_index(cr.channels[c]), ib = b.channel_index(cr.channels[c]);
      for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
          diff.at(x, y, static_cast<int>(c)) = a.at(x, y, ia) - b.at(x, y, ib);
    }
    write_exr(diff, base + ".diff.exr");
    write_heat_map(a, b, cr.component, base + ".heat.png");
    written.push_back(base + ".diff.exr");
    written.push_back(base + ".heat.png");
  }
  return written;
}

// OpenImageIO's compare, for compare/oiio_check.h.
OiioCompareNumbers oiio_compare(const Image& a, const Image& b, Component component,
                                const Tolerance& t) {
  const double thresholds[4] = {t.fail, t.warn, t.fail_relative, t.warn_relative};
  AdsxOiioCompare r{};
  if (const char* error = oiio_plugin().compare(
          component_pixels(a, component).data(), component_pixels(b, component).data(), a.width,
          a.height, static_cast<int>(component_channels(component).size()), thresholds, &r))
    throw InputError(std::string("OpenImageIO compare of ") + component_name(component) + ": " + error);
  return OiioCompareNumbers{r.mean, r.rms, r.max_error, r.max_x, r.max_y, r.warn_pixels, r.fail_pixels};
}

}  // namespace adsx
