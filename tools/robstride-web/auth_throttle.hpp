// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <optional>
#include <string>

namespace robstride_web {

// Wrong tokens, limited per address and in all, so that reconnecting does not buy guesses.
// An address gets kFreeFailures wrong tokens; then each more doubles its wait (1 s, 2 s, … up
// to kMaxWait). Across all addresses at most kFailuresPerMinute wrong tokens a minute are
// weighed at all: past that, every address waits for the minute to pass, the rightful operator
// too (told so), which a spread-out guesser can cause but never turn into guesses. The right
// token clears its address. Bounded: kMaxAddresses are remembered, the least recent forgotten.
class AuthThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kFreeFailures = 5;
  static constexpr std::chrono::seconds kMaxWait{300};
  static constexpr int kFailuresPerMinute = 60;
  static constexpr std::size_t kMaxAddresses = 1024;

  // How long `address` must wait before a token is weighed; nothing when it may try now.
  [[nodiscard]] std::optional<std::chrono::seconds> wait_for(const std::string& address, Clock::time_point now) const;
  // A wrong token from `address`: its wait from now (zero while it has free failures left).
  std::chrono::seconds failed(const std::string& address, Clock::time_point now);
  void succeeded(const std::string& address);

 private:
  struct Record {
    int failures = 0;
    Clock::time_point blocked_until{};
    Clock::time_point last{};
  };
  std::map<std::string, Record> addresses_;
  Clock::time_point minute_start_{};
  int failures_this_minute_ = 0;
};

}  // namespace robstride_web
