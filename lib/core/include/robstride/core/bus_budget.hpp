// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace robstride::core {

// Every motor period costs one command frame and its reply.
inline constexpr unsigned kFramesPerPeriod = 2;

struct BudgetMotor {
  std::string name;
  double rate_hz = 0;
  bool standard_frames = false;  // the MIT protocol: 11-bit frames, shorter on the wire
};

struct BudgetInput {
  std::string bus;
  std::uint32_t bitrate = 1'000'000;
  double max_load = 0.8;  // fraction of the bitrate the schedule may use
  std::vector<BudgetMotor> motors;
  // RobStride's USB-CAN adapter (serial:PATH): its tty's baud, whose link each frame also crosses; 0 for
  // SocketCAN.
  std::uint32_t serial_baud = 0;
};

struct BusBudget {
  double bits_per_second = 0;
  double load = 0;         // fraction of the bitrate
  double serial_load = 0;  // fraction of the serial link, each way (0 without one)
  bool fits = false;
  std::string arithmetic;  // the sum, line by line, for --check and for the refusal
};

// Worst case: every frame an 8-byte frame with maximal stuffing and intermission: 160 bits
// extended (the private protocol), 135 standard (the MIT protocol). What is left is room for admin frames. Through the
// serial adapter each command crosses the link one way and its reply the other, 17 bytes of 10 bits (8N1) each: both
// the bus and the link must fit.
BusBudget compute_budget(const BudgetInput& input);

}  // namespace robstride::core
