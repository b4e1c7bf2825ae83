#pragma once
// OpenImageIO as a plugin. Linking OpenImageIO makes every adsx process load its ~260
// shared libraries at start, ~0.2 s, which is most of a 1024² render's run time and a
// fifth of a comparison's. So adsx links OpenEXR and libpng for canonical images and
// previews, and the OpenImageIO work (colour maps and differences of reports, OIIO's own
// compare as a cross-check, reading other formats) lives in libadsx_oiio.so, loaded the
// first time it is needed.
//
// The interface is plain C: pointers to interleaved float32 pixels (row 0 at the top),
// sizes as int, and a message instead of an exception (nullptr: success; otherwise valid
// until the next call on the same thread). Nothing is owned across it.
//
// Where the plugin is looked for, first found wins: $ADSX_OIIO_PLUGIN; next to the
// running executable (the build tree), its examples/ folder, ../lib/adsx/ from it
// (installed): core/own_files.h's own_helper_places. Not found: ExternalError naming every place tried.

#ifdef __cplusplus
extern "C" {
#endif

#define ADSX_OIIO_ABI 3

// How a channel is stored in the file read_image reads.
enum AdsxOiioFormat { ADSX_OIIO_FLOAT = 0, ADSX_OIIO_HALF = 1, ADSX_OIIO_UINT8 = 2, ADSX_OIIO_OTHER = 3 };

// Called by read_image with the image's size and channels (and each channel's
// AdsxOiioFormat); returns where to put the float pixels (width * height * channels), or
// null to refuse.
typedef float* (*AdsxOiioAllocate)(void* context, int width, int height, int channels,
                                   const char* const* names, const int* formats);

typedef struct AdsxOiioCompare {
  double mean, rms, max_error;
  int max_x, max_y;
  long warn_pixels, fail_pixels;
} AdsxOiioCompare;

typedef struct AdsxOiioApi {
  int abi;                   // ADSX_OIIO_ABI of the plugin
  const char* oiio_version;  // e.g. "2.4.7"
  // Any format OpenImageIO reads, first subimage, as float.
  const char* (*read_image)(const char* path, AdsxOiioAllocate allocate, void* context);
  // rgb[3 * (y * width + x)] = ImageBufAlgo::color_map(values, map) (e.g. "inferno").
  const char* (*colour_map)(const float* values, int width, int height, const char* map,
                            float* rgb);
  // ImageBufAlgo::compare of a and b; thresholds: fail, warn, fail relative, warn relative.
  const char* (*compare)(const float* a, const float* b, int width, int height, int channels,
                         const double thresholds[4], AdsxOiioCompare* out);
} AdsxOiioApi;

// The plugin's one exported symbol.
const AdsxOiioApi* adsx_oiio_api(void);

#ifdef __cplusplus
}

#include <string>
#include <vector>

namespace adsx {

// The loaded plugin (loaded on the first call, thread-safe). Throws ExternalError.
const AdsxOiioApi& oiio_plugin();

// Loads the first of `paths` that is an adsx OpenImageIO plugin of this ABI (what
// oiio_plugin does with the places above). Throws ExternalError naming every path
// tried and why each failed.
const AdsxOiioApi& load_oiio_plugin(const std::vector<std::string>& paths);

}  // namespace adsx
#endif
