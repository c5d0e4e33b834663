// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/sim/physics.hpp"

namespace robstride::sim {

// Firmware behaviours that differ between firmware versions and field reports
// (reference §A14, §A16 item 4). Defaults follow current firmware and the
// observations that a driver must survive.
struct Quirks {
  bool ignore_run_mode_while_enabled = true;  // run_mode writes while enabled are dropped
  bool ignore_zero_in_pp = true;              // type 6 does nothing in PP mode
  bool save_replies_with_type0 = false;       // false: type 2 per the manual; true: device-id frame (MotorBridge)
  bool active_report_single_shot = false;     // one report frame, then quiet (LeRobot's observation)
  bool announce_at_boot = true;               // unsolicited type-0 frame after power-up
  bool old_firmware_feedback = false;         // active reports as type 2 instead of type 24
  bool pp_separate_deceleration = false;      // PP decelerates with dcc_set instead of acc_set
  bool ignore_set_id = false;                 // a type-7 set-id is dropped: the motor stays at its id
  std::int64_t reply_latency_ns = 250'000;
};

struct FaultThresholds {
  double over_temperature = 145.0;  // °C, fault (latched)
  double warning_temperature = 135.0;
  double under_voltage = 12.0;  // V
  double stall_seconds = 2.0;   // saturated torque with the rotor stopped this long: stall
};

struct MotorConfig {
  std::uint8_t id = 0x7F;  // factory default
  // The protocol it speaks at power-up (a switch takes effect at the next power cycle), and how
  // its MIT-protocol status replies lay out bytes 6–7 (both layouts are documented).
  protocol::Protocol protocol = protocol::Protocol::private_can;
  protocol::mit::StatusLayout mit_status_layout = protocol::mit::StatusLayout::flags_and_temperature12;
  protocol::ModelSpec spec;
  protocol::Uid uid{};
  protocol::FirmwareVersion version;
  PhysicsParams physics;
  Quirks quirks;
  FaultThresholds thresholds;
  double bus_voltage = 48.0;
};

// A motor of `model` with id `id`: the model's ranges, plausible physics, a
// uid derived from the id, a firmware version of the model's numbering.
MotorConfig default_motor_config(protocol::Model model, std::uint8_t id);

}  // namespace robstride::sim
