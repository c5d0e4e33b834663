// SPDX-License-Identifier: Apache-2.0
#include "robstride/config/sim_setup.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <array>

#include "robstride/core/named.hpp"
#include "robstride/protocol/models.hpp"
#include "sim_schema.hpp"

namespace robstride::config {

namespace {

constexpr std::array<core::Named<sim::InjectedFault>, 6> kFaultNames{{
    {sim::InjectedFault::over_temperature, "over_temperature"},
    {sim::InjectedFault::under_voltage, "under_voltage"},
    {sim::InjectedFault::over_current, "over_current"},
    {sim::InjectedFault::encoder, "encoder"},
    {sim::InjectedFault::uncalibrated, "uncalibrated"},
    {sim::InjectedFault::stall, "stall"},
}};

constexpr std::array<core::Named<FaultAction>, 8> kActionNames{{
    {FaultAction::inject, "inject"},
    {FaultAction::silent, "silent"},
    {FaultAction::power_cycle, "power_cycle"},
    {FaultAction::temperature, "temperature"},
    {FaultAction::bus_voltage, "bus_voltage"},
    {FaultAction::load_torque, "load_torque"},
    {FaultAction::bus_off, "bus_off"},
    {FaultAction::host_stall, "host_stall"},
}};

constexpr std::array<core::Named<protocol::Protocol>, 2> kProtocolNames{{
    {protocol::Protocol::private_can, "private"},
    {protocol::Protocol::mit, "mit"},
}};

constexpr std::array<core::Named<protocol::mit::StatusLayout>, 2> kStatusLayoutNames{{
    {protocol::mit::StatusLayout::flags_and_temperature12, "flags"},
    {protocol::mit::StatusLayout::temperature16, "temperature16"},
}};

void read_quirks(const YamlReader& r, const YAML::Node& node, const std::string& path, sim::Quirks& q) {
  r.only_keys(
      node, path,
      {"ignore_run_mode_while_enabled", "ignore_zero_in_pp", "save_replies_with_type0", "active_report_single_shot",
       "announce_at_boot", "old_firmware_feedback", "pp_separate_deceleration", "ignore_set_id", "reply_latency_us"});
  q.ignore_run_mode_while_enabled =
      r.flag(node, "ignore_run_mode_while_enabled", path, q.ignore_run_mode_while_enabled);
  q.ignore_zero_in_pp = r.flag(node, "ignore_zero_in_pp", path, q.ignore_zero_in_pp);
  q.save_replies_with_type0 = r.flag(node, "save_replies_with_type0", path, q.save_replies_with_type0);
  q.active_report_single_shot = r.flag(node, "active_report_single_shot", path, q.active_report_single_shot);
  q.announce_at_boot = r.flag(node, "announce_at_boot", path, q.announce_at_boot);
  q.old_firmware_feedback = r.flag(node, "old_firmware_feedback", path, q.old_firmware_feedback);
  q.pp_separate_deceleration = r.flag(node, "pp_separate_deceleration", path, q.pp_separate_deceleration);
  q.ignore_set_id = r.flag(node, "ignore_set_id", path, q.ignore_set_id);
  const double latency_us = r.number(node, "reply_latency_us", path, static_cast<double>(q.reply_latency_ns) / 1e3);
  if (latency_us < 0) {
    r.fail(node["reply_latency_us"], path + ".reply_latency_us", "must not be negative");
  }
  q.reply_latency_ns = static_cast<std::int64_t>(latency_us * 1e3);
}

void read_physics(const YamlReader& r, const YAML::Node& node, const std::string& path, sim::PhysicsParams& p) {
  r.only_keys(node, path,
              {"inertia", "viscous_damping", "coulomb_friction", "winding_resistance", "thermal_resistance",
               "thermal_capacity", "ambient_temperature", "load_torque", "hard_stops"});
  p.inertia = r.number(node, "inertia", path, p.inertia);
  p.viscous_damping = r.number(node, "viscous_damping", path, p.viscous_damping);
  p.coulomb_friction = r.number(node, "coulomb_friction", path, p.coulomb_friction);
  p.winding_resistance = r.number(node, "winding_resistance", path, p.winding_resistance);
  p.thermal_resistance = r.number(node, "thermal_resistance", path, p.thermal_resistance);
  p.thermal_capacity = r.number(node, "thermal_capacity", path, p.thermal_capacity);
  p.ambient_temperature = r.number(node, "ambient_temperature", path, p.ambient_temperature);
  p.load_torque = r.number(node, "load_torque", path, p.load_torque);
  if (p.inertia <= 0 || p.thermal_capacity <= 0 || p.thermal_resistance <= 0) {
    r.fail(node, path, "inertia, thermal_capacity and thermal_resistance must be positive");
  }
  if (p.coulomb_friction < 0 || p.viscous_damping < 0) {
    r.fail(node, path, "coulomb_friction and viscous_damping must not be negative");
  }
  if (const YAML::Node stops = node["hard_stops"]) {
    const std::string stops_path = path + ".hard_stops";
    if (!stops.IsSequence() || stops.size() != 2) {
      r.fail(stops, stops_path, "expected [MIN, MAX] in rad, the joint's travel");
    }
    p.hard_stop_min = r.value<double>(stops[0], stops_path, "a number of radians");
    p.hard_stop_max = r.value<double>(stops[1], stops_path, "a number of radians");
    if (!(p.hard_stop_min < 0 && p.hard_stop_max > 0)) {
      r.fail(stops, stops_path,
             fmt::format("[{}, {}] must hold the joint's start at 0: MIN below 0, MAX above it", p.hard_stop_min,
                         p.hard_stop_max));
    }
  }
}

ScheduledFault read_fault(const YamlReader& r, const YAML::Node& node, const std::string& path, std::uint8_t motor) {
  r.only_keys(node, path, {"at", "inject", "action", "value", "duration"});
  ScheduledFault f;
  f.motor_id = motor;
  if (!node["at"]) {
    r.fail(node, path, "missing 'at' (seconds after start)");
  }
  f.at_s = r.number(node, "at", path, 0.0);
  f.duration_s = r.number(node, "duration", path, 0.0);
  f.value = r.number(node, "value", path, 0.0);
  if (node["inject"]) {
    f.action = FaultAction::inject;
    f.fault = r.choice(node["inject"], path + ".inject", "fault", kFaultNames);
  } else if (node["action"]) {
    f.action = r.choice(node["action"], path + ".action", "action", kActionNames);
  } else {
    r.fail(node, path, "needs 'inject: FAULT' or 'action: ACTION'");
  }
  if (f.at_s < 0 || f.duration_s < 0) {
    r.fail(node, path, "'at' and 'duration' must not be negative");
  }
  return f;
}

}  // namespace

std::uint8_t read_motor_id(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  const int id = r.value<int>(node, path, "a motor id from 1 to 127");
  if (id < 1 || id > 127) {
    r.fail(node, path, fmt::format("motor id {} is outside 1..127", id));
  }
  return static_cast<std::uint8_t>(id);
}

protocol::Model read_model(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  const auto name = r.value<std::string>(node, path, "a model name");
  const auto model = protocol::model_named(name);
  if (!model) {
    r.fail(node, path, fmt::format("unknown model '{}' (known: {})", name, protocol::model_name_list()));
  }
  return *model;
}

void read_ranges(const YamlReader& r, const YAML::Node& node, const std::string& path, protocol::Model model,
                 protocol::Ranges& ranges) {
  r.only_keys(node, path, {"position", "velocity", "torque", "kp", "kd", "current"});
  ranges.position_max = static_cast<float>(r.number(node, "position", path, ranges.position_max));
  ranges.velocity_max = static_cast<float>(r.number(node, "velocity", path, ranges.velocity_max));
  ranges.torque_max = static_cast<float>(r.number(node, "torque", path, ranges.torque_max));
  ranges.kp_max = static_cast<float>(r.number(node, "kp", path, ranges.kp_max));
  ranges.kd_max = static_cast<float>(r.number(node, "kd", path, ranges.kd_max));
  ranges.current_max = static_cast<float>(r.number(node, "current", path, ranges.current_max));
  if (!(ranges.position_max > 0 && ranges.velocity_max > 0 && ranges.torque_max > 0 && ranges.kp_max > 0 &&
        ranges.kd_max > 0 && ranges.current_max > 0)) {
    r.fail(node, path, "every range must be a positive number");
  }
  const protocol::Ranges widest = protocol::widest_documented_ranges(model);
  const std::pair<const char*, std::pair<float, float>> checks[] = {
      {"position", {ranges.position_max, widest.position_max}},
      {"velocity", {ranges.velocity_max, widest.velocity_max}},
      {"torque", {ranges.torque_max, widest.torque_max}},
      {"kp", {ranges.kp_max, widest.kp_max}},
      {"kd", {ranges.kd_max, widest.kd_max}},
      {"current", {ranges.current_max, widest.current_max}},
  };
  for (const auto& [key, values] : checks) {
    if (values.first > values.second) {
      r.fail(node[key] ? node[key] : node, child_path(path, key),
             fmt::format("{} is beyond every documented {} range of the {} ({}): the motor cannot scale it",
                         values.first, key, protocol::model_name(model), values.second));
    }
  }
}

sim::WireFaults read_wire_faults(const YamlReader& r, const YAML::Node& wire, const std::string& path) {
  r.only_keys(wire, path, {"drop", "corrupt", "duplicate", "delay", "delay_ms"});
  sim::WireFaults f;
  f.drop = r.probability(wire, "drop", path);
  f.corrupt = r.probability(wire, "corrupt", path);
  f.duplicate = r.probability(wire, "duplicate", path);
  f.delay = r.probability(wire, "delay", path);
  f.delay_ns = static_cast<std::int64_t>(r.number(wire, "delay_ms", path, 2.0) * 1e6);
  return f;
}

void read_motor_sim(const YamlReader& r, const YAML::Node& node, const std::string& path, sim::MotorConfig& config,
                    SimSetup& setup) {
  config.bus_voltage = r.number(node, "bus_voltage", path, config.bus_voltage);
  if (const YAML::Node p = node["protocol"]) {
    config.protocol = r.choice(p, path + ".protocol", "protocol", kProtocolNames);
  }
  if (const YAML::Node layout = node["mit_status_layout"]) {
    config.mit_status_layout = r.choice(layout, path + ".mit_status_layout", "MIT status layout", kStatusLayoutNames);
  }
  if (const YAML::Node q = node["quirks"]) {
    read_quirks(r, q, path + ".quirks", config.quirks);
  }
  if (const YAML::Node p = node["physics"]) {
    read_physics(r, p, path + ".physics", config.physics);
  }
  if (const YAML::Node wire = node["wire_faults"]) {
    setup.motor_wire.push_back(MotorWireFaults{config.id, read_wire_faults(r, wire, path + ".wire_faults")});
  }
  if (const YAML::Node faults = node["faults"]) {
    if (!faults.IsSequence()) {
      r.fail(faults, path + ".faults", "expected a list of scheduled faults");
    }
    for (std::size_t k = 0; k < faults.size(); ++k) {
      setup.faults.push_back(read_fault(r, faults[k], fmt::format("{}.faults[{}]", path, k), config.id));
    }
  }
}

void read_bus_sim(const YamlReader& r, const YAML::Node& node, const std::string& path, SimSetup& setup) {
  if (node["bitrate"]) {
    const double bitrate = r.number(node, "bitrate", path, 1'000'000);
    if (bitrate != 1'000'000 && bitrate != 500'000 && bitrate != 250'000 && bitrate != 125'000) {
      r.fail(node["bitrate"], child_path(path, "bitrate"),
             "RobStride motors run at 1000000, 500000, 250000 or 125000 bit/s");
    }
    setup.bus.bitrate = static_cast<std::uint32_t>(bitrate);
  }
  setup.bus.seed = static_cast<std::uint64_t>(r.number(node, "seed", path, 1));
  const double queue = r.number(node, "tx_queue_frames", path, 32);
  if (queue < 1 || queue > 4096) {
    r.fail(node["tx_queue_frames"], child_path(path, "tx_queue_frames"), "must be from 1 to 4096");
  }
  setup.bus.tx_queue_frames = static_cast<std::size_t>(queue);
  if (const YAML::Node wire = node["wire_faults"]) {
    setup.wire = read_wire_faults(r, wire, child_path(path, "wire_faults"));
  }
}

namespace {

SimSetup read_setup(const YamlReader& r, const YAML::Node& root) {
  SimSetup setup;
  r.only_keys(root, "", {"name", "bitrate", "seed", "tx_queue_frames", "wire_faults", "motors"});
  setup.bus.name = r.text(root, "name", "", setup.bus.name);
  read_bus_sim(r, root, "", setup);
  const YAML::Node motors = root["motors"];
  if (!motors || !motors.IsSequence() || motors.size() == 0) {
    r.fail(motors ? motors : root, "motors", "expected a list of at least one motor");
  }
  for (std::size_t i = 0; i < motors.size(); ++i) {
    const YAML::Node m = motors[i];
    const std::string path = fmt::format("motors[{}]", i);
    r.only_keys(m, path,
                {"id", "model", "protocol", "mit_status_layout", "bus_voltage", "quirks", "physics", "faults", "ranges",
                 "wire_faults"});
    if (!m["id"] || !m["model"]) {
      r.fail(m, path, "every motor needs 'id' and 'model'");
    }
    const std::uint8_t id = read_motor_id(r, m["id"], path + ".id");
    const protocol::Model model = read_model(r, m["model"], path + ".model");
    for (const auto& other : setup.motors) {
      if (other.id == id) {
        r.fail(m["id"], path + ".id", fmt::format("motor id {} is used twice on this bus", id));
      }
    }
    sim::MotorConfig config = sim::default_motor_config(model, id);
    if (const YAML::Node ranges = m["ranges"]) {
      read_ranges(r, ranges, path + ".ranges", config.spec.model, config.spec.ranges);
    }
    read_motor_sim(r, m, path, config, setup);
    setup.motors.push_back(config);
  }
  return setup;
}

}  // namespace

SimSetup parse_sim_setup(const std::string& yaml_text, const std::string& source_name) {
  return read_setup(YamlReader(source_name), parse_yaml(yaml_text, source_name));
}

SimSetup load_sim_setup(const std::string& path) {
  return parse_sim_setup(read_text_file(path, "simulator configuration"), path);
}

void add_motors(sim::SimBus& bus, const SimSetup& setup) {
  for (const auto& motor : setup.motors) {
    bus.add_motor(motor);
  }
  bus.set_wire_faults(setup.wire);
  for (const auto& [id, faults] : setup.motor_wire) {
    bus.set_motor_wire_faults(id, faults);
  }
}

void schedule_faults(sim::SimBus& bus, const std::vector<ScheduledFault>& faults, std::int64_t start_ns) {
  for (const ScheduledFault& f : faults) {
    const auto at = start_ns + static_cast<std::int64_t>(f.at_s * 1e9);
    const auto duration = static_cast<std::int64_t>(f.duration_s * 1e9);
    bus.post(
        [f, duration](sim::SimBus& b, std::int64_t now) {
          sim::Motor* m = b.motor(f.motor_id);
          switch (f.action) {
            case FaultAction::bus_off:
              b.bus_off(duration);
              return;
            case FaultAction::host_stall:
              b.stall_host(duration);
              return;
            case FaultAction::inject:
              if (m != nullptr) {
                m->inject_fault(f.fault, now);
              }
              return;
            case FaultAction::silent:
              if (m != nullptr) {
                m->set_silent(true);
                if (duration > 0) {
                  b.post([id = f.motor_id](sim::SimBus& bb, std::int64_t) { bb.motor(id)->set_silent(false); },
                         now + duration);
                }
              }
              return;
            case FaultAction::power_cycle:
              if (m != nullptr) {
                m->power_cycle(now);
              }
              return;
            case FaultAction::temperature:
              if (m != nullptr) {
                m->set_temperature(f.value);
              }
              return;
            case FaultAction::bus_voltage:
              if (m != nullptr) {
                m->set_bus_voltage(f.value);
              }
              return;
            case FaultAction::load_torque:
              if (m != nullptr) {
                m->set_load_torque(f.value);
              }
              return;
          }
        },
        at);
  }
}

}  // namespace robstride::config
