// Images of a report: thumbnails, heat maps and difference EXRs. The per-pixel
// differences come from OpenImageIO (absdiff, maxchan, computePixelStats, color_map);
// files are written through image/image.h so every write is atomic.

#include "compare/report.h"

#include "compare/oiio_check.h"

#include "core/error.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <filesystem>

namespace adsx {

namespace fs = std::filesystem;

namespace {

// The component's channels of `image` as an OIIO buffer (a copy, channel order fixed).
OIIO::ImageBuf component_buffer(const Image& image, Component component) {
  const std::vector<std::string>& names = component_channels(component);
  const int n = static_cast<int>(names.size());
  OIIO::ImageSpec spec(image.width, image.height, n, OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  OIIO::ImageBuf buf(spec);
  std::vector<float> data(static_cast<std::size_t>(image.width) * image.height * n);
  std::vector<int> index;
  for (const std::string& ch : names) index.push_back(image.channel_index(ch));
  std::size_t k = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < n; ++c) data[k++] = image.at(x, y, index[static_cast<std::size_t>(c)]);
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, data.data());
  return buf;
}

OIIO::ImageBuf max_abs_buffer(const Image& a, const Image& b, Component component) {
  const OIIO::ImageBuf diff =
      OIIO::ImageBufAlgo::absdiff(component_buffer(a, component), component_buffer(b, component));
  if (diff.has_error()) throw InputError("absdiff failed: " + diff.geterror());
  return OIIO::ImageBufAlgo::maxchan(diff);
}

// Inverse of srgb_encode, so that write_png_preview reproduces the colour map's bytes.
double srgb_decode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

// Writes the heat map of `component`; returns its scale (the error mapped to 1).
double write_heat_map(const Image& a, const Image& b, Component component,
                      const std::string& path) {
  OIIO::ImageBuf maxabs = max_abs_buffer(a, b, component);
  const auto stats = OIIO::ImageBufAlgo::computePixelStats(maxabs);
  const double largest = stats.max.empty() ? 0.0 : stats.max[0];
  const double scale = largest > 0.0 ? largest : 1.0;  // equal images: all black
  const OIIO::ImageBuf normalised = OIIO::ImageBufAlgo::mul(maxabs, static_cast<float>(1.0 / scale));
  const OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(normalised, 0, "inferno");
  if (mapped.has_error()) throw InputError(path + ": colour map failed: " + mapped.geterror());
  Image heat(a.width, a.height, {"R", "G", "B"});
  mapped.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, heat.pixels.data());
  for (float& v : heat.pixels) v = static_cast<float>(srgb_decode(std::clamp(v, 0.0f, 1.0f)));
  write_png_preview(heat, path);
  return scale;
}

void write_thumbnail(const Image& image, Component component, const std::string& path) {
  const std::vector<std::string>& ch = component_channels(component);
  if (ch.size() == 1) write_png_preview(image, path, 1.0, ch[0], ch[0], ch[0]);
  else write_png_preview(image, path, 1.0, ch[0], ch[1], ch[2]);
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError(dir + ": cannot create directory");
}

}  // namespace

std::vector<float> max_abs_difference(const Image& a, const Image& b, Component component) {
  const OIIO::ImageBuf maxabs = max_abs_buffer(a, b, component);
  std::vector<float> out(static_cast<std::size_t>(a.width) * a.height);
  maxabs.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.data());
  return out;
}

void write_report_images(const Image& a, const Image& b, ComparisonRecord& record,
                         const std::string& dir, const std::string& prefix) {
  make_directory(dir);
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
  const auto cr = OIIO::ImageBufAlgo::compare(
      component_buffer(a, component), component_buffer(b, component), static_cast<float>(t.fail),
      static_cast<float>(t.warn), static_cast<float>(t.fail_relative),
      static_cast<float>(t.warn_relative));
  OiioCompareNumbers n;
  n.mean = cr.meanerror;
  n.rms = cr.rms_error;
  n.max_error = cr.maxerror;
  n.max_x = cr.maxx;
  n.max_y = cr.maxy;
  n.warn_pixels = static_cast<long>(cr.nwarn);
  n.fail_pixels = static_cast<long>(cr.nfail);
  return n;
}

}  // namespace adsx
