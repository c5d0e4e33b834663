// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/bus_budget.hpp"

#include <fmt/format.h>

#include <cmath>

#include "robstride/can/frame_bits.hpp"
#include "robstride/can/serial_framing.hpp"

namespace robstride::core {

namespace {

constexpr unsigned kSerialBitsPerByte = 10;  // 8N1: a start bit, eight data bits, a stop bit
// The USB-serial chip (CH340/CH341) hands data over once per full-speed USB frame: up to 1 ms each way.
constexpr double kUsbLatencyS = 0.001;

void add_serial_link(const BudgetInput& input, BusBudget& budget) {
  constexpr auto kFrameBits = static_cast<double>(can::kAtFrameMaxBytes * kSerialBitsPerByte);
  double rate = 0;
  for (const BudgetMotor& m : input.motors) {
    rate += m.rate_hz;
  }
  const double each_way = rate * kFrameBits;
  budget.serial_load = each_way / input.serial_baud;
  budget.fits = budget.fits && budget.serial_load <= input.max_load;
  budget.arithmetic += fmt::format(
      "\n  serial link at {} baud: {:.0f} frames/s each way (commands out, replies back) x {:.0f} bits = {:.0f} "
      "bit/s = {:.1f} % each way; limit {:.0f} %{}",
      input.serial_baud, rate, kFrameBits, each_way, budget.serial_load * 100.0, input.max_load * 100.0,
      budget.serial_load <= input.max_load ? "" : ": over; lower rate_hz or use a SocketCAN adapter");
  // Not a load but a delay: a reply comes back at the earliest one USB latency and one link frame each way
  // after its command. A motor whose period is shorter gets its replies after its next frame went out.
  const double round_trip_s = 2 * (kUsbLatencyS + kFrameBits / input.serial_baud);
  budget.arithmetic += fmt::format(
      "\n  adapter latency: up to {:.1f} ms of USB each way, so a reply comes {:.1f} ms after its command at "
      "the earliest",
      kUsbLatencyS * 1e3, round_trip_s * 1e3);
  for (const BudgetMotor& m : input.motors) {
    if (1.0 / m.rate_hz < round_trip_s) {
      budget.arithmetic += fmt::format(
          "\n  {}: its period ({:.2f} ms) is shorter: its replies arrive after its next frame and count as missed; "
          "rate_hz {:.0f} or less avoids it",
          m.name, 1e3 / m.rate_hz, std::floor(1.0 / round_trip_s));
    }
  }
}

}  // namespace

BusBudget compute_budget(const BudgetInput& input) {
  BusBudget budget;
  budget.arithmetic = fmt::format(
      "bus {} at {} bit/s: each motor period is {} frames (command + reply) of at most {} bits ({} for an "
      "MIT-protocol motor's 11-bit frames)\n",
      input.bus, input.bitrate, kFramesPerPeriod, can::kWorstCaseExtendedFrameBits, can::kWorstCaseStandardFrameBits);
  for (const BudgetMotor& m : input.motors) {
    const unsigned frame = m.standard_frames ? can::kWorstCaseStandardFrameBits : can::kWorstCaseExtendedFrameBits;
    const double bits = m.rate_hz * kFramesPerPeriod * frame;
    budget.bits_per_second += bits;
    budget.arithmetic += fmt::format("  {:<16} {:>6.0f} Hz x {} x {} bits = {:>9.0f} bit/s\n", m.name, m.rate_hz,
                                     kFramesPerPeriod, frame, bits);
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
  if (input.serial_baud > 0) {
    add_serial_link(input, budget);
  }
  return budget;
}

}  // namespace robstride::core
