// SPDX-License-Identifier: Apache-2.0
#include "auth_throttle.hpp"

#include <algorithm>

namespace robstride_web {

using std::chrono::seconds;

std::optional<seconds> AuthThrottle::wait_for(const std::string& address, Clock::time_point now) const {
  Clock::time_point until{};
  if (failures_this_minute_ >= kFailuresPerMinute) {
    until = minute_start_ + std::chrono::minutes(1);
  }
  if (const auto it = addresses_.find(address); it != addresses_.end()) {
    until = std::max(until, it->second.blocked_until);
  }
  if (until <= now) {
    return std::nullopt;
  }
  return std::chrono::ceil<seconds>(until - now);
}

seconds AuthThrottle::failed(const std::string& address, Clock::time_point now) {
  if (failures_this_minute_ == 0 || now - minute_start_ >= std::chrono::minutes(1)) {
    minute_start_ = now;
    failures_this_minute_ = 0;
  }
  ++failures_this_minute_;
  if (addresses_.size() >= kMaxAddresses && addresses_.count(address) == 0) {
    const auto oldest = std::min_element(addresses_.begin(), addresses_.end(),
                                         [](const auto& a, const auto& b) { return a.second.last < b.second.last; });
    addresses_.erase(oldest);
  }
  Record& record = addresses_[address];
  record.last = now;
  ++record.failures;
  const int over = record.failures - kFreeFailures;
  const seconds wait = over <= 0 ? seconds(0) : std::min<seconds>(kMaxWait, seconds(1LL << std::min(over - 1, 16)));
  record.blocked_until = now + wait;
  return wait;
}

void AuthThrottle::succeeded(const std::string& address) { addresses_.erase(address); }

}  // namespace robstride_web
