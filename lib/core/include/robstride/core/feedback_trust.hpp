// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace robstride::core {

// Whether a reply's position is one the motor can have reached since the last trusted one. A
// single jump is dropped (a damaged frame, a reply bunched behind others); several in a row mean
// the motor is not where the daemon thinks, or another node speaks for it: a fault.
class FeedbackTrust {
 public:
  static constexpr std::uint32_t kFaultAfter = 3;
  static constexpr float kSlackRad = 0.05F;  // encoder quantisation and timestamp jitter
  // Replies after a frame move that may still be on the old track: those in flight when it was sent,
  // at the slowest reply latency and fastest rate the daemon runs.
  static constexpr std::uint32_t kJumpWindowReplies = 32;

  enum class Verdict : std::uint8_t { trusted, dropped, fault };

  // `velocity_max` and `position_max` are the model's; positions wrap inside ±position_max.
  FeedbackTrust(double velocity_max, double position_max, double rate_hz) noexcept
      : velocity_max_(velocity_max), position_max_(position_max), rate_hz_(rate_hz) {}

  // A reply reports `position` at `now_ns`; `last` is the position of the trusted track.
  Verdict judge(float position, float last, std::int64_t now_ns) noexcept;
  // The position frame moved, the motor may have rebooted, or its fault was cleared: the next
  // finite position starts a new track.
  void forget() noexcept {
    trusted_ = false;
    in_a_row_ = 0;
  }
  // The daemon itself moved the position frame (a zero, zero_sta, add_offset). Replies still in
  // flight report the old frame and stay on the track; the first one off it starts the new track,
  // once, within the next kJumpWindowReplies replies. A forged reply in that window can only start
  // a track the motor's next real replies then contradict: a fault, not a move.
  void expect_jump() noexcept { jump_window_ = kJumpWindowReplies; }
  [[nodiscard]] bool trusted() const noexcept { return trusted_; }

 private:
  [[nodiscard]] bool reachable(float position, float last, std::int64_t now_ns) const noexcept;

  double velocity_max_;
  double position_max_;
  double rate_hz_;
  bool trusted_ = false;
  std::int64_t trusted_ns_ = 0;
  std::uint32_t in_a_row_ = 0;
  std::uint32_t jump_window_ = 0;
};

}  // namespace robstride::core
