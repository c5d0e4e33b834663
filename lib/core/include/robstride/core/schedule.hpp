// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>

#include "robstride/core/named.hpp"

namespace robstride::core {

inline constexpr std::size_t kMaxMotorsPerBus = 32;

// How the motors of one bus share its time.
enum class SchedulePlan : std::uint8_t {
  spread,   // each motor at its own phase: frames evenly over the period, one wake-up per motor
  grouped,  // every motor at phase 0: all due in one tick go back to back, their replies taken together
};

inline constexpr std::array<Named<SchedulePlan>, 2> kSchedulePlans{{
    {SchedulePlan::spread, "spread"},
    {SchedulePlan::grouped, "grouped"},
}};
constexpr std::string_view schedule_plan_name(SchedulePlan plan) noexcept { return name_in(kSchedulePlans, plan); }
constexpr std::optional<SchedulePlan> schedule_plan_named(std::string_view name) noexcept {
  return value_in(kSchedulePlans, name);
}

// One motor's timing: its clock polls at `clock_hz`; a frame out of turn (a setpoint-triggered
// one) may go whenever the last frame is at least 1 / `max_hz` old.
struct SlotTiming {
  double clock_hz = 100;
  double max_hz = 100;
};

// When each motor of a bus is due. Every motor has a fixed period (its clock
// rate) and a phase offset, chosen at start: spread evenly over the shortest
// period, or all at 0 (grouped). Slots stay on their grid: a late bus thread
// sends each late motor once, counts the slots it missed as overruns, and goes
// on at the next slot; lateness never becomes drift. A frame sent out of turn
// restarts its motor's clock from that frame. Fixed arrays: nothing allocates
// after construction.
class Schedule {
 public:
  Schedule(std::span<const SlotTiming> timings, std::int64_t start_ns, SchedulePlan plan) noexcept;
  // Clock-only motors, spread: each sends at exactly its rate.
  Schedule(std::span<const double> rates_hz, std::int64_t start_ns) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] std::int64_t period_ns(std::size_t motor) const noexcept { return slots_[motor].period_ns; }
  [[nodiscard]] std::int64_t offset_ns(std::size_t motor) const noexcept { return slots_[motor].offset_ns; }
  [[nodiscard]] std::int64_t due_ns(std::size_t motor) const noexcept { return slots_[motor].due_ns; }
  [[nodiscard]] std::uint64_t overruns(std::size_t motor) const noexcept { return slots_[motor].overruns; }
  // Moves every slot to the grid that starts at `start_ns` (the thread that
  // runs the schedule starts later than it was built), keeping the counts.
  void rebase(std::int64_t start_ns) noexcept {
    for (std::size_t i = 0; i < count_; ++i) {
      slots_[i].due_ns = start_ns + slots_[i].offset_ns;
    }
  }
  // The time between two slots: the shortest period over the motors (spread), or that period
  // (grouped).
  [[nodiscard]] std::int64_t spacing_ns() const noexcept { return spacing_ns_; }
  // Rebases to the first time at or after `now_ns` that is `phase` (0 to 1) of a spacing past a
  // whole number of spacings of the clock: schedules begun at other times share one grid.
  void start_on_grid(std::int64_t now_ns, double phase) noexcept;
  // The earliest slot over all motors.
  [[nodiscard]] std::int64_t next_due_ns() const noexcept;

  // The earliest a frame out of turn may go for `motor` (its max rate since its last frame).
  [[nodiscard]] std::int64_t earliest_ns(std::size_t motor) const noexcept {
    return slots_[motor].sent_ns + slots_[motor].min_gap_ns;
  }
  // A frame went out of turn at `now_ns` (at or after earliest_ns): the clock's next poll is a period later.
  void sent_out_of_turn(std::size_t motor, std::int64_t now_ns) noexcept {
    slots_[motor].sent_ns = now_ns;
    slots_[motor].due_ns = now_ns + slots_[motor].period_ns;
  }

  // Calls visit(motor, lateness_ns) for every motor whose slot has come by
  // `now_ns`, in slot order, and moves each to its next slot after `now_ns`.
  template <typename Visitor>
  void take_due(std::int64_t now_ns, Visitor&& visit) noexcept {
    while (true) {
      std::size_t earliest = count_;
      for (std::size_t i = 0; i < count_; ++i) {
        if (slots_[i].due_ns <= now_ns && (earliest == count_ || slots_[i].due_ns < slots_[earliest].due_ns)) {
          earliest = i;
        }
      }
      if (earliest == count_) {
        return;
      }
      Slot& s = slots_[earliest];
      const std::int64_t lateness = now_ns - s.due_ns;
      const std::int64_t missed = lateness / s.period_ns;  // whole slots that passed unserved
      s.overruns += static_cast<std::uint64_t>(missed);
      s.due_ns += (missed + 1) * s.period_ns;
      s.sent_ns = now_ns;
      visit(earliest, lateness);
    }
  }

 private:
  struct Slot {
    std::int64_t period_ns = 0;
    std::int64_t min_gap_ns = 0;
    std::int64_t offset_ns = 0;
    std::int64_t due_ns = 0;
    std::int64_t sent_ns = std::numeric_limits<std::int64_t>::min() / 2;  // no frame yet
    std::uint64_t overruns = 0;
  };
  std::array<Slot, kMaxMotorsPerBus> slots_{};
  std::size_t count_ = 0;
  std::int64_t spacing_ns_ = 1;
};

}  // namespace robstride::core
