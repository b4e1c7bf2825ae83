// adsx: plumbing only. Each verb lives in its own file (verbs.h); this file parses the
// command line and turns exceptions into the documented exit codes.

#include "cli/verbs.h"
#include "exporters/common/process.h"
#include "core/error.h"

#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>

namespace {

void print_error(const std::string& what) {
  std::string line = what;
  for (char& c : line)
    if (c == '\n') c = ' ';
  std::cerr << "adsx: error: " << line << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace adsx::cli;
  adsx::end_children_on_interrupt();  // Ctrl-C leaves no renderer running (exporters/common/process.h)
  CLI::App app{"adsx: cross-validation harness for the ambient/diffuse/specular lighting model"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every verb");
  app.set_version_flag("--version", std::string("adsx ") + ADSX_VERSION,
                       "Print the adsx version (adsx version: also its libraries')");
  int result = exit_ok;
#ifdef ADSX_VERB_RENDER
  setup_render(app, result);
#endif
#ifdef ADSX_VERB_VALIDATE
  setup_validate(app, result);
#endif
#ifdef ADSX_VERB_VERSION
  setup_version(app, result);
#endif
#ifdef ADSX_VERB_COMPARE
  setup_compare(app, result);
#endif
#ifdef ADSX_VERB_DIAGNOSE
  setup_diagnose(app, result);
#endif
#ifdef ADSX_VERB_EXPORT
  setup_export(app, result);
#endif
#ifdef ADSX_VERB_RUN
  setup_run(app, result);
#endif
#ifdef ADSX_VERB_TRACE
  setup_trace(app, result);
#endif
#ifdef ADSX_VERB_SUITE
  setup_suite(app, result);
#endif
#ifdef ADSX_VERB_GRADE
  setup_grade(app, result);
#endif
#ifdef ADSX_VERB_GOLDEN
  setup_golden(app, result);
#endif
#ifdef ADSX_VERB_BENCH
  setup_bench(app, result);
#endif
#ifdef ADSX_VERB_INIT
  setup_init(app, result);
#endif
#ifdef ADSX_VERB_COMPLETION
  setup_completion(app, result);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message
    return exit_usage;
  } catch (const adsx::InputError& e) {
    print_error(e.what());
    return exit_invalid_input;
  } catch (const adsx::ExternalError& e) {
    print_error(e.what());
    return exit_external_failure;
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return exit_internal_error;
  } catch (const std::exception& e) {
    print_error(std::string("internal error: ") + e.what());
    return exit_internal_error;
  }
  return result;
}
