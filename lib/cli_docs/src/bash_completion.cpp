// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <vector>

#include "robstride/cli_docs/cli_docs.hpp"

namespace robstride::cli_docs {

namespace {

struct Positional {
  std::string name;
  std::string values;  // shell words, or "" when it has none to offer
  bool motors = false;
  bool repeats = false;  // takes every word from here on
};

struct Level {
  std::vector<std::string> words;              // subcommands and options offered here
  std::map<std::string, std::string> choices;  // option → the values it offers
  std::vector<std::string> with_value;         // options that take the next word as their value
  std::vector<Positional> positionals;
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

std::string values_of(const CLI::Option& option, const std::string& name, const CompletionSources& sources) {
  if (const auto it = sources.values.find(name); it != sources.values.end()) {
    return it->second;
  }
  return choices_of(option);
}

void collect_option(const CLI::Option& option, const CompletionSources& sources, Level& level) {
  if (!option.nonpositional()) {
    const std::string name = option.get_name();
    level.positionals.push_back(Positional{name, values_of(option, name, sources), name == "motor" || name == "motors",
                                           option.get_items_expected_max() > 1});
    return;
  }
  std::vector<std::string> names;
  for (const auto& l : option.get_lnames()) {
    names.push_back("--" + l);
  }
  for (const auto& s : option.get_snames()) {
    names.push_back("-" + s);
  }
  level.words.insert(level.words.end(), names.begin(), names.end());
  if (option.get_type_size_max() > 0) {
    level.with_value.insert(level.with_value.end(), names.begin(), names.end());
  }
  if (!names.empty()) {
    if (const std::string values = values_of(option, names.front(), sources); !values.empty()) {
      level.choices[names.front()] = values;
    }
  }
}

void collect(const CLI::App& app, const std::string& path, const CompletionSources& sources,
             std::map<std::string, Level>& levels) {
  Level& level = levels[path];
  // Hidden commands and options (an empty group) are the build's, not the user's.
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); })) {
    level.words.push_back(sub->get_name());
    collect(*sub, path + "/" + sub->get_name(), sources, levels);
  }
  for (const CLI::Option* option : app.get_options([](const CLI::Option* o) { return !o->get_group().empty(); })) {
    collect_option(*option, sources, level);
  }
}

std::string identifier(std::string_view name) {
  std::string out(name);
  std::replace(out.begin(), out.end(), '-', '_');
  return out;
}

// The case patterns of positional place `index` at `path`: that place, or (repeats) every later one.
std::string place_patterns(const std::string& path, std::size_t index, bool repeats) {
  if (!repeats) {
    return fmt::format("\"{}#{}\"", path, index);
  }
  constexpr std::size_t kPlaces = 32;  // no command line names more motors than that
  std::vector<std::string> patterns;
  for (std::size_t i = index; i < index + kPlaces; ++i) {
    patterns.push_back(fmt::format("\"{}#{}\"", path, i));
  }
  return fmt::format("{}", fmt::join(patterns, " | "));
}

// The script's parts, one case branch per line.
struct Parts {
  std::string paths, skips, choices, words, places, plain;
};

Parts parts_of(const std::map<std::string, Level>& levels, const CompletionSources& sources) {
  Parts p;
  for (const auto& [path, level] : levels) {
    if (!path.empty()) {
      p.paths += fmt::format("      \"{}\") path=\"{}\" npos=0; continue ;;\n", path, path);
    }
    if (!level.with_value.empty()) {
      std::vector<std::string> patterns;
      for (const auto& option : level.with_value) {
        patterns.push_back(fmt::format("\"{}|{}\"", path, option));
      }
      p.skips += fmt::format("      {}) ((i++)) ;;\n", fmt::join(patterns, " | "));
    }
    p.words += fmt::format("    \"{}\") words=\"{}\" ;;\n", path, fmt::join(level.words, " "));
    for (const auto& [option, values] : level.choices) {
      p.choices += fmt::format("    \"{}|{}\") words=\"{}\" valued=1 ;;\n", path, option, values);
    }
    // An option's value that nothing lists (a file, a number) is not a place for subcommands.
    std::vector<std::string> open;
    for (const auto& option : level.with_value) {
      if (level.choices.count(option) == 0) {
        open.push_back(fmt::format("\"{}|{}\"", path, option));
      }
    }
    if (!open.empty()) {
      p.choices += fmt::format("    {}) valued=1 ;;\n", fmt::join(open, " | "));
    }
    for (std::size_t i = 0; i < level.positionals.size(); ++i) {
      const Positional& pos = level.positionals[i];
      std::string offer;
      if (pos.motors && !sources.motor_lister.empty()) {
        offer = fmt::format("[[ -n $plain ]] || words=\"$words $({} 2>/dev/null)\"", sources.motor_lister);
      } else if (!pos.values.empty()) {
        offer = fmt::format("words=\"$words {}\"", pos.values);
      } else {
        continue;
      }
      p.places += fmt::format("        {}) {} ;;\n", place_patterns(path, i, pos.repeats), offer);
    }
  }
  for (const auto& option : sources.no_motor_names_with) {
    p.plain += fmt::format("      {0} | {0}=*) plain=1 ;;\n", option);
  }
  return p;
}

}  // namespace

std::string bash_completion(const CLI::App& app, std::string_view name, const CompletionSources& sources) {
  std::map<std::string, Level> levels;
  collect(app, "", sources, levels);
  const Parts p = parts_of(levels, sources);
  const std::string fn = "_" + identifier(name) + "_complete";
  // Walks the words typed so far: subcommands set the path, an option with a value skips it, and
  // every other word is the next positional's (npos counts them), so each place offers its own.
  return fmt::format(
      "# bash completion for {0}, generated from its command line ({0} completion bash)\n"
      "{1}"
      "{2}() {{\n"
      "  local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}} path=\"\" words=\"\" i npos=0 "
      "plain=\"\" valued=\"\"\n"
      "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      "    case \"$path/${{COMP_WORDS[i]}}\" in\n"
      "{3}"
      "    esac\n"
      "    case \"${{COMP_WORDS[i]}}\" in\n"
      "{4}"
      "    esac\n"
      "    case \"$path|${{COMP_WORDS[i]}}\" in\n"
      "{5}"
      "      *\\|-*) ;;\n"
      "      *) ((npos++)) ;;\n"
      "    esac\n"
      "  done\n"
      "  case \"$path|$prev\" in\n"
      "{6}"
      "  esac\n"
      "  if [[ -z $valued ]]; then\n"
      "    case \"$path\" in\n"
      "{7}"
      "    esac\n"
      "    if [[ $cur != -* ]]; then\n"
      "      case \"$path#$npos\" in\n"
      "{8}"
      "      esac\n"
      "    fi\n"
      "  fi\n"
      "  mapfile -t COMPREPLY < <(compgen -W \"$words\" -- \"$cur\")\n"
      "}}\n"
      "complete -o default -F {2} {0}\n",
      name, sources.helpers, fn, p.paths, p.plain, p.skips, p.choices, p.words, p.places);
}

}  // namespace robstride::cli_docs
