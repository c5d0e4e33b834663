// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <cstdint>

namespace robstride::rt {

// A token bucket: at most `burst` at once and `per_second` on average. What it
// holds back is counted and handed to the next call that passes, so a log or
// an event stream can say "N more". Not thread-safe: one caller.
class RateLimiter {
 public:
  RateLimiter(double per_second, double burst) : per_second_(per_second), burst_(burst), tokens_(burst) {}

  // True when one more may pass at `now_ns`; `held_back` then holds how many
  // were refused since the last one that passed.
  bool allow(std::int64_t now_ns, std::uint64_t& held_back) {
    if (last_ns_ != 0) {
      tokens_ = std::min(burst_, tokens_ + static_cast<double>(now_ns - last_ns_) * 1e-9 * per_second_);
    }
    last_ns_ = now_ns;
    if (tokens_ < 1.0) {
      ++held_back_;
      return false;
    }
    tokens_ -= 1.0;
    held_back = held_back_;
    held_back_ = 0;
    return true;
  }

 private:
  double per_second_;
  double burst_;
  double tokens_;
  std::int64_t last_ns_ = 0;
  std::uint64_t held_back_ = 0;
};

}  // namespace robstride::rt
