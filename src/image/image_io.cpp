#include "core/error.h"
#include "image/image.h"

#include "image/non_finite.h"
#include "image/oiio_plugin.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/OpenEXRConfig.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <sys/mman.h>
#include <thread>

namespace adsx {

namespace {
// From this size a buffer gets its own mapping: one huge page.
constexpr std::size_t huge_page_bytes = std::size_t(2) << 20;
bool own_mapping(std::size_t n) { return n * sizeof(float) >= huge_page_bytes; }

// The one released mapping kept for PixelBuffer::for_overwrite. A 1024² canonical
// image is 54 MB; larger ones go back to the kernel rather than sit idle.
constexpr std::size_t spare_limit_bytes = std::size_t(128) << 20;
struct SpareMapping {
  std::mutex mutex;
  float* data = nullptr;
  std::size_t n = 0;
};
// Never destroyed: buffers may be released during static destruction.
SpareMapping& spare() {
  static SpareMapping* const s = new SpareMapping;
  return *s;
}
}  // namespace

PixelBuffer PixelBuffer::for_overwrite(std::size_t n, bool* zeroed) {
  if (own_mapping(n)) {
    SpareMapping& s = spare();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (s.data && s.n == n) {
      *zeroed = false;
      return PixelBuffer(std::exchange(s.data, nullptr), std::exchange(s.n, 0));
    }
  }
  *zeroed = true;
  return PixelBuffer(n);
}

float* PixelBuffer::allocate(std::size_t n) {
  if (n == 0) return nullptr;
  if (n > SIZE_MAX / sizeof(float)) throw std::bad_alloc();
  if (own_mapping(n)) {
    void* p = mmap(nullptr, n * sizeof(float), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, n * sizeof(float), MADV_HUGEPAGE);  // advice only: failure is harmless
    return static_cast<float*>(p);
  }
  void* p = std::calloc(n, sizeof(float));
  if (!p) throw std::bad_alloc();
  return static_cast<float*>(p);
}

void PixelBuffer::release(float* data, std::size_t n) noexcept {
  if (!data) return;
  if (!own_mapping(n)) {
    std::free(data);
    return;
  }
  if (n * sizeof(float) <= spare_limit_bytes) {  // kept; the older one goes
    SpareMapping& s = spare();
    const std::lock_guard<std::mutex> lock(s.mutex);
    std::swap(data, s.data);
    std::swap(n, s.n);
  }
  if (data) munmap(data, n * sizeof(float));
}

namespace fs = std::filesystem;

const std::vector<std::string>& canonical_channels() {
  static const std::vector<std::string> names = {
      "R", "G", "B", "A", "ambient.R", "ambient.G", "ambient.B", "diffuse.R", "diffuse.G",
      "diffuse.B", "specular.R", "specular.G", "specular.B"};
  return names;
}

const std::vector<std::string>& canonical_optional_channels() {
  static const std::vector<std::string> names = {"N.X", "N.Y", "N.Z", "Z", "id"};
  return names;
}

Image::Image(int w, int h, std::vector<std::string> names)
    : width(w), height(h), channels(std::move(names)),
      pixels(static_cast<std::size_t>(w) * h * channels.size()),
      from_half(channels.size(), false) {}

Image::Image(int w, int h, std::vector<std::string> names, PixelBuffer buffer)
    : width(w), height(h), channels(std::move(names)), pixels(std::move(buffer)),
      from_half(channels.size(), false) {
  if (pixels.size() != static_cast<std::size_t>(w) * h * channels.size())
    throw std::logic_error("Image: the pixel buffer does not fit " + std::to_string(w) + "x" +
                           std::to_string(h) + "x" + std::to_string(channels.size()));
}

int Image::channel_index(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  return -1;
}

bool Image::any_half() const {
  return std::any_of(from_half.begin(), from_half.end(), [](bool b) { return b; });
}

namespace {

// The canonical EXR's header attribute for Image::quantisation.
const char* const quantisation_attribute = "adsx:quantisation";
// And for Image::tessellation.
const char* const tessellation_attribute = "adsx:tessellation";

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void check_output_directory(const std::string& path) {
  const fs::path p(path);
  if (path.empty()) throw InputError("output path is empty");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw InputError(path + ": is a directory, expected a file");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir, ec))
    throw InputError(path + ": directory " + dir.string() + " does not exist");
}

