// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace robstridectl {

struct UnknownCommand {
  const CLI::App* parent = nullptr;  // the app, or a command with subcommands (param, security)
  std::string word;
};

// The first word of the command line that should name a subcommand but does not (option values
// skipped), or nothing.
std::optional<UnknownCommand> unknown_command(const CLI::App& app, const std::vector<std::string>& args);

// The sentence for it: what was typed, the nearest subcommand when one is close, and the list.
std::string unknown_command_message(const UnknownCommand& unknown);

// The subcommand names of `app`, in their order; with `visible_only`, not the hidden ones (man,
// completion: the build's).
std::vector<std::string> command_names(const CLI::App& app, bool visible_only);

}  // namespace robstridectl
