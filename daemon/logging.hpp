// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <string>

namespace robstrided {

// "trace", "debug", "info", "warn", "error", "critical", "off".
std::optional<spdlog::level::level_enum> parse_log_level(const std::string& name);

// An asynchronous logger to stdout (the journal under systemd): the threads
// that log never wait for the terminal or the journal.
std::shared_ptr<spdlog::logger> make_logger(spdlog::level::level_enum level);

}  // namespace robstrided