// The most samples a file of `file_size` bytes can plausibly decode to. No compression
// OpenEXR or PNG uses gets more than deflate's ~1032:1, i.e. ~516 half or ~258 float
// samples per byte of file; 1024 per byte leaves a margin of 2-4x, and 16 M samples are
// allowed to any file (a 1024² canonical image has 13.6 M). A header that claims more is
// lying, and allocating what it claims is how a 1 KB file costs gigabytes
// (tests/fuzz/findings).
std::uint64_t plausible_samples(std::uint64_t file_size) {
  return (std::uint64_t{1} << 24) + 1024 * file_size;
}

void check_plausible(const std::string& path, std::int64_t width, std::int64_t height,
                     std::int64_t channels) {
  if (width <= 0 || height <= 0 || channels <= 0) throw InputError(path + ": image has no pixels");
  std::error_code ec;
  const auto file_size = static_cast<std::uint64_t>(fs::file_size(path, ec));
  const long double samples = static_cast<long double>(width) * height * channels;
  if (width > INT32_MAX || height > INT32_MAX ||
      samples > static_cast<long double>(plausible_samples(file_size)))
    throw InputError(path + ": header claims " + std::to_string(width) + "x" +
                     std::to_string(height) + "x" + std::to_string(channels) +
                     " samples, more than a " + std::to_string(file_size) +
                     "-byte file can hold");
}

// Little-endian integers of an EXR header.
std::int32_t exr_int(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
  return static_cast<std::int32_t>(v);
}

// What the first header says about the pixels, read by check_exr_header.
struct ExrHeaderFacts {
  bool has_channels = false, has_data_window = false, has_compression = false;
  int channel_count = 0;
  std::int64_t width = 0, height = 0;
  std::int64_t tile_width = 0, tile_height = 0;  // 0 for scanline files
};

// The types whose values OpenEXR parses by their own structure rather than by the size
// the header gives: a value that does not end where its size says moves OpenEXR's reading
// of the rest of the header (and adsx's walk would no longer see what OpenEXR reads).
bool exr_structured_type(const std::string& type) {
  return type == "chlist" || type == "stringvector" || type == "preview";
}

// Checks the attributes whose values decide what OpenEXR allocates: the channel list,
// the data window and the tile size, and the structured types of every header (facts of
// a header read_image does not read go to a scratch ExrHeaderFacts). `bad` throws.
template <class Bad>
void read_exr_fact(const std::string& name, const std::string& type, const std::string& value,
                   ExrHeaderFacts& facts, const Bad& bad) {
  if (type == "chlist") {
    if (name == "channels") facts.has_channels = true;
    int channels = 0;
    std::size_t at = 0;
    while (at < value.size() && value[at] != '\0') {
      const std::size_t end = value.find('\0', at);
      if (end == std::string::npos || end + 17 > value.size()) bad("truncated channel list");
      const std::int32_t pixel_type = exr_int(value, end + 1);
      const std::int32_t x_sampling = exr_int(value, end + 9), y_sampling = exr_int(value, end + 13);
      if (pixel_type < 0 || pixel_type > 2) bad("channel '" + value.substr(at, end - at) + "' has pixel type " + std::to_string(pixel_type));
      if (x_sampling != 1 || y_sampling != 1)
        bad("channel '" + value.substr(at, end - at) + "' is subsampled (" + std::to_string(x_sampling) + "x" + std::to_string(y_sampling) + "), which adsx does not read");
      ++channels;
      at = end + 17;
    }
    if (name == "channels") facts.channel_count = channels;
    // OpenEXR reads up to the terminating empty name, wherever that is.
    if (at + 1 != value.size()) bad("channel list does not end where its size says");
  } else if (name == "dataWindow" && type == "box2i" && value.size() == 16) {
    facts.has_data_window = true;
    facts.width = std::int64_t{exr_int(value, 8)} - exr_int(value, 0) + 1;
    facts.height = std::int64_t{exr_int(value, 12)} - exr_int(value, 4) + 1;
    if (facts.width <= 0 || facts.height <= 0) bad("empty data window");
  } else if (name == "tiles" && type == "tiledesc" && value.size() == 9) {
    facts.tile_width = exr_int(value, 0);
    facts.tile_height = exr_int(value, 4);
    if (facts.tile_width <= 0 || facts.tile_height <= 0) bad("tile size is not positive");
  } else if (name == "compression" && type == "compression") {
    facts.has_compression = true;
  }
  // Types whose contents tell OpenEXR how much to allocate.
  if (type == "stringvector") {
    for (std::size_t at = 0; at < value.size();) {
      const std::int64_t length = at + 4 <= value.size() ? exr_int(value, at) : -1;
      if (length < 0 || static_cast<std::uint64_t>(length) > value.size() - at - 4)
        bad("attribute '" + name + "' holds a string longer than the attribute");
      at += 4 + static_cast<std::size_t>(length);
    }
  } else if (type == "preview") {
    const std::int64_t w = value.size() >= 8 ? exr_int(value, 0) : -1;
    const std::int64_t h = value.size() >= 8 ? exr_int(value, 4) : -1;
    if (w < 0 || h < 0 || 8 + 4 * static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) != value.size())
      bad("attribute '" + name + "' is a preview whose size does not match its pixels");
  }
}

