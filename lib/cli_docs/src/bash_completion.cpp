// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <vector>

#include "robstride/cli_docs/cli_docs.hpp"

namespace robstride::cli_docs {

namespace {

struct Level {
  std::vector<std::string> words;              // subcommands and options offered here
  std::map<std::string, std::string> choices;  // option → its fixed values
  bool takes_motors = false;
};

// "TEXT:{spread,grouped}" → "spread grouped"; "" when the type lists no choices.
std::string choices_of(const CLI::Option& option) {
  const std::string type = option.get_type_name();
  const auto open = type.find('{');
  const auto close = type.rfind('}');
  if (open == std::string::npos || close == std::string::npos || close < open) {
    return {};
  }
  std::string inside = type.substr(open + 1, close - open - 1);
  std::replace(inside.begin(), inside.end(), ',', ' ');
  return inside;
}

void collect(const CLI::App& app, const std::string& path, std::map<std::string, Level>& levels) {
  Level& level = levels[path];
  // Hidden commands and options (an empty group) are the build's, not the user's.
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); })) {
    level.words.push_back(sub->get_name());
    collect(*sub, path + "/" + sub->get_name(), levels);
  }
  for (const CLI::Option* option : app.get_options([](const CLI::Option* o) { return !o->get_group().empty(); })) {
    if (option->get_name(true) == "motor" || option->get_name(true) == "motors") {
      level.takes_motors = true;
    }
    std::string first;
    for (const auto& l : option->get_lnames()) {
      level.words.push_back("--" + l);
      if (first.empty()) {
        first = level.words.back();
      }
    }
    for (const auto& s : option->get_snames()) {
      level.words.push_back("-" + s);
    }
    if (const std::string values = choices_of(*option); !values.empty() && !first.empty()) {
      level.choices[first] = values;
    }
  }
}

std::string identifier(std::string_view name) {
  std::string out(name);
  std::replace(out.begin(), out.end(), '-', '_');
  return out;
}

}  // namespace

std::string bash_completion(const CLI::App& app, std::string_view name, std::string_view motor_lister,
                            std::string_view helpers) {
  std::map<std::string, Level> levels;
  collect(app, "", levels);
  std::string paths;
  std::string choices;
  std::string words;
  std::string motors;
  for (const auto& [path, level] : levels) {
    if (!path.empty()) {
      paths += fmt::format("      \"{}\") path=\"{}\" ;;\n", path, path);
    }
    words += fmt::format("    \"{}\") words=\"{}\" ;;\n", path, fmt::join(level.words, " "));
    for (const auto& [option, values] : level.choices) {
      choices += fmt::format("    \"{}|{}\") words=\"{}\" ;;\n", path, option, values);
    }
    if (level.takes_motors && !motor_lister.empty()) {
      motors += fmt::format("\"{}\"|", path);
    }
  }
  const std::string fn = "_" + identifier(name) + "_complete";
  std::string out = fmt::format(
      "# bash completion for {0}, generated from its command line ({0} completion bash)\n"
      "{5}"
      "{1}() {{\n"
      "  local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}} path=\"\" words=\"\" i\n"
      "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      "    case \"$path/${{COMP_WORDS[i]}}\" in\n"
      "{2}"
      "    esac\n"
      "  done\n"
      "  case \"$path|$prev\" in\n"
      "{3}"
      "  esac\n"
      "  if [[ -z $words ]]; then\n"
      "    case \"$path\" in\n"
      "{4}"
      "    esac\n",
      name, fn, paths, choices, words, helpers);
  if (!motors.empty()) {
    motors.pop_back();
    out += fmt::format(
        "    case \"$path\" in\n"
        "      {}) [[ $cur == -* ]] || words=\"$words $({} 2>/dev/null)\" ;;\n"
        "    esac\n",
        motors, motor_lister);
  }
  out += fmt::format(
      "  fi\n"
      "  mapfile -t COMPREPLY < <(compgen -W \"$words\" -- \"$cur\")\n"
      "}}\n"
      "complete -o default -F {} {}\n",
      fn, name);
  return out;
}

}  // namespace robstride::cli_docs
