// libFuzzer target: arbitrary bytes as an image file, through the compare stage's input
// path: read_image (image/image.h) of the file, then validate_inputs (compare/compare.h)
// of the file against itself and against a valid 4x4 canonical image. InputError is the
// documented outcome for bad input; any other exception, a crash or a sanitizer report
// is a finding.

#include "compare/compare.h"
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

// One file per process, so parallel fuzzing jobs (-jobs=N) do not share it; removed
// when the fuzzer exits normally (after a crash libFuzzer saves the input itself). The
// exit handler is registered after the string is built, so that it runs before the
// string's destructor.
const std::string& input_path() {
  static const std::string path = "/tmp/adsx-fuzz-image-" + std::to_string(getpid()) + ".exr";
  static const int registered = std::atexit(remove_input);
  (void)registered;
  return path;
}

void remove_input() { std::remove(input_path().c_str()); }

adsx::Image reference_image() {
  adsx::Image image(4, 4, adsx::canonical_channels());
  for (float& v : image.pixels) v = 0.5f;
  return image;
}

void check(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(input_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  static const adsx::Image reference = reference_image();
  const adsx::Image image = adsx::read_image(input_path());
  adsx::CompareOptions options;
  options.name_a = "fuzz.exr";
  options.name_b = "reference.exr";
  try {
    adsx::validate_inputs(image, reference, options);
  } catch (const adsx::InputError&) {
  }
  adsx::validate_inputs(image, image, options);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    check(data, size);
  } catch (const adsx::InputError&) {
    // The documented outcome for bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_image_checks: not an InputError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz_image_checks: unknown exception\n");
    std::abort();
  }
  return 0;
}
