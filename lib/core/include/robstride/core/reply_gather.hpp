// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "robstride/core/schedule.hpp"

namespace robstride::core {

// When to take a cycle's replies together. A cycle of several motors completes only with its
// last reply, so waking for each earlier one buys nothing but a wake-up: the bus thread leaves
// the port out of its wait until the cycle's round trip has passed, and takes them all in one
// step. The round trip is learned per cycle size: a cycle that was complete at its deadline
// tries an earlier one next time (by a step that doubles while they keep coming), and one that
// was not sets it to when its last reply came, the port watched again meanwhile. The deadline
// is never past the members' next slots (the wait's own deadline), so every command still goes
// out with every reply that arrived before it.
class ReplyGather {
 public:
  // The deadline for a cycle of `members` replies opened at `opened_ns`; 0 when its replies are
  // to be taken as they come (one member, or no round trip learned yet).
  [[nodiscard]] std::int64_t deadline_ns(std::size_t members, std::int64_t opened_ns) const noexcept {
    const Learned& l = learned_[members];
    return members < 2 || l.round_trip_ns == 0 ? 0 : opened_ns + l.round_trip_ns;
  }
  // A cycle of `members` completed `round_trip_ns` after it opened; `late`: it was still
  // waiting at the first step at or after its deadline (or had none).
  void completed(std::size_t members, std::int64_t round_trip_ns, bool late) noexcept;

 private:
  // The first try earlier is 1/256 of the round trip (2 µs of a 0.5 ms one), the largest 1/8.
  static constexpr int kFirstStepShift = 8;
  static constexpr int kLastStepShift = 3;
  struct Learned {
    std::int64_t round_trip_ns = 0;
    int hits = 0;  // cycles in a row complete at their deadline
  };
  std::array<Learned, kMaxMotorsPerBus + 1> learned_{};
};

}  // namespace robstride::core
