#pragma once
// The adsx command line: one file per verb, each with setup_<verb>(app, result) that
// registers its subcommand with CLI11 and, when the verb runs, stores its exit code in
// `result`. Verbs never call exit(); they throw and main() maps the exception:
//   InputError → 3 (invalid input), ExternalError → 4 (external renderer failure),
//   anything else → 5 (internal error); CLI11 parse errors → 2 (usage).
// Messages go to stderr as one line: "adsx: error: <what>".

#include "image/image.h"

#include <CLI/CLI.hpp>

#include <map>
#include <string>

namespace adsx::cli {

enum ExitCode : int {
  exit_ok = 0,
  exit_comparison_failed = 1,
  exit_usage = 2,
  exit_invalid_input = 3,
  exit_external_failure = 4,
  exit_internal_error = 5,
};

// --compression for a verb that writes canonical EXRs: rle (fast, the default), zip,
// zip-fast, piz, none.
inline void add_compression_option(CLI::App* sub, ExrCompression& compression) {
  const std::map<std::string, ExrCompression> compressions = {
      {"none", ExrCompression::none}, {"rle", ExrCompression::rle},
      {"zip", ExrCompression::zip}, {"zip-fast", ExrCompression::zip_fast},
      {"piz", ExrCompression::piz}};
  sub->add_option("--compression", compression, "EXR compression: rle (fast), zip (small), zip-fast (zlib level 1), piz, none")
      ->transform(CLI::CheckedTransformer(compressions, CLI::ignore_case))
      ->capture_default_str();
}

// --suite's help for the verbs that read a suite file (suite/suite.h, locate_suite): the
// rule, and the file it picks from the current folder.
std::string suite_option_help();

void setup_render(CLI::App& app, int& result);
void setup_validate(CLI::App& app, int& result);
void setup_version(CLI::App& app, int& result);
void setup_compare(CLI::App& app, int& result);
void setup_export(CLI::App& app, int& result);
void setup_run(CLI::App& app, int& result);
void setup_trace(CLI::App& app, int& result);
void setup_suite(CLI::App& app, int& result);
void setup_golden(CLI::App& app, int& result);
void setup_bench(CLI::App& app, int& result);
void setup_init(CLI::App& app, int& result);
void setup_completion(CLI::App& app, int& result);

}  // namespace adsx::cli