// The size of a fixed-size OpenEXR attribute type, or -1 for the variable ones.
int exr_fixed_size(const std::string& type) {
  static const std::pair<const char*, int> sizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"v2i", 8},        {"v2f", 8},           {"v2d", 16},
      {"v3i", 12},   {"v3f", 12},   {"v3d", 24},       {"int", 4},           {"float", 4},
      {"double", 8}, {"m33f", 36},  {"m33d", 72},      {"m44f", 64},         {"m44d", 128},
      {"compression", 1}, {"lineOrder", 1}, {"envmap", 1}, {"deepImageState", 1},
      {"chromaticities", 32}, {"keycode", 28}, {"timecode", 8}, {"rational", 8},
      {"tiledesc", 9}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return -1;
}

// OpenEXR allocates what a header declares before it can find out that the file does
// not hold it: an attribute's size (a 1 KB file claiming a 2 GB attribute), the line
// buffers of a channel list with absurd sampling (3.6 GB for a 921-byte file), the
// offsets of a tile count (tests/fuzz/findings). So adsx walks the header first: every
// attribute must fit in the file, names appear once, the channel list, data window and
// tiles must make sense, and the pixels claimed must be plausible for the file's size.
void check_exr_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char magic[8];
  if (!f.read(reinterpret_cast<char*>(magic), 8)) return;  // too short: OpenEXR says why
  if (!(magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01)) return;
  const bool multipart = (magic[5] & 0x10) != 0;  // version flags, bit 12
  const bool deep = (magic[5] & 0x08) != 0;       // bit 11: read_image refuses it later
  std::error_code ec;
  const auto file_size = static_cast<std::uint64_t>(fs::file_size(path, ec));
  auto read_string = [&](std::string& out) {
    out.clear();
    for (char c; f.get(c);) {
      if (c == '\0') return true;
      if (out.size() >= 255) return false;  // OpenEXR names are at most 255 bytes
      out.push_back(c);
    }
    return false;
  };
  const auto bad = [&](std::string why) {
    for (char& c : why)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    throw InputError(path + ": corrupt EXR header: " + why);
  };
  ExrHeaderFacts facts;
  std::vector<std::string> seen;  // attribute names of the current header
  int header = 0;
  for (int attribute = 0; attribute < 65536; ++attribute) {
    std::string name, type;
    if (!read_string(name)) bad("truncated attribute name");
    if (name.empty()) {
      // A header ends with an empty name; a multi-part file's list of headers ends
      // with one more.
      if (!multipart || seen.empty()) break;
      seen.clear();
      ++header;
      continue;
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) bad("attribute '" + name + "' appears twice");
    seen.push_back(name);
    if (!read_string(type)) bad("truncated type of attribute '" + name + "'");
    unsigned char size_bytes[4];
    if (!f.read(reinterpret_cast<char*>(size_bytes), 4)) bad("truncated size of '" + name + "'");
    const std::int64_t size = exr_int(std::string(reinterpret_cast<char*>(size_bytes), 4), 0);
    const auto at = static_cast<std::uint64_t>(f.tellg());
    if (size < 0 || static_cast<std::uint64_t>(size) > file_size - at)
      bad("attribute '" + name + "' claims " + std::to_string(size) + " bytes, the file has " +
          std::to_string(file_size - at) + " left");
    // OpenEXR reads a fixed-size type's own size whatever the header says, and then
    // parses the rest of the header from the wrong place.
    if (const int fixed = exr_fixed_size(type); fixed >= 0 && size != fixed)
      bad("attribute '" + name + "' of type " + type + " has " + std::to_string(size) +
          " bytes, expected " + std::to_string(fixed));
    // The values read_image's part (0) decides by, and every structured value (whatever
    // the part: OpenEXR parses every header); the size is within the file (above).
    if ((header == 0 && size <= 65536) || exr_structured_type(type)) {
      std::string value(static_cast<std::size_t>(size), '\0');
      if (!f.read(value.data(), size)) bad("truncated value of '" + name + "'");
      ExrHeaderFacts other_part;
      read_exr_fact(name, type, value, header == 0 ? facts : other_part, bad);
    } else {
      f.seekg(size, std::ios::cur);
    }
  }
  if (deep) return;
  if (!facts.has_channels) bad("no channel list");
  if (!facts.has_data_window) bad("no data window");
  if (!facts.has_compression) bad("no compression attribute");
  check_plausible(path, facts.width, facts.height, facts.channel_count);
  if (facts.tile_width > 0) {
    // Each tile of the first level needs an 8-byte offset in the file.
    const long double tiles = std::ceil(static_cast<long double>(facts.width) / facts.tile_width) *
                              std::ceil(static_cast<long double>(facts.height) / facts.tile_height);
    if (tiles * 8 > static_cast<long double>(file_size))
      bad(std::to_string(static_cast<long long>(tiles)) + " tiles cannot fit in " +
          std::to_string(file_size) + " bytes");
  }
}

