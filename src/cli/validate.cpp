// adsx validate FILE...: checks scene files and prints every problem with its JSON
// pointer, one per line. Exit 0 when every file is valid, 3 otherwise.

#include "cli/verbs.h"
#include "scene/load.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace adsx::cli {

void setup_validate(CLI::App& app, int& result) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto quiet = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("validate", "Check scene files; list every problem");
  sub->add_option("files", *files, "Scene files (JSON)")->required();
  sub->add_flag("-q,--quiet", *quiet, "Print only problems, not the valid files");
  sub->callback([files, quiet, &result] {
    int invalid = 0;
    for (const std::string& file : *files) {
      try {
        const Scene scene = load_scene(file);
        if (!*quiet)
          std::cout << file << ": ok (" << scene.name << ", effects " << scene.effects.to_string()
                    << (scene.conventions.any() ? ", conventions " + scene.conventions.to_string() : "") << ")\n";
      } catch (const SceneError& e) {
        ++invalid;
        for (const std::string& line : e.lines()) std::cerr << line << "\n";
      }
    }
    result = invalid == 0 ? exit_ok : exit_invalid_input;
  });
}

}  // namespace adsx::cli
