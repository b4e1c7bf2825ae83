#pragma once
// The canonical image (docs/conventions.md): one single-part OpenEXR file, 32-bit float, linear,
// row 0 at the top, channels looked up by name, never by position.
//   R G B                 combined = ambient + diffuse + specular
//   A                     coverage: fraction of the pixel's samples that hit an object
//   ambient.R/G/B, diffuse.R/G/B, specular.R/G/B   the three terms
//   N.X/Y/Z, Z, id        optional: world normal, camera-space depth, object index
// An Image owns its pixels (interleaved float32, channel-major within a pixel). I/O
// failures throw InputError with the path and the reason in one line. Canonical images
// go through OpenEXR and previews through libpng, linked directly; OpenImageIO, whose
// 260 shared libraries cost ~0.2 s to load, is a plugin loaded only by what needs it
// (image/oiio_plugin.h). This header exposes none of them.

#include "core/files.h"

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <utility>
#include <vector>

namespace adsx {

// A fixed-size float array that starts as zeros. Large buffers (>= 2 MiB) are their own
// anonymous mapping marked for transparent huge pages: the kernel zeroes pages only when
// first touched, so the render threads fault in their own tiles, and one 2 MiB fault
// replaces 512 small ones (docs/performance-log.md has what that saves). Small buffers come
// from calloc.
// The mapping of the last large buffer released (up to 128 MiB) is kept, not returned
// to the kernel, for the next for_overwrite of the same size.
class PixelBuffer {
 public:
  PixelBuffer() = default;
  explicit PixelBuffer(std::size_t n) : data_(allocate(n)), size_(n) {}
  // n floats for a writer that stores every one of them (the renderer): the kept
  // mapping when it has this size, its values whatever the released buffer held, and
  // *zeroed = false; else a new buffer of zeros and *zeroed = true. The renderer
  // then need not store what is already zero, and on reuse the kernel zeroes no pages.
  static PixelBuffer for_overwrite(std::size_t n, bool* zeroed);
  PixelBuffer(const PixelBuffer& o) : data_(allocate(o.size_)), size_(o.size_) {
    if (size_ > 0) std::memcpy(data_, o.data_, size_ * sizeof(float));
  }
  PixelBuffer(PixelBuffer&& o) noexcept
      : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)) {}
  PixelBuffer& operator=(PixelBuffer o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    return *this;
  }
  ~PixelBuffer() { release(data_, size_); }

  float* data() { return data_; }
  const float* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  float& operator[](std::size_t i) { return data_[i]; }
  const float& operator[](std::size_t i) const { return data_[i]; }
  float* begin() { return data_; }
  float* end() { return data_ + size_; }
  const float* begin() const { return data_; }
  const float* end() const { return data_ + size_; }

 private:
  PixelBuffer(float* data, std::size_t n) : data_(data), size_(n) {}
  static float* allocate(std::size_t n);  // zeros; throws std::bad_alloc
  static void release(float* data, std::size_t n) noexcept;
  float* data_ = nullptr;
  std::size_t size_ = 0;
};

// Channel names of the canonical image, in the order adsx writes them.
const std::vector<std::string>& canonical_channels();        // R G B A + the terms
const std::vector<std::string>& canonical_optional_channels();  // N.X N.Y N.Z Z id

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;
  PixelBuffer pixels;  // (y * width + x) * channels.size() + c; zeros when created
  // Per channel: true when the file it was read from stored the channel as half.
  std::vector<bool> from_half;
  // How the colour values were quantised before adsx got them: "" (float data),
  // "srgb8" (8-bit code values through the sRGB transfer function, read as code/255) or
  // "linear8" (8-bit code values of linear values). The canonical EXR keeps it in its
  // header ("adsx:quantisation"), and compare judges such an image in code values
  // (docs/comparing.md, "8-bit images").
  std::string quantisation;
  // The meshes the image's renderer drew, as scene/scene.h's tessellation_key ("96x48;"
  // per object, "analytic;" for an analytic torus), when it drew a tessellated copy of
  // its scene: the diagnosis renders its hypotheses on those very meshes. "" when
  // unknown. Kept in the canonical EXR's header ("adsx:tessellation").
  std::string tessellation;

  Image() = default;
  Image(int w, int h, std::vector<std::string> names);
  // With these pixels, which must hold w · h · names.size() floats (std::logic_error).
  Image(int w, int h, std::vector<std::string> names, PixelBuffer pixels);

  int channel_count() const { return static_cast<int>(channels.size()); }
  int channel_index(const std::string& name) const;  // -1 when absent
  bool has_channel(const std::string& name) const { return channel_index(name) >= 0; }
  float& at(int x, int y, int c) {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels.size() + c];
  }
  float at(int x, int y, int c) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels.size() + c];
  }
  bool any_half() const;
};

