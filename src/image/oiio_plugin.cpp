// libadsx_oiio.so: the OpenImageIO work of adsx behind the C interface of
// image/oiio_plugin.h. Buffers wrap the caller's memory where OIIO allows it; errors are
// returned as messages, never thrown across the interface.

#include "image/oiio_plugin.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <exception>
#include <string>
#include <vector>

namespace {

thread_local std::string last_error;

const char* fail(std::string message) {
  last_error = message.empty() ? std::string("unknown OpenImageIO error") : std::move(message);
  return last_error.c_str();
}

// A read-only view of the caller's pixels as an ImageBuf.
OIIO::ImageBuf wrap(const float* pixels, int width, int height, int channels) {
  const OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, const_cast<float*>(pixels));
}

template <class Fn>
const char* guarded(Fn&& fn) {
  try {
    return fn();
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (...) {
    return fail("unknown exception in the OpenImageIO plugin");
  }
}

const char* read_image(const char* path, AdsxOiioAllocate allocate, void* context) {
  return guarded([&]() -> const char* {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return fail(OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.deep) return fail("deep images are not supported");
    std::vector<const char*> names;
    std::vector<int> formats;
    for (int c = 0; c < spec.nchannels; ++c) {
      names.push_back(spec.channelnames[static_cast<std::size_t>(c)].c_str());
      const OIIO::TypeDesc f = spec.channelformat(c);
      formats.push_back(f == OIIO::TypeDesc::FLOAT   ? ADSX_OIIO_FLOAT
                        : f == OIIO::TypeDesc::HALF  ? ADSX_OIIO_HALF
                        : f == OIIO::TypeDesc::UINT8 ? ADSX_OIIO_UINT8
                                                     : ADSX_OIIO_OTHER);
    }
    float* pixels = allocate(context, spec.width, spec.height, spec.nchannels, names.data(),
                             formats.data());
    if (!pixels) return fail("refused");
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels))
      return fail(in->geterror());
    return nullptr;
  });
}

const char* colour_map(const float* values, int width, int height, const char* map, float* rgb) {
  return guarded([&]() -> const char* {
    const OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(wrap(values, width, height, 1), 0, map);
    if (mapped.has_error()) return fail("color_map: " + mapped.geterror());
    if (!mapped.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb))
      return fail("get_pixels: " + mapped.geterror());
    return nullptr;
  });
}

const char* compare(const float* a, const float* b, int width, int height, int channels,
                    const double thresholds[4], AdsxOiioCompare* out) {
  return guarded([&]() -> const char* {
    // The returned `error` is set whenever a pixel fails (OIIO 2.4 returns nfail == 0
    // as its status), so it is no error here.
    const auto r = OIIO::ImageBufAlgo::compare(
        wrap(a, width, height, channels), wrap(b, width, height, channels),
        static_cast<float>(thresholds[0]), static_cast<float>(thresholds[1]),
        static_cast<float>(thresholds[2]), static_cast<float>(thresholds[3]));
    *out = AdsxOiioCompare{r.meanerror, r.rms_error, r.maxerror, r.maxx, r.maxy,
                           static_cast<long>(r.nwarn), static_cast<long>(r.nfail)};
    return nullptr;
  });
}

const AdsxOiioApi api = {ADSX_OIIO_ABI, OIIO_VERSION_STRING, read_image, colour_map,
                         compare};

}  // namespace

extern "C" __attribute__((visibility("default"))) const AdsxOiioApi* adsx_oiio_api(void) {
  return &api;
}
