// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <spdlog/spdlog.h>

#include <optional>
#include <string>
#include <variant>

namespace robstrided {

struct DaemonOptions {
  std::string config_path;
  bool check = false;  // validate, print each bus's budget and exit
  // --domain or ROBSTRIDE_DOMAIN: over the configuration's dds.domain.
  std::optional<int> domain;
  spdlog::level::level_enum log_level = spdlog::level::info;
};

// robstrided's command line, its --help, --version and --man-page. Either the options to run
// with, or the exit status when there is nothing to run (help printed, or a usage error said).
std::variant<DaemonOptions, int> parse_command_line(int argc, char** argv);

}  // namespace robstrided
