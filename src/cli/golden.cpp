// adsx golden check|update: the golden-image store (docs/golden.md).
//   check:  exit 0 when every golden passes, 1 when one fails, is stale or missing.
//   update: exit 0 when everything selected is up to date, 1 when a unit could not be
//           stored (it fails its expectation), 3 when CI is set (refused).

#include "cli/verbs.h"
#include "core/error.h"
#include "backends/registry.h"
#include "suite/golden.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace adsx::cli {

namespace {

struct GoldenArgs {
  std::string suite;   // --suite as given, then the file locate_suite found
  std::string images;  // "" → <suite dir>/images
  std::string filter;
  std::string backend;  // "" → all
  std::string scratch;  // "" → a fresh directory under the system temp dir
  bool rerender = false;
  bool only_failing = false;
};

// The suite file in use, said on the first line of the output.
void locate(GoldenArgs& a) {
  const SuiteLocation where = locate_suite(a.suite);
  std::cout << where.line() << std::endl;
  a.suite = where.path;
}

std::string images_dir(const GoldenArgs& a) {
  if (!a.images.empty()) return a.images;
  return (std::filesystem::path(a.suite).parent_path() / "images").string();
}

// An update writes only inside the suite's own folder: another project's goldens, or
// adsx's own, are never touched by a run meant for this suite.
std::string images_dir_to_write(const GoldenArgs& a) {
  namespace fs = std::filesystem;
  const fs::path suite_dir = fs::weakly_canonical(fs::path(a.suite).parent_path());
  const fs::path images = fs::weakly_canonical(fs::absolute(images_dir(a)));
  const fs::path inside = images.lexically_relative(suite_dir);
  if (inside.empty() || *inside.begin() == "..")
    throw InputError("--images: " + images.string() + " is outside the suite's folder " + suite_dir.string() +
                     " (golden update writes only there)");
  return images.string();
}

std::vector<std::string> backends(const GoldenArgs& a) {
  if (a.backend.empty()) return {};  // every backend the cases name
  return parse_backend_list(a.backend, "--backend");
}

std::vector<SuiteCase> cases(const GoldenArgs& a) {
  std::vector<SuiteCase> selected = filter_cases(load_suite(a.suite).cases, a.filter);
  if (selected.empty()) throw InputError("--filter '" + a.filter + "': no case of " + a.suite + " matches");
  return selected;
}

// The scratch directory: the one given, or a new one removed when the verb ends.
class Scratch {
 public:
  explicit Scratch(const std::string& given) : path_(given) {
    if (!path_.empty()) return;
    std::string pattern = (std::filesystem::temp_directory_path() / "adsx-golden-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw InputError("cannot create a scratch directory under " + pattern);
    path_ = pattern;
    owned_ = true;
  }
  ~Scratch() {
    std::error_code ec;
    if (owned_) std::filesystem::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool owned_ = false;
};

bool require_renderers() {
  const char* require = std::getenv("ADSX_REQUIRE_RENDERERS");
  return require && std::string(require) == "1";
}

int run_check(GoldenArgs a) {
  locate(a);
  GoldenCheckOptions options;
  options.images_dir = images_dir(a);
  options.backends = backends(a);
  options.rerender = a.rerender;
  options.require_renderers = require_renderers();
  const std::vector<SuiteCase> selected = cases(a);
  std::unique_ptr<Scratch> scratch;
  if (a.rerender) {
    scratch = std::make_unique<Scratch>(a.scratch);
    options.scratch_dir = scratch->path();
  }
  const GoldenCheckResult result = check_goldens(selected, options);
  for (const GoldenCheckEntry& e : result.entries)
    std::cout << e.case_name << " " << e.backend << " " << golden_status_name(e.status)
              << "  " << e.message << "\n";
  const auto stale = result.with_status(GoldenStatus::stale);
  if (!stale.empty()) {
    std::cout << "stale goldens (run adsx golden update, then review):\n";
    for (const GoldenCheckEntry* e : stale)
      std::cout << "  " << e->case_name << "/" << backend_file_stem(e->backend) << ".exr\n";
  }
  std::cout << "golden check: " << (result.passed() ? "pass" : "FAIL") << " (" << result.entries.size()
            << " goldens in " << options.images_dir << ")\n";
  return result.passed() ? exit_ok : exit_comparison_failed;
}

std::string update_command(const GoldenArgs& a) {
  std::string cmd = "adsx golden update";
  if (a.only_failing) cmd += " --only-failing";
  if (!a.backend.empty()) cmd += " --backend " + a.backend;
  if (!a.filter.empty()) cmd += " --filter '" + a.filter + "'";
  return cmd;
}

int run_update(GoldenArgs a) {
  if (std::getenv("CI"))  // before any rendering; update_goldens checks it too
    throw InputError("golden update: refused because CI is set (goldens are updated by a person, then reviewed)");
  locate(a);
  GoldenUpdateOptions options;
  options.images_dir = images_dir_to_write(a);
  const Scratch scratch(a.scratch);
  options.scratch_dir = scratch.path();
  options.backends = backends(a);
  options.only_failing = a.only_failing;
  options.require_renderers = require_renderers();
  options.command = update_command(a);
  options.git_dir = std::filesystem::path(a.suite).parent_path().string();
  const GoldenUpdateResult result = update_goldens(cases(a), options);
  for (const std::string& line : result.not_updated) std::cout << "not updated: " << line << "\n";
  std::cout << result.unchanged.size() << " goldens unchanged; " << result.changed.size()
            << " files changed (review with git diff and adsx compare, docs/golden.md):\n";
  for (const std::string& path : result.changed) std::cout << "  " << path << "\n";
  std::cout << result.diff_stat;
  return result.ok() ? exit_ok : exit_comparison_failed;
}

void add_common(CLI::App* sub, GoldenArgs& a) {
  sub->add_option("--suite", a.suite, suite_option_help());
  sub->add_option("--images", a.images, "The golden store (default: <suite dir>/images; update: inside the suite's folder)");
  sub->add_option("--filter", a.filter, "Only cases whose scene name matches this glob");
  sub->add_option("--backend", a.backend, "Only these backends (comma-separated: " + backend_name_list() + ", name:mode)");
  sub->add_option("--scratch", a.scratch, "Directory for renders (default: a temporary one)");
}

}  // namespace

void setup_golden(CLI::App& app, int& result) {
  auto args = std::make_shared<GoldenArgs>();
  auto* golden = app.add_subcommand("golden", "Check or update the golden images (golden/images beside the suite file)");
  golden->require_subcommand(1);
  auto* check = golden->add_subcommand("check", "Compare fresh reference renders with every stored golden");
  add_common(check, *args);
  check->add_flag("--rerender", args->rerender, "Also re-render every selected backend and list stale goldens");
  check->callback([args, &result] { result = run_check(*args); });
  auto* update = golden->add_subcommand("update", "Re-render and rewrite the goldens that changed or are new");
  add_common(update, *args);
  update->add_flag("--only-failing", args->only_failing, "Only goldens that golden check does not pass");
  update->callback([args, &result] { result = run_update(*args); });
}

}  // namespace adsx::cli
