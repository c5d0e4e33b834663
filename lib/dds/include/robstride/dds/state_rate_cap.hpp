// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

namespace robstride::dds {

// dds.state_rate_hz as a cap on one bus's state samples: a token bucket in ns of credit, a sample
// costing one period (1 / state_rate_hz). It holds two, so that a cycle a little early is not
// pushed onto a grid of the publisher's own. Credit accrues 1/kCatchUp faster than time: cycles
// that come at the cap (a grouped bus at its motors' rate) would otherwise refill it no faster
// than they spend it, and credit spent once without a cycle (a burst after a host stall) would
// hold every later cycle back by as much, for good.
class StateRateCap {
 public:
  static constexpr std::int64_t kCatchUp = 20;

  explicit StateRateCap(std::int64_t period_ns) noexcept : period_ns_(period_ns), credit_ns_(2 * period_ns) {}

  // Credit for the time since the last call (the first call finds the bucket full).
  void accrue(std::int64_t now_ns) noexcept;
  [[nodiscard]] bool allows() const noexcept { return credit_ns_ >= period_ns_; }
  // A sample went out: it costs one period, allowed or not (a flush, a quiet bus).
  void spend() noexcept;
  // When the credit for one sample is there, if nothing is spent before.
  [[nodiscard]] std::int64_t due_ns() const noexcept;

 private:
  std::int64_t period_ns_;
  std::int64_t credit_ns_;
  std::int64_t credit_time_ns_ = 0;
};

}  // namespace robstride::dds
