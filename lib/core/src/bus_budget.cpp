// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/bus_budget.hpp"

#include <fmt/format.h>

#include "robstride/can/frame_bits.hpp"

namespace robstride::core {

BusBudget compute_budget(const BudgetInput& input) {
  constexpr unsigned kBits = can::kWorstCaseExtendedFrameBits;
  BusBudget budget;
  budget.arithmetic =
      fmt::format("bus {} at {} bit/s: each motor period is {} frames (command + reply) of at most {} bits\n",
                  input.bus, input.bitrate, kFramesPerPeriod, kBits);
  for (const BudgetMotor& m : input.motors) {
    const double bits = m.rate_hz * kFramesPerPeriod * kBits;
    budget.bits_per_second += bits;
    budget.arithmetic += fmt::format("  {:<16} {:>6.0f} Hz x {} x {} bits = {:>9.0f} bit/s\n", m.name, m.rate_hz,
                                     kFramesPerPeriod, kBits, bits);
  }
  budget.load = budget.bits_per_second / input.bitrate;
  budget.fits = budget.load <= input.max_load;
  budget.arithmetic += fmt::format("  total {:.0f} bit/s = {:.1f} % of {} bit/s; limit {:.0f} %",
                                   budget.bits_per_second, budget.load * 100.0, input.bitrate, input.max_load * 100.0);
  if (budget.fits) {
    budget.arithmetic += fmt::format(": fits, {:.0f} bit/s left for admin frames",
                                     input.max_load * input.bitrate - budget.bits_per_second);
  } else {
    budget.arithmetic +=
        fmt::format(": over by {:.0f} bit/s; lower rate_hz, move motors to another bus, or raise max_load",
                    budget.bits_per_second - input.max_load * input.bitrate);
  }
  return budget;
}

}  // namespace robstride::core