// Reads an OpenEXR file (first part) as float, whatever its name; any other format is an
// InputError, and so is a header claiming more samples than a file of its size can hold
// (16 M, plus 1024 per byte of file), before anything that size is allocated. Channels
// come in canonical order (canonical_channels, then the optional ones), then the others
// sorted by name.
Image read_image(const std::string& path);

// The same for the formats a user's renderer may write (PNG, TIFF, PFM, Radiance HDR, EXR
// of any layout, told by their first bytes; anything else is an InputError), through
// OpenImageIO, the first subimage as float; its size and channel count are checked before anything is
// allocated. `stored_8bit`, when given, is set to whether every channel was stored as
// 8-bit unsigned integers (read as code/255).
Image read_any_image(const std::string& path, bool* stored_8bit = nullptr);

// What compare takes as B: an OpenEXR as read_image reads it; any other format that
// read_any_image reads is a renderer's picture: its R G B the combined term, its A (when it
// has one) the coverage, other channels dropped. A picture stored in 8 bits records its
// quantisation, sRGB-encoded unless `srgb_8bit` is false. Non-finite values are left
// for compare, which refuses them with what they coincide with in the reference.
Image read_comparable_image(const std::string& path, bool srgb_8bit = true);

// rle is the fast choice for working images (a 1024² canonical image in ~0.05 s, about
// 2× the size of zip); zip is for stored goldens (smallest, ~0.6 s at 1024²); zip_fast
// is zip at zlib level 1, for the suite's unit images (its compression ~1.4× faster than
// zip's at 1024², files ~2% larger; readers see plain zip).
enum class ExrCompression { none, zip, piz, rle, zip_fast };

// Writes a single-part float32 EXR, atomically (core/files.h): a reader never sees
// half a file and a killed writer leaves the old file intact. Throws InputError when the
// path is unwritable.
void write_exr(const Image& image, const std::string& path,
               ExrCompression compression = ExrCompression::zip, const BeforeRename& before_rename = nullptr);

// An 8-bit sRGB PNG of three channels (default R,G,B), multiplied by `exposure`,
// clamped to [0,1], encoded with the exact sRGB transfer function. Pixels with zero
// coverage (A) are written transparent when the image has an A channel.
// `fast` is for working images such as a report's: each row Sub-filtered and zlib's RLE
// strategy at level 1, a fraction of the default's compression time (files about as
// large); otherwise libpng's simplified writer at its defaults.
void write_png_preview(const Image& image, const std::string& path, double exposure = 1.0,
                       const std::string& red = "R", const std::string& green = "G",
                       const std::string& blue = "B", bool fast = false);

// An 8-bit PNG of R, G, B whose values are already sRGB-encoded in [0,1] (clamped),
// each written as round(255 · v): a colour map's own bytes, with no trip through linear.
// Written fast (a working image, see write_png_preview).
void write_png_encoded(const Image& image, const std::string& path);

// The linear→sRGB transfer function (IEC 61966-2-1), for one value in [0,1], and back.
double srgb_encode(double linear);
double srgb_decode(double encoded);
// lround(255 · srgb_encode(linear)) exactly, without a pow: a search of the 255 code
// thresholds, found once by bisection on that very expression.
unsigned char srgb_code(double linear);

// Writes bytes to `path` atomically (core/files.h).
void write_file_atomic(const std::string& path, const std::string& bytes,
                       const BeforeRename& before_rename = nullptr);

// Versions of the image libraries: OpenEXR reads and writes canonical images, e.g.
// "3.1.5"; OpenImageIO (loaded on first use, see image/oiio_plugin.h) does the rest, e.g.
// "2.4.7".
std::string openexr_version();
std::string oiio_version();
// The file the OpenImageIO plugin was loaded from (loading it if need be).
std::string oiio_plugin_path();

}  // namespace adsx