bool has_exr_magic(const std::string& path) {
  unsigned char magic[4] = {};
  std::ifstream f(path, std::ios::binary);
  f.read(reinterpret_cast<char*>(magic), 4);
  return f && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01;
}

// The formats read_any_image reads, by their first bytes: PNG, TIFF, PFM, Radiance HDR,
// OpenEXR. Anything else never reaches OpenImageIO, whose every other reader would be
// open to whatever a renderer (or an attacker) writes.
bool has_known_image_magic(const std::string& path) {
  char head[10] = {};
  std::ifstream f(path, std::ios::binary);
  f.read(head, sizeof head);
  const std::string h(head, static_cast<std::size_t>(f.gcount()));
  const auto starts = [&h](const std::string& m) { return h.compare(0, m.size(), m) == 0; };
  return starts("\x89PNG\r\n\x1a\n") || starts(std::string("II*\0", 4)) || starts(std::string("MM\0*", 4)) ||
         starts("PF\n") || starts("Pf\n") || starts("PF\r") || starts("Pf\r") || starts("#?RADIANCE") ||
         starts("#?RGBE") || starts("\x76\x2f\x31\x01");
}

void check_readable_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, expected an image");
}

// OpenEXR decodes and encodes chunks on its own thread pool; one thread per core, as
// OpenImageIO would set it. The pixels do not depend on the count.
void use_exr_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    Imf::setGlobalThreadCount(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  });
}

// What check_exr_header (channels, sampling, plausible size) cannot see before OpenEXR
// parses the header: the image is flat, and its data window is the size of the display
// window (it is read to the origin). Returns width, height.
std::pair<int, int> check_exr_image(const Imf::InputFile& in, const std::string& path) {
  const Imf::Header& header = in.header();
  if (header.hasType() && Imf::isDeepData(header.type()))
    throw InputError(path + ": deep images are not supported");
  const Imath::Box2i data = header.dataWindow(), display = header.displayWindow();
  const std::int64_t width = std::int64_t{data.max.x} - data.min.x + 1;
  const std::int64_t height = std::int64_t{data.max.y} - data.min.y + 1;
  if (display.max.x - display.min.x + 1 != width || display.max.y - display.min.y + 1 != height)
    throw InputError(path + ": data window differs from display window");
  return {static_cast<int>(width), static_cast<int>(height)};
}

