// SPDX-License-Identifier: Apache-2.0
#include "logging.hpp"

#include <pthread.h>
#include <spdlog/async.h>
#include <spdlog/sinks/stdout_color_sinks.h>

namespace robstrided {

std::optional<spdlog::level::level_enum> parse_log_level(const std::string& name) {
  const auto level = spdlog::level::from_str(name);
  // from_str answers "off" for anything it does not know.
  if (level == spdlog::level::off && name != "off") {
    return std::nullopt;
  }
  return level;
}

std::shared_ptr<spdlog::logger> make_logger(spdlog::level::level_enum level) {
  spdlog::init_thread_pool(8192, 1, [] { pthread_setname_np(pthread_self(), "log"); });
  auto sink = std::make_shared<spdlog::sinks::stdout_color_sink_mt>();
  auto logger = std::make_shared<spdlog::async_logger>("robstrided", sink, spdlog::thread_pool(),
                                                       spdlog::async_overflow_policy::overrun_oldest);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
  spdlog::flush_every(std::chrono::seconds(1));
  return logger;
}

}  // namespace robstrided
