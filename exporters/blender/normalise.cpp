// Blender multilayer EXR → canonical image (normalise.h).

#include "exporters/blender/normalise.h"

#include "core/error.h"

#include <cmath>

namespace adsx {

namespace {

const char* const kLayer = "ViewLayer.";

int required_channel(const Image& image, const std::string& name) {
  const int c = image.channel_index(kLayer + name);
  if (c < 0) throw ExternalError("bad output: Blender image has no channel " + std::string(kLayer) + name);
  return c;
}

void check_size(const Image& image, int width, int height, int n) {
  if (image.width != width * n || image.height != height * n)
    throw ExternalError("bad output: Blender image is " + std::to_string(image.width) + "x" +
                        std::to_string(image.height) + ", expected " + std::to_string(width * n) +
                        "x" + std::to_string(height * n));
}

// Mean of channel c over the n×n block of canonical pixel (x, y), summed in a fixed order.
float block_mean(const Image& image, int x, int y, int n, int c) {
  double sum = 0.0;
  for (int dy = 0; dy < n; ++dy)
    for (int dx = 0; dx < n; ++dx) sum += image.at(x * n + dx, y * n + dy, c);
  const double mean = sum / (n * n);
  if (!std::isfinite(mean))
    throw ExternalError("bad output: non-finite value at pixel (" + std::to_string(x) + ", " +
                        std::to_string(y) + ")");
  return static_cast<float>(mean);
}

}  // namespace

const std::vector<std::string>& blender_aov_names() {
  static const std::vector<std::string> names = {"adsx_ambient", "adsx_diffuse", "adsx_specular"};
  return names;
}

Image canonical_from_blender_shader(const Image& blender, int width, int height, int n) {
  check_size(blender, width, height, n);
  // Canonical channel k reads Blender channel sources[k].
  std::vector<int> sources;
  for (const char* c : {"R", "G", "B", "A"}) sources.push_back(required_channel(blender, std::string("Combined.") + c));
  for (const std::string& aov : blender_aov_names())
    for (const char* c : {".R", ".G", ".B"}) sources.push_back(required_channel(blender, aov + c));
  Image out(width, height, canonical_channels());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (std::size_t k = 0; k < sources.size(); ++k)
        out.at(x, y, static_cast<int>(k)) = block_mean(blender, x, y, n, sources[k]);
  return out;
}

Image canonical_from_blender_physical(const std::vector<Image>& per_light, int width, int height, int n) {
  if (per_light.empty()) throw ExternalError("bad output: no physical-mode render");
  Image out(width, height, canonical_channels());
  const int a_out = out.channel_index("A");
  const int first_diffuse = out.channel_index("diffuse.R");
  const int first_specular = out.channel_index("specular.R");
  const char* rgb[] = {"R", "G", "B"};
  for (std::size_t i = 0; i < per_light.size(); ++i) {
    const Image& img = per_light[i];
    check_size(img, width, height, n);
    for (int k = 0; k < 3; ++k) {
      const int dir = required_channel(img, std::string("DiffDir.") + rgb[k]);
      const int col = required_channel(img, std::string("DiffCol.") + rgb[k]);
      const int gdir = required_channel(img, std::string("GlossDir.") + rgb[k]);
      const int gcol = required_channel(img, std::string("GlossCol.") + rgb[k]);
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          double diffuse = 0.0, specular = 0.0;
          for (int dy = 0; dy < n; ++dy)
            for (int dx = 0; dx < n; ++dx) {
              const int bx = x * n + dx, by = y * n + dy;
              diffuse += static_cast<double>(img.at(bx, by, dir)) * img.at(bx, by, col);
              specular += static_cast<double>(img.at(bx, by, gdir)) * img.at(bx, by, gcol);
            }
          out.at(x, y, first_diffuse + k) += static_cast<float>(diffuse / (n * n));
          out.at(x, y, first_specular + k) += static_cast<float>(specular / (n * n));
        }
    }
  }
  const int coverage = required_channel(per_light.front(), "Combined.A");
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      out.at(x, y, a_out) = block_mean(per_light.front(), x, y, n, coverage);
      for (int k = 0; k < 3; ++k) {
        const float sum = out.at(x, y, first_diffuse + k) + out.at(x, y, first_specular + k);
        if (!std::isfinite(sum)) throw ExternalError("bad output: non-finite physical-mode value");
        out.at(x, y, k) = sum;
      }
    }
  return out;
}

}  // namespace adsx