// OpenEXR lists channels sorted by name. Put the canonical ones first, in the order
// adsx writes them (what OpenImageIO returned too), then the rest as the file has them.
std::vector<std::string> ordered_channels(const Imf::ChannelList& list) {
  std::vector<std::string> names;
  for (const auto* known : {&canonical_channels(), &canonical_optional_channels()})
    for (const std::string& name : *known)
      if (list.findChannel(name)) names.push_back(name);
  for (auto c = list.begin(); c != list.end(); ++c)
    if (std::find(names.begin(), names.end(), c.name()) == names.end()) names.emplace_back(c.name());
  return names;
}

}  // namespace

Image read_image(const std::string& path) {
  check_readable_file(path);
  if (!has_exr_magic(path))
    throw InputError(path + ": not an OpenEXR file (canonical images are OpenEXR)");
  check_exr_header(path);
  use_exr_threads();
  // OpenEXR only: a canonical image is an EXR whatever its name. OpenImageIO would try
  // every reader it has on a file that is not one, which opens adsx to every reader's bugs
  // (the fuzzer's WebP file that claimed 16247x16384 pixels).
  std::unique_ptr<Imf::InputFile> in;
  try {
    in = std::make_unique<Imf::InputFile>(path.c_str());
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read image: " + one_line(e.what()));
  }
  const auto [width, height] = check_exr_image(*in, path);
  Image img(width, height, ordered_channels(in->header().channels()));
  if (const auto* q = in->header().findTypedAttribute<Imf::StringAttribute>(quantisation_attribute)) {
    img.quantisation = q->value();
    if (img.quantisation != "srgb8" && img.quantisation != "linear8")
      throw InputError(path + ": header attribute " + quantisation_attribute + " is \"" + one_line(img.quantisation) +
                       "\", expected \"srgb8\" or \"linear8\"");
  }
  if (const auto* t = in->header().findTypedAttribute<Imf::StringAttribute>(tessellation_attribute)) {
    img.tessellation = t->value();
    if (img.tessellation.size() > 4096 ||
        img.tessellation.find_first_not_of("0123456789x;analytic") != std::string::npos)
      throw InputError(path + ": header attribute " + tessellation_attribute + " is not a list of \"RINGSxSIDES;\" "
                       "or \"analytic;\"");
  }
  for (std::size_t c = 0; c < img.channels.size(); ++c)
    img.from_half[c] = in->header().channels().findChannel(img.channels[c])->type == Imf::HALF;
  const std::size_t n = img.channels.size();
  const Imath::Box2i data = in->header().dataWindow();
  Imf::FrameBuffer frame;
  for (std::size_t c = 0; c < n; ++c)  // half and uint channels are converted to float
    frame.insert(img.channels[c],
                 Imf::Slice::Make(Imf::FLOAT, img.pixels.data() + c, data, n * sizeof(float),
                                  n * sizeof(float) * static_cast<std::size_t>(width)));
  try {
    in->setFrameBuffer(frame);
    in->readPixels(data.min.y, data.max.y);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read pixels: " + one_line(e.what()));
  }
  return img;
}

Image read_any_image(const std::string& path, bool* stored_8bit) {
  check_readable_file(path);
  if (!has_known_image_magic(path)) throw InputError(path + ": not a PNG, TIFF, PFM, HDR or OpenEXR file");
  check_exr_header(path);
  struct Target {
    const std::string& path;
    Image image;
    std::string refused;  // why the size was refused
    bool all_8bit = false;
  } target{path, {}, {}, false};
  const auto allocate = [](void* context, int width, int height, int channels,
                           const char* const* names, const int* formats) -> float* {
    auto& t = *static_cast<Target*>(context);
    try {
      check_plausible(t.path, width, height, channels);
      t.image = Image(width, height, std::vector<std::string>(names, names + channels));
    } catch (const std::exception& e) {  // no exception crosses the plugin
      t.refused = e.what();
      return nullptr;
    }
    t.all_8bit = channels > 0;
    for (int c = 0; c < channels; ++c) {
      t.image.from_half[static_cast<std::size_t>(c)] = formats[c] == ADSX_OIIO_HALF;
      t.all_8bit = t.all_8bit && formats[c] == ADSX_OIIO_UINT8;
    }
    return t.image.pixels.data();
  };
  const char* error = oiio_plugin().read_image(path.c_str(), allocate, &target);
  if (!target.refused.empty()) throw InputError(target.refused);
  if (error) throw InputError(path + ": cannot read image: " + one_line(error));
  if (stored_8bit) *stored_8bit = target.all_8bit;
  return std::move(target.image);
}

