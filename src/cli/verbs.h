#pragma once
// The adsx command line: one file per verb, each with setup_<verb>(app, result) that
// registers its subcommand with CLI11 and, when the verb runs, stores its exit code in
// `result`. Verbs never call exit(); they throw and main() maps the exception:
//   InputError → 3 (invalid input), ExternalError → 4 (external renderer failure),
//   anything else → 5 (internal error); CLI11 parse errors → 2 (usage).
// Messages go to stderr as one line: "adsx: error: <what>".

#include "core/error.h"
#include "core/own_files.h"
#include "compare/compare.h"
#include "image/components.h"
#include "image/image.h"

#include <CLI/CLI.hpp>

#include <cctype>
#include <string>
#include <utility>
#include <vector>

namespace adsx::cli {

enum ExitCode : int {
  exit_ok = 0,
  exit_comparison_failed = 1,
  exit_usage = 2,
  exit_invalid_input = 3,
  exit_external_failure = 4,
  exit_internal_error = 5,
};

// An option whose value is one of a few names (case-insensitive), stored as its T. A
// name not in the list is invalid input (exit 3) in one line naming the option, the
// names and what was given; the help shows the default's name.
template <typename T>
CLI::Option* add_choice_option(CLI::App* sub, const std::string& flag, T& value,
                               const std::vector<std::pair<std::string, T>>& choices, const std::string& help) {
  std::string names, default_name;
  for (const auto& [name, v] : choices) {
    names += (names.empty() ? "" : ", ") + name;
    if (v == value) default_name = name;
  }
  CLI::Option* opt = sub->add_option(flag, help);
  opt->type_name("NAME")->default_str(default_name);
  opt->each([&value, choices, flag, names](const std::string& given) {
    std::string lower = given;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const auto& [name, v] : choices)
      if (name == lower) {
        value = v;
        return;
      }
    throw InputError(flag + ": expected one of " + names + ", got '" + given + "'");
  });
  return opt;
}

// --compression for a verb that writes canonical EXRs: rle (fast, the default), zip,
// zip-fast, piz, none.
inline void add_compression_option(CLI::App* sub, ExrCompression& compression) {
  add_choice_option<ExrCompression>(sub, "--compression", compression,
                                    {{"rle", ExrCompression::rle}, {"zip", ExrCompression::zip},
                                     {"zip-fast", ExrCompression::zip_fast}, {"piz", ExrCompression::piz},
                                     {"none", ExrCompression::none}},
                                    "EXR compression: rle (fast), zip (small), zip-fast (zlib level 1), piz, none");
}

// --suite's help for the verbs that read a suite file (suite/suite.h, locate_suite): the
// rule, and the file it picks from the current folder.
std::string suite_option_help();

void setup_render(CLI::App& app, int& result);
void setup_validate(CLI::App& app, int& result);
void setup_version(CLI::App& app, int& result);
void setup_compare(CLI::App& app, int& result);
void setup_diagnose(CLI::App& app, int& result);  // also `adsx mistakes`
void setup_export(CLI::App& app, int& result);
void setup_run(CLI::App& app, int& result);
void setup_trace(CLI::App& app, int& result);
void setup_suite(CLI::App& app, int& result);
void setup_grade(CLI::App& app, int& result);
void setup_golden(CLI::App& app, int& result);
void setup_bench(CLI::App& app, int& result);
void setup_init(CLI::App& app, int& result);
void setup_completion(CLI::App& app, int& result);

// The components to compare B on: those named (--component), or every one B has (its
// coverage when it has A); `absent`, when given, gets the names of those B lacks.
inline std::vector<Component> components_to_compare(const std::vector<std::string>& names, const Image& b,
                                                    std::vector<std::string>* absent = nullptr) {
  if (names.empty()) return components_in(b, absent);
  std::vector<Component> out;
  for (const std::string& c : names) out.push_back(component_from_name(c, "--component"));
  return out;
}

// adsx's own golden scenes (the diagnostic ones among them): the source tree's for a
// build-tree binary, PREFIX/share/adsx's installed; "" when there are none.
inline std::string own_scene_dir() {
  const std::string data = own_data_dir();
  return data.empty() ? "" : data + "/golden/scenes";
}

}  // namespace adsx::cli
