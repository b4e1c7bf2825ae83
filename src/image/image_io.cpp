#include "core/error.h"
#include "image/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

namespace adsx {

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

int Image::channel_index(const std::string& name) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  return -1;
}

bool Image::any_half() const {
  return std::any_of(from_half.begin(), from_half.end(), [](bool b) { return b; });
}

namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// A temporary name next to `path`, unique per process, keeping the extension so that
// tools that look at it still know the format.
std::string temporary_name(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.stem().string() + ".tmp" + std::to_string(::getpid()) +
                             p.extension().string()))
      .string();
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

void rename_into_place(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot write: " + ec.message());
  }
}

// OpenEXR allocates an attribute's declared size before reading it, so a 1 KB file whose
// header claims a 2 GB attribute costs 2 GB of memory (tests/fuzz/findings). Walk the
// header ourselves first: every attribute must fit in the file.
void check_exr_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char magic[8];
  if (!f.read(reinterpret_cast<char*>(magic), 8)) return;  // too short: OIIO says why
  if (!(magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01)) return;
  const bool multipart = (magic[5] & 0x10) != 0;  // version flags, bit 12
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
  int in_this_header = 0;  // attributes read since the last header ended
  for (int attribute = 0; attribute < 65536; ++attribute) {
    std::string name, type;
    if (!read_string(name)) bad("truncated attribute name");
    if (name.empty()) {
      // A header ends with an empty name; a multi-part file's list of headers ends
      // with one more.
      if (!multipart || in_this_header == 0) return;
      in_this_header = 0;
      continue;
    }
    ++in_this_header;
    if (!read_string(type)) bad("truncated type of attribute '" + name + "'");
    unsigned char size_bytes[4];
    if (!f.read(reinterpret_cast<char*>(size_bytes), 4)) bad("truncated size of '" + name + "'");
    const std::int64_t size = static_cast<std::int32_t>(
        size_bytes[0] | (size_bytes[1] << 8) | (size_bytes[2] << 16) |
        (static_cast<std::uint32_t>(size_bytes[3]) << 24));
    const auto at = static_cast<std::uint64_t>(f.tellg());
    if (size < 0 || static_cast<std::uint64_t>(size) > file_size - at)
      bad("attribute '" + name + "' claims " + std::to_string(size) + " bytes, the file has " +
          std::to_string(file_size - at) + " left");
    f.seekg(size, std::ios::cur);
  }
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

Image read_opened(OIIO::ImageInput& in, const std::string& path) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.deep) throw InputError(path + ": deep images are not supported");
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw InputError(path + ": image has no pixels");
  std::error_code ec;
  const auto file_size = static_cast<std::uint64_t>(fs::file_size(path, ec));
  const std::uint64_t samples = static_cast<std::uint64_t>(spec.width) *
                                static_cast<std::uint64_t>(spec.height) *
                                static_cast<std::uint64_t>(spec.nchannels);
  if (samples > plausible_samples(file_size))
    throw InputError(path + ": header claims " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) +
                     " samples, more than a " + std::to_string(file_size) +
                     "-byte file can hold");
  // A data window that is not the display window: read it only if it covers the display
  // window exactly; otherwise refuse rather than guess where it goes.
  if (spec.full_width != 0 && (spec.full_width != spec.width || spec.full_height != spec.height))
    throw InputError(path + ": data window differs from display window");
  Image img(spec.width, spec.height, spec.channelnames);
  for (int c = 0; c < spec.nchannels; ++c)
    img.from_half[c] = spec.channelformat(c) == OIIO::TypeDesc::HALF;
  // Row 0 at the top is OIIO's convention as well.
  if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data()))
    throw InputError(path + ": cannot read pixels: " + one_line(in.geterror()));
  in.close();
  return img;
}

void check_readable_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, expected an image");
}

}  // namespace

