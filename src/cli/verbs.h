#pragma once
// The adsx command line: one file per verb, each with setup_<verb>(app, result) that
// registers its subcommand with CLI11 and, when the verb runs, stores its exit code in
// `result`. Verbs never call exit(); they throw and main() maps the exception:
//   InputError → 3 (invalid input), ExternalError → 4 (external renderer failure),
//   anything else → 5 (internal error); CLI11 parse errors → 2 (usage).
// Messages go to stderr as one line: "adsx: error: <what>".

#include <CLI/CLI.hpp>

namespace adsx::cli {

enum ExitCode : int {
  exit_ok = 0,
  exit_comparison_failed = 1,
  exit_usage = 2,
  exit_invalid_input = 3,
  exit_external_failure = 4,
  exit_internal_error = 5,
};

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

}  // namespace adsx::cli
