// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "robstride/core/frame_guard.hpp"
#include "robstride/core/limits.hpp"

namespace robstride::core {

// What one trusted position means for the position envelope of a running motor.
struct PositionFinding {
  bool crossed = false;   // it just went from inside the limits to past one
  bool report = false;    // ... and a crossing was not reported in the last second
  bool act = false;       // past a limit by more than the margin: on_position_limit acts, towards `limit`
  bool released = false;  // back within half the margin while on_position_limit acted
  float limit = 0;        // the limit crossed (the position clamped into the limits)
};

// The position envelope's view of one motor: which limit its trusted position is past or near
// (the frame guard cuts every push further out from there), since when it is past one (the pull
// back ramps up from then), and when on_position_limit has to act or may stop.
class PositionWatch {
 public:
  static constexpr std::int64_t kReportIntervalNs = 1'000'000'000;

  // `lookahead_s`: how long a frame stands (until the next clock slot) plus how old its feedback is.
  PositionWatch(float margin, float approach_band, float lookahead_s) noexcept
      : margin_(margin), approach_band_(approach_band), lookahead_s_(lookahead_s) {}

  // A trusted `position` and `velocity` at `now_ns`; `running` for an enabled motor that holds
  // torque, `acting` while on_position_limit acts.
  PositionFinding observe(const MotorLimits& limits, float position, float velocity, std::int64_t now_ns, bool running,
                          bool acting) noexcept;
  // A motor enabled where it stands: one past a limit is pulled back softly first.
  void restart_pull(std::int64_t now_ns) noexcept { past_since_ns_ = now_ns; }

  [[nodiscard]] LimitSide side() const noexcept { return side_; }
  [[nodiscard]] LimitSide approach() const noexcept { return approach_; }
  [[nodiscard]] std::int64_t past_since_ns() const noexcept { return past_since_ns_; }

 private:
  float margin_;
  float approach_band_;
  float lookahead_s_;
  LimitSide side_ = LimitSide::inside;
  LimitSide approach_ = LimitSide::inside;
  std::int64_t past_since_ns_ = 0;
  std::int64_t next_report_ns_ = 0;
};

}  // namespace robstride::core