Image read_image(const std::string& path) {
  check_readable_file(path);
  check_exr_header(path);
  // Only the OpenEXR reader: a canonical image is an EXR whatever its name, and letting
  // OIIO try every format it knows on a file that is not one opens adsx to every reader's
  // bugs (the fuzzer's WebP file that claimed 16247x16384 pixels).
  auto in = OIIO::ImageInput::create("openexr");
  if (!in) throw InputError(path + ": OpenImageIO has no OpenEXR reader");
  OIIO::ImageSpec spec;
  if (!in->open(path, spec))
    throw InputError(path + ": cannot read image: " + one_line(in->geterror()));
  return read_opened(*in, path);
}

Image read_any_image(const std::string& path) {
  check_readable_file(path);
  check_exr_header(path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + one_line(OIIO::geterror()));
  return read_opened(*in, path);
}

void write_exr(const Image& image, const std::string& path, ExrCompression compression) {
  check_output_directory(path);
  const std::string tmp = temporary_name(path);
  auto out = OIIO::ImageOutput::create("openexr");
  if (!out) throw InputError(path + ": OpenImageIO has no OpenEXR writer");
  OIIO::ImageSpec spec(image.width, image.height, image.channel_count(), OIIO::TypeDesc::FLOAT);
  spec.channelnames = image.channels;
  spec.alpha_channel = image.channel_index("A");
  spec.z_channel = image.channel_index("Z");
  const char* names[] = {"none", "zip", "piz", "rle"};
  spec.attribute("compression", names[static_cast<int>(compression)]);
  spec.attribute("Software", std::string("adsx ") + ADSX_VERSION);
  // No capture date: the same image must give the same bytes on every run.
  spec.attribute("DateTime", "");
  if (!out->open(tmp, spec))
    throw InputError(path + ": cannot write: " + one_line(out->geterror()));
  const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
  const bool closed = out->close();
  if (!ok || !closed) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot write: " + one_line(out->geterror()));
  }
  rename_into_place(tmp, path);
}

double srgb_encode(double linear) {
  if (!(linear > 0.0)) return 0.0;
  if (linear >= 1.0) return 1.0;
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

void write_png_preview(const Image& image, const std::string& path, double exposure,
                       const std::string& red, const std::string& green,
                       const std::string& blue) {
  check_output_directory(path);
  const int cr = image.channel_index(red), cg = image.channel_index(green),
            cb = image.channel_index(blue), ca = image.channel_index("A");
  if (cr < 0 || cg < 0 || cb < 0)
    throw InputError(path + ": image lacks channel " + (cr < 0 ? red : cg < 0 ? green : blue));
  std::vector<unsigned char> bytes(static_cast<std::size_t>(image.width) * image.height * 4);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      unsigned char* px = &bytes[(static_cast<std::size_t>(y) * image.width + x) * 4];
      const int src[3] = {cr, cg, cb};
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<unsigned char>(
            std::lround(255.0 * srgb_encode(exposure * image.at(x, y, src[k]))));
      const double a = ca >= 0 ? std::clamp(static_cast<double>(image.at(x, y, ca)), 0.0, 1.0) : 1.0;
      px[3] = static_cast<unsigned char>(std::lround(255.0 * a));
    }
  }
  const std::string tmp = temporary_name(path);
  auto out = OIIO::ImageOutput::create("png");
  if (!out) throw InputError(path + ": OpenImageIO has no PNG writer");
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  spec.alpha_channel = 3;
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(tmp, spec))
    throw InputError(path + ": cannot write: " + one_line(out->geterror()));
  const bool ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  const bool closed = out->close();
  if (!ok || !closed) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot write: " + one_line(out->geterror()));
  }
  rename_into_place(tmp, path);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  check_output_directory(path);
  const std::string tmp = temporary_name(path);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(path + ": cannot write");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path + ": cannot write");
    }
  }
  rename_into_place(tmp, path);
}

std::string oiio_version() { return OIIO_VERSION_STRING; }

}  // namespace adsx
