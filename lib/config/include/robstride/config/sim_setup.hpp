// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "robstride/config/yaml_reader.hpp"
#include "robstride/sim/motor_config.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace robstride::config {

// What a scheduled fault does to a motor (or the wire) at a given time.
enum class FaultAction : std::uint8_t {
  inject,       // latch a fault: `fault` names it
  silent,       // the motor stops answering for `duration_s` (0: for good)
  power_cycle,  // the motor reboots
  temperature,  // the winding jumps to `value` °C
  bus_voltage,  // the supply becomes `value` V
  load_torque,  // an external load of `value` N·m
  bus_off,      // the whole bus goes bus-off for `duration_s`
  host_stall,   // the host's port hangs for `duration_s`, stalling its bus thread (watchdog tests)
};

struct ScheduledFault {
  double at_s = 0;
  std::uint8_t motor_id = 0;  // 0 for bus-wide actions
  FaultAction action = FaultAction::inject;
  sim::InjectedFault fault = sim::InjectedFault::encoder;
  double value = 0;
  double duration_s = 0;
};

struct MotorWireFaults {
  std::uint8_t motor_id;
  sim::WireFaults faults;
};

struct SimSetup {
  sim::SimBusConfig bus;
  sim::WireFaults wire;
  std::vector<MotorWireFaults> motor_wire;  // faults on what one motor sends
  std::vector<sim::MotorConfig> motors;
  std::vector<ScheduledFault> faults;
};

SimSetup load_sim_setup(const std::string& path);
SimSetup parse_sim_setup(const std::string& yaml_text, const std::string& source_name);

// Adds the motors of `setup` to `bus` with their wire faults.
void add_motors(sim::SimBus& bus, const SimSetup& setup);

// Schedules every fault of `setup` on `bus`, `start_ns` being time 0.
void schedule_faults(sim::SimBus& bus, const std::vector<ScheduledFault>& faults, std::int64_t start_ns);

}  // namespace robstride::config
