#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace robstride::core {

inline constexpr std::size_t kMaxMotorsPerBus = 32;

// When each motor of a bus is due. Every motor has a fixed period (its rate)
// and a phase offset, chosen at start so that motors spread evenly over the
// shortest period instead of bursting together. Slots stay on their grid:
// a late bus thread sends each late motor once, counts the slots it missed
// as overruns, and goes on at the next slot; lateness never becomes drift.
// Fixed arrays: nothing allocates after construction.
class Schedule {
 public:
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
  // The earliest slot over all motors.
  [[nodiscard]] std::int64_t next_due_ns() const noexcept;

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
      visit(earliest, lateness);
    }
  }

 private:
  struct Slot {
    std::int64_t period_ns = 0;
    std::int64_t offset_ns = 0;
    std::int64_t due_ns = 0;
    std::uint64_t overruns = 0;
  };
  std::array<Slot, kMaxMotorsPerBus> slots_{};
  std::size_t count_ = 0;
};

}  // namespace robstride::core
