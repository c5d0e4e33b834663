// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace robstride::cli_docs {

// One entry of FILES or EXAMPLES: an installed path or a command line, and what it is.
struct ManPageEntry {
  std::string_view term;
  std::string_view text;
};

// What the page says beyond the options (plain text, no roff). Paths are installed ones: the
// page is read on a robot, not in a checkout.
struct ManPageText {
  std::string_view summary;                // the NAME line after the dash
  std::string_view description;            // what it is for
  std::span<const ManPageEntry> files;     // FILES, one entry per path
  std::span<const ManPageEntry> examples;  // EXAMPLES, one entry per command line
  std::string_view see_also;               // e.g. "robstrided(8), candump(1)"
};

// A man page (roff, section `section`) of `app` and every subcommand, with its options and the
// app's footer as EXIT STATUS.
std::string man_page(const CLI::App& app, std::string_view name, int section, std::string_view version,
                     const ManPageText& text);

// Adds the hidden --man-page flag that prints man_page() and exits (the build generates the page
// with it); `text` must outlive the parse.
void add_man_page_flag(CLI::App& app, std::string_view name, int section, std::string_view version,
                       const ManPageText& text);

// Where the completion finds values beyond an option's fixed choices.
struct CompletionSources {
  // Words that name motors (positionals "motor" and "motors") complete from this shell command's
  // output, one per line; nothing when empty.
  std::string_view motor_lister;
  // Shell text put before the completion function (the functions the listers call).
  std::string_view helpers;
  // An option ("--direct") or positional ("param") → shell words to offer; may hold $(command).
  std::map<std::string, std::string> values;
  // While one of these options is on the line, motors are not named by the daemon's motor names
  // (--direct: a motor is a CAN id), so the motor lister is not asked.
  std::vector<std::string> no_motor_names_with;
};

// A bash completion script for `app`: subcommands, options, their fixed choices and values, and
// each positional's choices by its place on the line.
std::string bash_completion(const CLI::App& app, std::string_view name, const CompletionSources& sources = {});

}  // namespace robstride::cli_docs
