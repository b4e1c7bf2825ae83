// Images of a report: thumbnails, heat maps and difference EXRs. The per-pixel
// differences come from OpenImageIO (absdiff, maxchan, computePixelStats, color_map,
// through the plugin of image/oiio_plugin.h); files are written through image/image.h so
// every write is atomic.

#include "compare/report.h"

#include "compare/oiio_check.h"

#include "core/error.h"

#include "image/oiio_plugin.h"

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
std::vector<float> max_abs(const Image& a, const Image& b, Component component, double& largest) {
  const int n = static_cast<int>(component_channels(component).size());
  std::vector<float> out(static_cast<std::size_t>(a.width) * a.height);
  if (const char* error = oiio_plugin().max_abs_difference(
          component_pixels(a, component).data(), component_pixels(b, component).data(), a.width,
          a.height, n, out.data(), &largest))
    throw InputError(std::string("difference of ") + component_name(component) + ": " + error);
  return out;
}

// Writes the heat map of `component`; returns its scale (the error mapped to 1).
double write_heat_map(const Image& a, const Image& b, Component component,
                      const std::string& path) {
  double largest = 0.0;
  std::vector<float> normalised = max_abs(a, b, component, largest);
  const double scale = largest > 0.0 ? largest : 1.0;  // equal images: all black
  for (float& v : normalised) v *= static_cast<float>(1.0 / scale);
  Image heat(a.width, a.height, {"R", "G", "B"});
  if (const char* error =
          oiio_plugin().colour_map(normalised.data(), a.width, a.height, "inferno", heat.pixels.data()))
    throw InputError(path + ": colour map failed: " + error);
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
  if (image.quantisation != "srgb8") return image;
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
                         const std::string& dir, const std::string& prefix) {
  make_directory(dir);
  const Image b = linear_for_pictures(b_as_read);
  record.images.clear();
  for (const ComponentResult& cr : record.result.components) {
    const std::string base = (fs::path(dir) / (prefix + component_name(cr.component))).string();
    ComponentImages img;
    img.component = cr.component;
    img.a_png = base + ".a.png";
    img.b_png = base + ".b.png";
    img.diff_png = base + ".diff.png";
    write_thumbnail(a, cr.component, img.a_png);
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
