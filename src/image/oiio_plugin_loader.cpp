// Finds and loads libadsx_oiio.so (image/oiio_plugin.h).

#include "core/error.h"
#include "core/own_files.h"
#include "image/oiio_plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace adsx {

namespace {

namespace fs = std::filesystem;

constexpr const char* plugin_file = "libadsx_oiio.so";

std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("ADSX_OIIO_PLUGIN"); env && *env) paths.emplace_back(env);
  // Beside the program (the build tree) or in PREFIX/lib/adsx (installed).
  for (const std::string& place : own_helper_places(plugin_file)) paths.push_back(place);
  return paths;
}

}  // namespace

const AdsxOiioApi& load_oiio_plugin(const std::vector<std::string>& paths) {
  std::string tried;
  for (const std::string& path : paths) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path + " (missing)";
      continue;
    }
    // RTLD_LOCAL: OpenImageIO's symbols stay out of the global namespace.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      tried += (tried.empty() ? "" : ", ") + path + " (" + (why ? why : "dlopen failed") + ")";
      continue;
    }
    using Entry = const AdsxOiioApi* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "adsx_oiio_api"));
    const AdsxOiioApi* api = entry ? entry() : nullptr;
    if (api && api->abi == ADSX_OIIO_ABI) return *api;
    tried += (tried.empty() ? "" : ", ") + path + " (not an adsx OpenImageIO plugin of ABI " +
             std::to_string(ADSX_OIIO_ABI) + ")";
  }
  throw ExternalError("cannot load the OpenImageIO plugin " + std::string(plugin_file) +
                      ": tried " + tried);
}

const AdsxOiioApi& oiio_plugin() {
  static const AdsxOiioApi& api = load_oiio_plugin(candidates());  // a throw: tried again
  return api;
}

std::string oiio_plugin_path() {
  Dl_info info{};
  if (dladdr(&oiio_plugin(), &info) == 0 || !info.dli_fname) return "";
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(info.dli_fname, ec);
  return ec ? info.dli_fname : canonical.string();
}

}  // namespace adsx
