// adsx suite: runs the conformance cases of golden/suite.json (docs/suite.md).
// Exit 0 when every unit meets its expectation, 1 otherwise, 77 when every selected unit
// was skipped for a missing renderer (CTest's SKIP_RETURN_CODE), 3 for a bad suite file,
// scene or option.

#include "cli/verbs.h"
#include "core/error.h"
#include "backends/registry.h"
#include "suite/golden.h"
#include "suite/suite.h"
#include "suite/suite_merge.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace adsx::cli {

namespace {

// Not in ExitCode (verbs.h belongs to the CLI plumbing): only `suite` returns it.
constexpr int exit_all_skipped = 77;  // automake's and CTest's conventional "skipped"

struct SuiteArgs {
  std::string backends;  // "": every backend the selected cases name
  std::string filter;
  // POV-Ray's runs, most of the queue, wait more than they compute (its own polling
  // between frames): twice the hardware threads keeps the cores busy (docs/suite.md).
  int jobs = 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string shard;
  std::string out = "suite-out";
  std::string suite;  // --suite as given: "", "builtin" or a file (locate_suite)
  bool sandbox = false;  // backend files' renderers under bubblewrap
};

std::string command_line(const SuiteArgs& a) {
  std::string cmd = "adsx suite --suite " + a.suite + (a.backends.empty() ? "" : " --backends " + a.backends) +
                    " --jobs " + std::to_string(a.jobs) + " --out " + a.out;
  if (!a.filter.empty()) cmd += " --filter '" + a.filter + "'";
  if (!a.shard.empty()) cmd += " --shard " + a.shard;
  if (a.sandbox) cmd += " --sandbox";
  return cmd;
}

int run_suite_verb(SuiteArgs args) {
  const SuiteLocation where = locate_suite(args.suite);
  std::cerr << where.line() << std::endl;
  args.suite = where.path;
  SuiteRunOptions options;
  const std::vector<std::string> specs =
      args.backends.empty() ? std::vector<std::string>{} : parse_backend_list(args.backends, "--backends");
  if (args.jobs < 1) throw InputError("--jobs: expected at least 1, got " + std::to_string(args.jobs));
  options.jobs = args.jobs;
  options.out_dir = args.out;
  const char* require = std::getenv("ADSX_REQUIRE_RENDERERS");
  options.require_renderers = require && std::string(require) == "1";
  std::vector<SuiteCase> cases = filter_cases(load_suite(args.suite).cases, args.filter);
  if (!args.shard.empty()) {
    const auto [k, n] = parse_shard(args.shard);
    cases = shard_cases(cases, k, n);
  }
  if (cases.empty()) throw InputError("--filter '" + args.filter + "': no case of " + args.suite + " matches");
  BackendSettings sandbox;
  sandbox.sandbox = args.sandbox;  // never shown: the suite's goldens and the reports' folder
  sandbox.sandbox_hidden = {std::filesystem::absolute(std::filesystem::path(where.path).parent_path()).string(),
                            std::filesystem::absolute(args.out).string()};
  options.backends = suite_backends(specs.empty() ? case_backends(cases) : specs, sandbox);
  if (options.backends.empty())  // a course's cases: the submissions are their backends
    throw InputError(args.suite + ": no case names a backend; a course's cases are graded with adsx grade SUBMISSIONS/ (docs/grading.md)");
  options.on_unit = [](const UnitResult& unit, int done, int total) {
    std::cerr << progress_line(unit, done, total) << std::endl;
  };
  const SuiteResult result = run_suite(cases, options);
  write_suite_reports(result, args.out, command_line(args));
  std::cerr << "suite: " << result.met() << "/" << result.units.size() << " units meet their expectation, "
            << result.skipped() << " skipped, " << result.seconds << " s; reports in " << args.out << "\n";
  if (result.all_skipped()) return exit_all_skipped;
  return result.all_met() ? exit_ok : exit_comparison_failed;
}

}  // namespace

std::string suite_option_help() {
  // Once per process: three options show it, and every verb's set-up builds them.
  static const std::string help = [] {
    std::string here;
    try {
      here = locate_suite("").path;
    } catch (const std::exception&) {
      here = "none";
    }
    return "The suite file; default: the nearest golden/suite.json in the current folder or above it (here: " + here +
           "); 'builtin': adsx's own suite";
  }();
  return help;
}

void setup_suite(CLI::App& app, int& result) {
  auto args = std::make_shared<SuiteArgs>();
  auto* sub = app.add_subcommand("suite", "Run the conformance suite (the nearest golden/suite.json)");
  sub->add_option("--backends", args->backends,
                  "Comma-separated backends (" + backend_name_list() + ", name:mode); default: every backend the cases name");
  sub->add_option("--filter", args->filter, "Only cases whose scene name matches this glob");
  sub->add_option("--jobs", args->jobs, "Backend renders of one scene at a time (e.g. POV-Ray) run at once; default twice the hardware threads")
      ->capture_default_str();
  sub->add_option("--shard", args->shard, "K/N: only cases with index mod N == K-1");
  sub->add_option("--out", args->out, "Output directory (results.json, junit.xml, index.html)")
      ->capture_default_str();
  sub->add_option("--suite", args->suite, suite_option_help());
  sub->add_flag("--sandbox", args->sandbox,
                "Run backend files' renderers under bubblewrap: no network, no goldens, only their own folders (docs/security.md)");

  // adsx suite merge --out DIR SHARD_DIR...: one report from the shards' --out dirs.
  auto shards = std::make_shared<std::vector<std::string>>();
  auto merged_out = std::make_shared<std::string>("suite-out");
  auto* merge = sub->add_subcommand("merge", "Join the results of several --shard runs into one report");
  merge->add_option("shards", *shards, "The --out directories of the shard runs")->required();
  merge->add_option("--out", *merged_out, "Directory for the merged results.json, junit.xml, index.html")
      ->capture_default_str();
  merge->callback([shards, merged_out, &result] {
    const MergeSummary s = merge_suite_results(*shards, *merged_out);
    std::cerr << "suite merge: " << s.met << "/" << s.units << " units meet their expectation, "
              << s.skipped << " skipped; reports in " << *merged_out << "\n";
    result = s.all_skipped() ? exit_all_skipped : s.all_met() ? exit_ok : exit_comparison_failed;
  });
  sub->callback([sub, args, &result] {
    if (sub->got_subcommand("merge")) return;  // the merge callback has run
    result = run_suite_verb(*args);
  });
}

}  // namespace adsx::cli
