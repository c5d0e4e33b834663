// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/position_watch.hpp"

#include <algorithm>

namespace robstride::core {

PositionFinding PositionWatch::observe(const MotorLimits& limits, float position, float velocity, std::int64_t now_ns,
                                       bool running, bool acting) noexcept {
  const LimitSide was = side_;
  const LimitSides sides = limit_sides(position, velocity, lookahead_s_, limits, approach_band_);
  side_ = sides.side;
  approach_ = sides.approach;
  PositionFinding found;
  found.limit = std::clamp(position, limits.position_min, limits.position_max);
  found.crossed = was == LimitSide::inside && side_ != LimitSide::inside;
  if (found.crossed) {
    past_since_ns_ = now_ns;
  }
  if (!running) {
    found.crossed = false;
    return found;
  }
  if (found.crossed && now_ns >= next_report_ns_) {
    next_report_ns_ = now_ns + kReportIntervalNs;
    found.report = true;
  }
  const bool beyond_margin = position > limits.position_max + margin_ || position < limits.position_min - margin_;
  const bool within_half =
      position <= limits.position_max + margin_ / 2 && position >= limits.position_min - margin_ / 2;
  found.act = !acting && beyond_margin;
  found.released = acting && within_half;
  return found;
}

}  // namespace robstride::core
