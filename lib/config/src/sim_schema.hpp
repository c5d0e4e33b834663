// SPDX-License-Identifier: Apache-2.0
#pragma once

// The pieces of the simulator's YAML schema that the daemon's configuration
// reuses for its `interface: sim` buses.

#include <cstdint>
#include <string>

#include "robstride/config/sim_setup.hpp"
#include "robstride/config/yaml_reader.hpp"

namespace robstride::config {

std::uint8_t read_motor_id(const YamlReader& r, const YAML::Node& node, const std::string& path);
protocol::Model read_model(const YamlReader& r, const YAML::Node& node, const std::string& path);
void read_ranges(const YamlReader& r, const YAML::Node& node, const std::string& path, protocol::Model model,
                 protocol::Ranges& ranges);
sim::WireFaults read_wire_faults(const YamlReader& r, const YAML::Node& wire, const std::string& path);
// bus_voltage, quirks, physics, wire_faults and faults of one motor.
void read_motor_sim(const YamlReader& r, const YAML::Node& node, const std::string& path, sim::MotorConfig& config,
                    SimSetup& setup);
// bitrate, seed, tx_queue_frames and wire_faults of a bus.
void read_bus_sim(const YamlReader& r, const YAML::Node& node, const std::string& path, SimSetup& setup);

}  // namespace robstride::config