NonFinite find_non_finite(const Image& image, const std::vector<std::string>& channels) {
  NonFinite f;
  std::vector<int> index;
  std::vector<const std::string*> names;
  for (const std::string& c : channels)
    if (const int i = image.channel_index(c); i >= 0) {
      index.push_back(i);
      names.push_back(&c);
    }
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      bool pixel_bad = false;
      for (std::size_t k = 0; k < index.size(); ++k) {
        const float v = image.at(x, y, index[k]);
        if (std::isfinite(v)) continue;
        ++f.values;
        if (std::isnan(v)) ++f.nan;
        else if (v > 0) ++f.plus_inf;
        else ++f.minus_inf;
        if (f.first_x < 0) {
          f.first_x = x;
          f.first_y = y;
          f.first_channel = *names[k];
          f.first_value = v;
          f.x_min = f.x_max = x;
          f.y_min = f.y_max = y;
          f.bad.assign(static_cast<std::size_t>(image.width) * image.height, 0);
        }
        pixel_bad = true;
      }
      if (!pixel_bad) continue;
      ++f.pixels;
      f.bad[static_cast<std::size_t>(y) * image.width + x] = 1;
      f.x_min = std::min(f.x_min, x);
      f.x_max = std::max(f.x_max, x);
      f.y_min = std::min(f.y_min, y);
      f.y_max = std::max(f.y_max, y);
    }
  return f;
}

std::string NonFinite::describe() const {
  if (!any()) return "every value is finite";
  std::string kinds;
  const auto kind = [&](long n, const char* name) {
    if (n) kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  };
  kind(nan, "NaN");
  kind(plus_inf, "+inf");
  kind(minus_inf, "-inf");
  const char* first = std::isnan(first_value) ? "nan" : first_value > 0 ? "inf" : "-inf";
  return std::to_string(values) + " non-finite value" + (values == 1 ? "" : "s") + " (" + kinds + ") in " +
         std::to_string(pixels) + " pixel" + (pixels == 1 ? "" : "s") + " within x " + std::to_string(x_min) + ".." +
         std::to_string(x_max) + ", y " + std::to_string(y_min) + ".." + std::to_string(y_max) + ", the first " +
         first + " at (" + std::to_string(first_x) + ", " + std::to_string(first_y) + ") channel " + first_channel;
}

Image read_comparable_image(const std::string& path, bool srgb_8bit) {
  check_readable_file(path);
  if (has_exr_magic(path)) return read_image(path);
  bool stored_8bit = false;
  const Image picture = read_any_image(path, &stored_8bit);
  for (const char* c : {"R", "G", "B"})
    if (!picture.has_channel(c)) throw InputError(path + ": has no " + c + " channel (a picture needs R, G and B)");
  std::vector<std::string> names = {"R", "G", "B"};
  if (picture.has_channel("A")) names.emplace_back("A");
  Image out(picture.width, picture.height, names);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const int from = picture.channel_index(names[k]);
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < out.width; ++x) {
        out.at(x, y, static_cast<int>(k)) = picture.at(x, y, from);
      }
  }
  if (stored_8bit) out.quantisation = srgb_8bit ? "srgb8" : "linear8";
  return out;
}

namespace {

Imf::Compression exr_compression(ExrCompression compression) {
  switch (compression) {
    case ExrCompression::none: return Imf::NO_COMPRESSION;
    case ExrCompression::zip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::piz: return Imf::PIZ_COMPRESSION;
    case ExrCompression::rle: return Imf::RLE_COMPRESSION;
    case ExrCompression::zip_fast: return Imf::ZIP_COMPRESSION;
  }
  return Imf::ZIP_COMPRESSION;
}

// The EXR bytes of `image` into `file`; OpenEXR reports write errors as exceptions, and
// the stream's state catches what its destructor (which writes the offset table) cannot.
void encode_exr(const Image& image, std::ofstream& file, const std::string& name,
                ExrCompression compression) {
  Imf::Header header(image.width, image.height);
  header.compression() = exr_compression(compression);
  if (compression == ExrCompression::zip_fast) header.zipCompressionLevel() = 1;
  // Only what identifies the writer: no capture date, so the same image gives the same
  // bytes on every run.
  header.insert("Software", Imf::StringAttribute(std::string("adsx ") + ADSX_VERSION));
  if (!image.quantisation.empty()) header.insert(quantisation_attribute, Imf::StringAttribute(image.quantisation));
  if (!image.tessellation.empty()) header.insert(tessellation_attribute, Imf::StringAttribute(image.tessellation));
  const std::size_t n = image.channels.size();
  Imf::FrameBuffer frame;
  for (std::size_t c = 0; c < n; ++c) {
    header.channels().insert(image.channels[c], Imf::Channel(Imf::FLOAT));
    frame.insert(image.channels[c],
                 Imf::Slice(Imf::FLOAT,
                            reinterpret_cast<char*>(const_cast<float*>(image.pixels.data() + c)),
                            n * sizeof(float), n * sizeof(float) * static_cast<std::size_t>(image.width)));
  }
  Imf::StdOFStream stream(file, name.c_str());
  Imf::OutputFile out(stream, header);
  out.setFrameBuffer(frame);
  out.writePixels(image.height);
}

}  // namespace

