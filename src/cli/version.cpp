// adsx version: the adsx version and the libraries it was built with.

#include "cli/verbs.h"
#include "image/image.h"

#include <glm/detail/setup.hpp>
#include <iostream>

namespace adsx::cli {

void setup_version(CLI::App& app, int& result) {
  auto* sub = app.add_subcommand("version", "Print the adsx version and its libraries' versions");
  sub->callback([&result] {
    std::cout << "adsx " << ADSX_VERSION << "\n"
              << "OpenEXR " << openexr_version() << "\n"
              << "OpenImageIO " << oiio_version() << " (plugin " << oiio_plugin_path() << ")\n"
              << "GLM " << GLM_VERSION_MAJOR << "." << GLM_VERSION_MINOR << "."
              << GLM_VERSION_PATCH << "." << GLM_VERSION_REVISION << "\n";
    result = exit_ok;
  });
}

}  // namespace adsx::cli
