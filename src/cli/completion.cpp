// adsx completion bash: a bash completion script for every verb and option, made from the
// command line's own definition (so it cannot drift from it). Installed by the package as
// share/bash-completion/completions/adsx; for a build tree:
//   source <(build/adsx completion bash)

#include "cli/verbs.h"
#include "core/error.h"

#include <iostream>
#include <memory>
#include <string>

namespace adsx::cli {

namespace {

// "--a --b" for the long and short options of one (sub)command.
std::string option_words(const CLI::App& app) {
  std::string words;
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& name : opt->get_lnames()) words += " --" + name;
    for (const std::string& name : opt->get_snames()) words += " -" + name;
  }
  return words;
}

std::string subcommand_words(CLI::App& app) {
  std::string words;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) words += " " + sub->get_name();
  return words;
}

// One case arm per verb path ("suite", "suite merge"): its subcommands and options.
void arms(CLI::App& app, const std::string& path, std::string& out) {
  out += "    \"" + path + "\") words=\"" + subcommand_words(app) + option_words(app) + "\" ;;\n";
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    arms(*sub, path.empty() ? sub->get_name() : path + " " + sub->get_name(), out);
}

std::string bash_script(CLI::App& root) {
  std::string out =
      "# bash completion for adsx (made by `adsx completion bash`)\n"
      "_adsx() {\n"
      "  local cur=${COMP_WORDS[COMP_CWORD]} path=\"\" words w i\n"
      "  # The verb path: the words before the cursor that are not options or values.\n"
      "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      "    w=${COMP_WORDS[i]}\n"
      "    case \" $(_adsx_words \"$path\") \" in *\" $w \"*) [[ $w != -* ]] && path=${path:+$path }$w ;; esac\n"
      "  done\n"
      "  words=$(_adsx_words \"$path\")\n"
      "  if [[ $cur == -* || -n $words ]]; then COMPREPLY=($(compgen -W \"$words\" -- \"$cur\")); fi\n"
      "  [[ ${#COMPREPLY[@]} -eq 0 && $cur != -* ]] && COMPREPLY=($(compgen -f -- \"$cur\"))\n"
      "  return 0\n"
      "}\n"
      "_adsx_words() {\n"
      "  local words=\"\"\n"
      "  case \"$1\" in\n";
  arms(root, "", out);
  out +=
      "  esac\n"
      "  echo \"$words\"\n"
      "}\n"
      "complete -o filenames -F _adsx adsx\n";
  return out;
}

}  // namespace

void setup_completion(CLI::App& app, int& result) {
  auto shell = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("completion", "Print a shell completion script (bash): source <(adsx completion bash)");
  sub->add_option("shell", *shell, "The shell (bash)")->required()->check(CLI::IsMember({"bash"}));
  // The callback owns `shell`: CLI11 writes the parsed value into it.
  sub->callback([shell, &app, &result] {
    std::cout << bash_script(app);
    result = exit_ok;
  });
}

}  // namespace adsx::cli