void write_exr(const Image& image, const std::string& path, ExrCompression compression,
               const BeforeRename& before_rename) {
  check_output_directory(path);
  if (image.width <= 0 || image.height <= 0 || image.channels.empty())
    throw InputError(path + ": cannot write an image without pixels");
  use_exr_threads();
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (!file) throw InputError(path + ": cannot write: cannot create " + tmp);
    std::string error;
    try {
      encode_exr(image, file, tmp, compression);
    } catch (const std::exception& e) {
      error = one_line(e.what());
    }
    file.flush();
    if (error.empty() && !file) error = "write failed";
    if (!error.empty()) throw InputError(path + ": cannot write: " + error);
  }, before_rename);
}

double srgb_encode(double linear) {
  if (!(linear > 0.0)) return 0.0;
  if (linear >= 1.0) return 1.0;
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

unsigned char srgb_code(double linear) {
  // lower[c]: the smallest double whose code is >= c. The code is non-decreasing in the
  // value, so bisection on the ordered bit patterns of [0, 1] finds each exactly.
  // first[b]: the code at b / buckets, the least of every value v in bucket b =
  // floor(v · buckets) (exact: buckets is a power of two); a step up the thresholds
  // then reaches v's code (the steepest part, the linear segment near 0, has
  // 255 · 12.92 / 4096 = 0.8 codes per bucket).
  constexpr int buckets = 4096;
  static_assert((buckets & (buckets - 1)) == 0, "v · buckets must be exact");
  struct Tables {
    std::array<double, 256> lower{};
    std::array<unsigned char, buckets> first{};
  };
  static const Tables t = [] {
    auto code = [](double v) { return std::lround(255.0 * srgb_encode(v)); };
    auto bits = [](double v) { std::uint64_t u; std::memcpy(&u, &v, sizeof u); return u; };
    auto value = [](std::uint64_t u) { double v; std::memcpy(&v, &u, sizeof v); return v; };
    Tables out;
    for (int c = 1; c < 256; ++c) {
      std::uint64_t below = bits(0.0), at = bits(1.0);  // code(below) < c <= code(at)
      while (at - below > 1) {
        const std::uint64_t mid = below + (at - below) / 2;
        (code(value(mid)) >= c ? at : below) = mid;
      }
      out.lower[c] = value(at);
    }
    for (int b = 0; b < buckets; ++b)
      out.first[b] = static_cast<unsigned char>(code(static_cast<double>(b) / buckets));
    return out;
  }();
  if (!(linear > 0.0)) return 0;  // srgb_encode's 0 for NaN and values <= 0
  if (linear >= t.lower[255]) return 255;
  int c = t.first[static_cast<int>(linear * buckets)];  // linear < lower[255] <= 1
  while (linear >= t.lower[c + 1]) ++c;
  return static_cast<unsigned char>(c);
}

namespace {

// A working image's PNG, for speed: each row's Sub filter turns runs of equal pixels (a
// report's background, most of it) into runs of zero bytes, which zlib's RLE strategy at
// level 1 finds at a fraction of the time of libpng's fast setting (no filter, level 3);
// the files come out smaller too. Returns libpng's message, empty on success. Only plain
// data lives across the setjmp.
struct PngFailure {
  char message[256] = "";
};

void png_failed(png_structp png, png_const_charp message) {
  auto* failure = static_cast<PngFailure*>(png_get_error_ptr(png));
  std::snprintf(failure->message, sizeof failure->message, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

std::string write_fast_png(FILE* file, const unsigned char* rgba, int width, int height) {
  PngFailure failure;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, png_failed, nullptr);
  if (!png) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return "out of memory";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return failure.message;
  }
  png_init_io(png, file);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, rgba + static_cast<std::size_t>(y) * width * 4);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return "";
}

// 8-bit RGBA with an sRGB chunk and nothing that varies between runs: libpng's
// simplified writer, or write_fast_png for a working image.
void write_rgba_png(const std::vector<unsigned char>& bytes, int width, int height,
                    const std::string& path, bool fast) {
  if (fast) {
    write_atomically(path, [&](const std::string& tmp) {
      FILE* file = std::fopen(tmp.c_str(), "wb");
      if (!file) throw InputError(path + ": cannot write: cannot create " + tmp);
      std::string error = write_fast_png(file, bytes.data(), width, height);
      if (std::fclose(file) != 0 && error.empty()) error = "write failed";
      if (!error.empty()) throw InputError(path + ": cannot write: " + one_line(error));
    });
    return;
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(width);
  png.height = static_cast<png_uint_32>(height);
  png.format = PNG_FORMAT_RGBA;
  write_atomically(path, [&](const std::string& tmp) {
    if (!png_image_write_to_file(&png, tmp.c_str(), 0, bytes.data(), 0, nullptr)) {
      const std::string message = png.message;
      png_image_free(&png);
      throw InputError(path + ": cannot write: " + one_line(message));
    }
  });
}

// round(255 v) for v in [0, 1], 0 for NaN. v is a float's value (an image's sample,
// clamped), so 255 v and 255 v + 0.5 are exact in double (24 bits times 8) and the
// truncation is std::lround's rounding, at a fraction of its cost.
unsigned char unit_byte(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= 1.0) return 255;
  return static_cast<unsigned char>(255.0 * v + 0.5);
}

// The RGBA bytes of three channels and A (opaque without one); `code` turns a value
// into its byte.
template <class Code>
std::vector<unsigned char> rgba_bytes(const Image& image, const int src[3], Code code) {
  const int ca = image.channel_index("A");
  const std::size_t n = image.channels.size(), count = static_cast<std::size_t>(image.width) * image.height;
  std::vector<unsigned char> bytes(count * 4);
  const float* px = image.pixels.data();
  for (std::size_t i = 0; i < count; ++i, px += n) {
    unsigned char* out = &bytes[4 * i];
    for (int k = 0; k < 3; ++k) out[k] = code(px[src[k]]);
    out[3] = ca >= 0 ? unit_byte(px[ca]) : 255;
  }
  return bytes;
}

}  // namespace

