// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/feedback_trust.hpp"

#include <algorithm>
#include <cmath>

namespace robstride::core {

bool FeedbackTrust::reachable(float position, float last, std::int64_t now_ns) const noexcept {
  if (!trusted_) {
    return std::isfinite(position);
  }
  // The farthest the motor can have moved since the last trusted reply, with two periods of slack for
  // replies that arrive bunched; a wrap from +position_max to -position_max is no jump.
  const double elapsed_s = static_cast<double>(now_ns - trusted_ns_) * 1e-9 + 2.0 / rate_hz_;
  const double reach = velocity_max_ * elapsed_s + kSlackRad;
  const double span = 2.0 * position_max_;
  const double jump = std::fabs(static_cast<double>(position) - last);
  return std::min(jump, std::fabs(span - jump)) <= reach;
}

FeedbackTrust::Verdict FeedbackTrust::judge(float position, float last, std::int64_t now_ns) noexcept {
  const bool expected_jump = jump_window_ > 0;
  if (expected_jump) {
    --jump_window_;
  }
  if (!reachable(position, last, now_ns)) {
    if (expected_jump && std::isfinite(position)) {
      jump_window_ = 0;
      in_a_row_ = 0;
      trusted_ = true;
      trusted_ns_ = now_ns;
      return Verdict::trusted;
    }
    if (++in_a_row_ < kFaultAfter) {
      return Verdict::dropped;
    }
    forget();
    return Verdict::fault;
  }
  in_a_row_ = 0;
  trusted_ = true;
  trusted_ns_ = now_ns;
  return Verdict::trusted;
}

}  // namespace robstride::core
