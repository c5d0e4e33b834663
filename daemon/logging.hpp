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

// At most `burst` lines at once and `per_second` on average; what is held back
// is counted and said with the next line that passes.
class LogLimiter {
 public:
  LogLimiter(double per_second, double burst) : per_second_(per_second), burst_(burst), tokens_(burst) {}

  // True when a line may be logged at `now_ns`; `suppressed` then holds how
  // many were held back since the last one that passed.
  bool allow(std::int64_t now_ns, std::uint64_t& suppressed);

 private:
  double per_second_;
  double burst_;
  double tokens_;
  std::int64_t last_ns_ = 0;
  std::uint64_t held_back_ = 0;
};

}  // namespace robstrided