void write_png_preview(const Image& image, const std::string& path, double exposure,
                       const std::string& red, const std::string& green,
                       const std::string& blue, bool fast) {
  check_output_directory(path);
  const int src[3] = {image.channel_index(red), image.channel_index(green), image.channel_index(blue)};
  if (src[0] < 0 || src[1] < 0 || src[2] < 0)
    throw InputError(path + ": image lacks channel " + (src[0] < 0 ? red : src[1] < 0 ? green : blue));
  write_rgba_png(rgba_bytes(image, src, [exposure](float v) { return srgb_code(exposure * v); }),
                 image.width, image.height, path, fast);
}

void write_png_encoded(const Image& image, const std::string& path) {
  check_output_directory(path);
  const int src[3] = {image.channel_index("R"), image.channel_index("G"), image.channel_index("B")};
  if (src[0] < 0 || src[1] < 0 || src[2] < 0) throw InputError(path + ": image lacks R, G or B");
  write_rgba_png(rgba_bytes(image, src, [](float v) { return unit_byte(v); }), image.width, image.height, path,
                 true);
}

void write_file_atomic(const std::string& path, const std::string& bytes, const BeforeRename& before_rename) {
  check_output_directory(path);
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(path + ": cannot write");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw InputError(path + ": cannot write");
  }, before_rename);
}

std::string openexr_version() { return OPENEXR_VERSION_STRING; }

std::string oiio_version() { return oiio_plugin().oiio_version; }

}  // namespace adsx
