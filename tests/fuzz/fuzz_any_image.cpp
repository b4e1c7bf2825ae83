// libFuzzer target: arbitrary bytes as the image a user's renderer writes, through
// read_any_image (image/image.h): the magic-byte check, then OpenImageIO's PNG, TIFF,
// PFM, HDR or EXR reader, with the size and channel checks before allocation. InputError
// is the documented outcome for bad input; any other exception, a crash or a sanitizer
// report is a finding.

#include "core/error.h"
#include "image/image.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

namespace {

void remove_input();

// One file per process (see fuzz_image_checks.cpp); the first byte picks the extension
// OpenImageIO sees, so each reader is reached by name as well as by content.
const std::string& input_base() {
  static const std::string base = "/tmp/adsx-fuzz-any-image-" + std::to_string(getpid());
  static const int registered = std::atexit(remove_input);
  (void)registered;
  return base;
}

const char* const extensions[] = {".png", ".tif", ".pfm", ".hdr", ".exr"};

void remove_input() {
  for (const char* e : extensions) std::remove((input_base() + e).c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string path = input_base() + extensions[data[0] % 5];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    bool stored_8bit = false;
    const adsx::Image image = adsx::read_any_image(path, &stored_8bit);
    (void)image;
  } catch (const adsx::InputError&) {
  } catch (const adsx::ExternalError&) {  // the plugin missing: a set-up problem, not input
    std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
