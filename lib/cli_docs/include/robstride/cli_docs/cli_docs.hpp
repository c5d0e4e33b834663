// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <CLI/CLI.hpp>
#include <span>
#include <string>
#include <string_view>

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

// A bash completion script for `app`: subcommands, options and their fixed choices. Where
// `motor_lister` is not empty, words that name motors complete from its output (one per line).
// `helpers`: shell text put before the completion function (functions the lister calls).
std::string bash_completion(const CLI::App& app, std::string_view name, std::string_view motor_lister = {},
                            std::string_view helpers = {});

}  // namespace robstride::cli_docs
