// SPDX-License-Identifier: Apache-2.0
#include "command_suggestion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace robstridectl {

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<std::string> command_names(const CLI::App& app, bool visible_only) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (!visible_only || !sub->get_group().empty()) {
      names.push_back(sub->get_name());
    }
  }
  return names;
}

std::optional<UnknownCommand> unknown_command(const CLI::App& app, const std::vector<std::string>& args) {
  const CLI::App* current = &app;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.starts_with("-")) {
      const std::string name = arg.substr(0, arg.find('='));
      const CLI::Option* option = current->get_option_no_throw(name);
      option = option != nullptr ? option : app.get_option_no_throw(name);
      const bool takes_value = option != nullptr && option->get_type_size() != 0 && arg.find('=') == std::string::npos;
      i += takes_value ? 1 : 0;
      continue;
    }
    const std::vector<std::string> names = command_names(*current, false);
    if (names.empty()) {
      return std::nullopt;  // a command's own arguments
    }
    if (std::find(names.begin(), names.end(), arg) == names.end()) {
      return UnknownCommand{current, arg};
    }
    current = current->get_subcommand(arg);
  }
  return std::nullopt;
}

std::string unknown_command_message(const UnknownCommand& unknown) {
  const CLI::App& parent = *unknown.parent;
  const std::vector<std::string> names = command_names(parent, true);
  std::string nearest;
  std::size_t best = std::max<std::size_t>(2, unknown.word.size() / 3) + 1;
  for (const std::string& name : names) {
    const std::size_t distance = name.starts_with(unknown.word) ? 0 : edit_distance(unknown.word, name);
    if (distance < best) {
      best = distance;
      nearest = name;
    }
  }
  const std::string path = parent.get_parent() == nullptr ? "" : parent.get_name() + " ";
  std::string message = fmt::format("robstridectl: '{}{}' is not a command", path, unknown.word);
  if (!nearest.empty()) {
    message += fmt::format("; did you mean '{}{}'?", path, nearest);
  }
  message += fmt::format("\nCommands: {}\n(robstridectl help {}COMMAND says more)\n", fmt::join(names, ", "), path);
  return message;
}

}  // namespace robstridectl
