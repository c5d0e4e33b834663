// SPDX-License-Identifier: Apache-2.0
#include "robstride/config/daemon_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "robstride/can/interfaces.hpp"
#include "robstride/can/serial_port.hpp"
#include "robstride/core/param_policy.hpp"
#include "robstride/core/schedule.hpp"
#include "robstride/protocol/identifier.hpp"
#include "robstride/protocol/parameters.hpp"
#include "sim_schema.hpp"

namespace robstride::config {

namespace {

// Ceilings of the two watchdogs: past these a stopped client or daemon goes unnoticed too long.
constexpr int kMaxCommandTimeoutMs = 5'000;
constexpr int kMaxMotorCanTimeoutMs = 10'000;
// Bus and motor names; with ":ID" a BUS:ID still fits the IDL's string<63> fields.
constexpr std::size_t kMaxNameLength = 48;

// trigger setpoint: the clock polls at least this often when no min_rate_hz is given.
constexpr double kDefaultMinRateHz = 20;

// Bus and motor names become DDS topic and field names: keep them to the
// characters ROS 2 names allow.
bool valid_name(const std::string& name) {
  return !name.empty() && std::islower(static_cast<unsigned char>(name[0])) != 0 &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return std::islower(static_cast<unsigned char>(c)) != 0 ||
                  std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '_';
         });
}

std::string read_name(const YamlReader& r, const YAML::Node& map, const std::string& path) {
  if (!map["name"]) {
    r.fail(map, path, "missing 'name'");
  }
  std::string name = r.text(map, "name", path, "");
  if (name.size() > kMaxNameLength) {
    r.fail(map["name"], child_path(path, "name"),
           fmt::format("'{}' is {} characters; names are at most {} (the DDS interface bounds them)", name, name.size(),
                       kMaxNameLength));
  }
  if (!valid_name(name)) {
    r.fail(map["name"], child_path(path, "name"),
           fmt::format("'{}' must start with a lower-case letter and hold only a-z, 0-9 and _ (it names DDS topics)",
                       name));
  }
  return name;
}

std::uint8_t read_host_id(const YamlReader& r, const YAML::Node& bus, const std::string& path) {
  if (!bus["host_id"]) {
    return protocol::kDefaultHostId;
  }
  const int id = r.value<int>(bus["host_id"], child_path(path, "host_id"), "a host id from 0 to 255 (e.g. 0xFD)");
  if (id < 0 || id > 255 || id == protocol::kDeviceIdReplyMarker) {
    r.fail(bus["host_id"], child_path(path, "host_id"),
           fmt::format("host id {} must be 0..255 and not 0xFE (the device-id reply marker)", id));
  }
  return static_cast<std::uint8_t>(id);
}

void read_limits(const YamlReader& r, const YAML::Node& node, const std::string& path, core::MotorSettings& m) {
  r.only_keys(node, path, {"position", "velocity", "torque", "current", "kp", "kd"});
  core::MotorLimits& l = m.limits;
  if (const YAML::Node pos = node["position"]) {
    if (!pos.IsSequence() || pos.size() != 2) {
      r.fail(pos, child_path(path, "position"), "expected [min, max] in rad");
    }
    l.position_min = r.value<float>(pos[0], child_path(path, "position") + "[0]", "a number");
    l.position_max = r.value<float>(pos[1], child_path(path, "position") + "[1]", "a number");
  }
  l.velocity = static_cast<float>(r.number(node, "velocity", path, l.velocity));
  l.torque = static_cast<float>(r.number(node, "torque", path, l.torque));
  l.current = static_cast<float>(r.number(node, "current", path, l.current));
  l.kp = static_cast<float>(r.number(node, "kp", path, l.kp));
  l.kd = static_cast<float>(r.number(node, "kd", path, l.kd));
  if (const auto why = core::limits_problem(l, m.spec.ranges)) {
    r.fail(node, path, *why);
  }
}

void read_hold(const YamlReader& r, const YAML::Node& motor, const std::string& path, core::MotorSettings& m) {
  const core::HoldGains model = core::default_hold_gains(m.spec.ranges);
  m.hold = core::HoldGains{std::min(model.kp, m.limits.kp), std::min(model.kd, m.limits.kd)};
  const YAML::Node node = motor["hold"];
  const std::string hold_path = child_path(path, "hold");
  if (node) {
    r.only_keys(node, hold_path, {"kp", "kd"});
    m.hold.kp = static_cast<float>(r.number(node, "kp", hold_path, m.hold.kp));
    m.hold.kd = static_cast<float>(r.number(node, "kd", hold_path, m.hold.kd));
  }
  const YAML::Node where = node ? node : motor;
  if (!(m.hold.kp > 0 && m.hold.kp <= m.limits.kp)) {
    r.fail(where, child_path(hold_path, "kp"),
           fmt::format("{}{} must be above 0 and at most the kp limit {}: the daemon holds with it after a timeout, "
                       "past a position limit and for hold setpoints, and kp 0 holds nothing",
                       m.hold.kp, node ? "" : " (the model's default, capped by limits.kp)", m.limits.kp));
  }
  if (!(m.hold.kd >= 0 && m.hold.kd <= m.limits.kd)) {
    r.fail(where, child_path(hold_path, "kd"),
           fmt::format("{} must be from 0 to the kd limit {}", m.hold.kd, m.limits.kd));
  }
}

void read_params(const YamlReader& r, const YAML::Node& node, const std::string& path, core::MotorSettings& m) {
  if (!node.IsMap()) {
    r.fail(node, path, "expected a mapping of parameter names to values, e.g. {loc_kp: 30}");
  }
  for (const auto& entry : node) {
    const auto name = r.key_text(entry.first, path);
    const std::string param_path = child_path(path, name);
    const protocol::ParamInfo* info = protocol::find_parameter(name);
    if (info == nullptr) {
      r.fail(entry.first, param_path, "unknown parameter (robstridectl param list shows them)");
    }
    const bool repeated =
        std::any_of(m.params.begin(), m.params.end(), [info](const auto& p) { return p.first == info->name; });
    if (repeated) {
      r.fail(entry.first, param_path, "the parameter appears twice; keep one");
    }
    if (info->param_class == protocol::ParamClass::daemon_owned) {
      r.fail(entry.first, param_path, fmt::format("the daemon sets it itself: {}", core::owner_of(info->index)));
    }
    const auto value = r.value<double>(entry.second, param_path, "a number");
    const auto packed = protocol::pack_param_write(*info, m.spec, value);
    if (!packed.ok()) {
      std::string range;
      if (const auto bounds = protocol::param_range(*info, m.spec)) {
        range = fmt::format(" (range {})", protocol::format_range(*bounds, info->unit));
      }
      r.fail(entry.second, param_path, fmt::format("{} {}{}", value, protocol::describe(packed.error()), range));
    }
    if (info->param_class == protocol::ParamClass::limit && value > core::configured_bound(info->index, m.limits)) {
      r.fail(entry.second, param_path,
             fmt::format("{} is above this motor's limit {} (set by its limits); the daemon writes {} from the "
                         "limits itself, so leave it out",
                         value, core::configured_bound(info->index, m.limits), info->name));
    }
    m.params.emplace_back(std::string(info->name), value);
  }
}

// trigger and min_rate_hz: a setpoint-triggered motor's clock still polls often enough for the
// daemon's watchdog to act within half its timeout.
void read_trigger(const YamlReader& r, const YAML::Node& node, const std::string& path, core::MotorSettings& m) {
  if (node["trigger"]) {
    m.trigger = r.choice(node["trigger"], child_path(path, "trigger"), "trigger", core::kTriggers);
  }
  if (m.trigger == core::Trigger::clock) {
    if (node["min_rate_hz"]) {
      r.fail(node["min_rate_hz"], child_path(path, "min_rate_hz"),
             "only a motor with 'trigger: setpoint' takes min_rate_hz; a clock motor polls at rate_hz");
    }
    return;
  }
  const double fallback = std::min(m.rate_hz, std::max(kDefaultMinRateHz, 2000.0 / m.command_timeout_ms));
  m.min_rate_hz = r.number(node, "min_rate_hz", path, fallback);
  if (!(m.min_rate_hz >= 1 && m.min_rate_hz <= m.rate_hz)) {
    r.fail(node["min_rate_hz"], child_path(path, "min_rate_hz"),
           fmt::format("{} Hz must be from 1 to rate_hz ({} Hz)", m.min_rate_hz, m.rate_hz));
  }
  const double poll_ms = 1000.0 / m.min_rate_hz;
  if (m.command_timeout_ms < 2 * poll_ms) {
    r.fail(node["min_rate_hz"] ? node["min_rate_hz"] : node, child_path(path, "min_rate_hz"),
           fmt::format("{} Hz polls every {:.1f} ms: the command watchdog ({} ms) would act up to a poll late; "
                       "set min_rate_hz to {:.0f} or more, or raise command_timeout_ms",
                       m.min_rate_hz, poll_ms, m.command_timeout_ms, std::ceil(2000.0 / m.command_timeout_ms)));
  }
}

core::MotorSettings read_motor(const YamlReader& r, const YAML::Node& node, const std::string& path,
                               const core::BusSettings& bus, SimSetup* sim) {
  r.only_keys(node, path,
              {"name",
               "id",
               "model",
               "protocol",
               "ranges",
               "rate_hz",
               "trigger",
               "min_rate_hz",
               "mode",
               "limits",
               "command_timeout_ms",
               "on_timeout",
               "latch_timeout",
               "damp_kd",
               "motor_can_timeout_ms",
               "allow_no_motor_watchdog",
               "on_position_limit",
               "position_limit_margin",
               "position_limit_approach",
               "hold",
               "store_min_interval_ms",
               "stores_per_hour",
               "params",
               "enable_on_start",
               "sim"});
  core::MotorSettings m;
  m.name = read_name(r, node, path);
  if (!node["id"] || !node["model"]) {
    r.fail(node, path, "every motor needs 'id' and 'model'");
  }
  m.id = read_motor_id(r, node["id"], child_path(path, "id"));
  m.spec = protocol::model_spec(read_model(r, node["model"], child_path(path, "model")));
  if (const YAML::Node p = node["protocol"]) {
    const auto name = r.value<std::string>(p, child_path(path, "protocol"), "private or mit");
    if (name == "mit") {
      m.protocol = protocol::Protocol::mit;
    } else if (name != "private") {
      r.fail(p, child_path(path, "protocol"), fmt::format("unknown protocol '{}': private (the default) or mit", name));
    }
  }
  if (const YAML::Node ranges = node["ranges"]) {
    read_ranges(r, ranges, child_path(path, "ranges"), m.spec.model, m.spec.ranges);
  }
  m.limits = core::limits_from_ranges(m.spec.ranges);
  m.rate_hz = r.number(node, "rate_hz", path, m.rate_hz);
  if (m.rate_hz < 1 || m.rate_hz > 2000) {
    r.fail(node["rate_hz"], child_path(path, "rate_hz"), fmt::format("{} Hz must be from 1 to 2000", m.rate_hz));
  }
  if (node["mode"]) {
    m.mode = r.choice(node["mode"], child_path(path, "mode"), "mode", core::kControlModes);
  }
  if (m.protocol == protocol::Protocol::mit && m.mode == core::ControlMode::current) {
    r.fail(node["mode"], child_path(path, "mode"),
           fmt::format("the MIT protocol has no current mode (its command 6 knows mit, position and velocity): use "
                       "one of those, or protocol: private (robstridectl set-protocol {} private, then a power cycle)",
                       m.name));
  }
  if (const YAML::Node limits = node["limits"]) {
    read_limits(r, limits, child_path(path, "limits"), m);
  }
  const double period_ms = 1000.0 / m.rate_hz;
  m.command_timeout_ms = r.integer(node, "command_timeout_ms", path, m.command_timeout_ms);
  if (m.command_timeout_ms < 2 * period_ms) {
    const bool given = static_cast<bool>(node["command_timeout_ms"]);
    r.fail(given ? node["command_timeout_ms"] : node, child_path(path, "command_timeout_ms"),
           fmt::format("{} ms{} is shorter than two periods at {} Hz ({:.1f} ms): it would fire between setpoints; "
                       "set command_timeout_ms to {:.0f} or more",
                       m.command_timeout_ms, given ? "" : " (the default)", m.rate_hz, 2 * period_ms,
                       std::ceil(2 * period_ms)));
  }
  if (m.command_timeout_ms > kMaxCommandTimeoutMs) {
    r.fail(node["command_timeout_ms"], child_path(path, "command_timeout_ms"),
           fmt::format("{} ms is longer than {} ms: a client that stopped would leave the motor running on its last "
                       "setpoint that long",
                       m.command_timeout_ms, kMaxCommandTimeoutMs));
  }
  read_trigger(r, node, path, m);
  // Without setpoints a motor hears from the daemon once a clock period: its own watchdog must outlast that.
  const double clock_period_ms = 1000.0 / core::clock_rate_hz(m);
  if (node["on_timeout"]) {
    m.on_timeout =
        r.choice(node["on_timeout"], child_path(path, "on_timeout"), "timeout action", core::kTimeoutActions);
  }
  m.latch_timeout = r.flag(node, "latch_timeout", path, m.latch_timeout);
  m.damp_kd = static_cast<float>(r.number(node, "damp_kd", path, std::min(m.damp_kd, m.limits.kd)));
  if (!(m.damp_kd >= 0 && m.damp_kd <= m.limits.kd)) {
    r.fail(node["damp_kd"], child_path(path, "damp_kd"),
           fmt::format("{} must be from 0 to the kd limit {}", m.damp_kd, m.limits.kd));
  }
  m.motor_can_timeout_ms = r.integer(node, "motor_can_timeout_ms", path, m.motor_can_timeout_ms);
  const bool allow_off = r.flag(node, "allow_no_motor_watchdog", path, false);
  if (m.motor_can_timeout_ms == 0 && !allow_off) {
    r.fail(node["motor_can_timeout_ms"], child_path(path, "motor_can_timeout_ms"),
           "0 turns the motor's own watchdog off: if the daemon dies the motor keeps its last command. "
           "Set a timeout (default 200), or add allow_no_motor_watchdog: true to this motor");
  }
  if (m.motor_can_timeout_ms != 0 &&
      (m.motor_can_timeout_ms < 3 * clock_period_ms || m.motor_can_timeout_ms > kMaxMotorCanTimeoutMs)) {
    const bool given = static_cast<bool>(node["motor_can_timeout_ms"]);
    r.fail(
        given ? node["motor_can_timeout_ms"] : node, child_path(path, "motor_can_timeout_ms"),
        fmt::format("{} ms{} must be from three clock periods ({:.1f} ms) to {} (or 0 with allow_no_motor_watchdog)",
                    m.motor_can_timeout_ms, given ? "" : " (the default)", 3 * clock_period_ms, kMaxMotorCanTimeoutMs));
  }
  if (node["on_position_limit"]) {
    m.on_position_limit = r.choice(node["on_position_limit"], child_path(path, "on_position_limit"),
                                   "position-limit action", core::kPositionLimitActions);
  }
  m.position_limit_margin = static_cast<float>(r.number(node, "position_limit_margin", path, m.position_limit_margin));
  if (!(m.position_limit_margin >= 0 && m.position_limit_margin <= 1)) {
    r.fail(node["position_limit_margin"], child_path(path, "position_limit_margin"),
           fmt::format("{} rad must be from 0 to 1", m.position_limit_margin));
  }
  m.position_limit_approach =
      static_cast<float>(r.number(node, "position_limit_approach", path, m.position_limit_margin));
  if (!(m.position_limit_approach >= 0 && m.position_limit_approach <= 1)) {
    r.fail(node["position_limit_approach"], child_path(path, "position_limit_approach"),
           fmt::format("{} rad must be from 0 to 1", m.position_limit_approach));
  }
  read_hold(r, node, path, m);
  m.store_min_interval_ms = r.integer(node, "store_min_interval_ms", path, m.store_min_interval_ms);
  if (m.store_min_interval_ms < 100 || m.store_min_interval_ms > 3'600'000) {
    r.fail(
        node["store_min_interval_ms"], child_path(path, "store_min_interval_ms"),
        fmt::format("{} ms must be from 100 to 3600000: every store wears the motor's flash", m.store_min_interval_ms));
  }
  m.stores_per_hour = r.integer(node, "stores_per_hour", path, m.stores_per_hour);
  if (m.stores_per_hour < 1 || m.stores_per_hour > 600) {
    r.fail(node["stores_per_hour"], child_path(path, "stores_per_hour"),
           fmt::format("{} must be from 1 to 600: every store wears the motor's flash", m.stores_per_hour));
  }
  if (const YAML::Node params = node["params"]) {
    read_params(r, params, child_path(path, "params"), m);
  }
  m.enable_on_start = r.flag(node, "enable_on_start", path, m.enable_on_start);
  if (m.id == bus.host_id) {
    r.fail(node["id"], child_path(path, "id"), fmt::format("motor id {} is the bus's host_id", m.id));
  }
  if (const YAML::Node sim_node = node["sim"]) {
    if (sim == nullptr) {
      r.fail(sim_node, child_path(path, "sim"), "only motors on an 'interface: sim' bus take a 'sim' block");
    }
    r.only_keys(sim_node, child_path(path, "sim"),
                {"protocol", "mit_status_layout", "bus_voltage", "quirks", "physics", "wire_faults", "faults"});
  }
  if (sim != nullptr) {
    sim::MotorConfig motor = sim::default_motor_config(m.spec.model, m.id);
    motor.protocol = m.protocol;  // a sim block's own protocol plays a motor configured wrongly
    motor.spec = m.spec;
    if (const YAML::Node sim_node = node["sim"]) {
      read_motor_sim(r, sim_node, child_path(path, "sim"), motor, *sim);
    }
    sim->motors.push_back(motor);
  }
  return m;
}

core::BusSettings read_bus(const YamlReader& r, const YAML::Node& node, const std::string& path, DaemonConfig& out) {
  r.only_keys(node, path, {"name", "interface", "bitrate", "baud", "host_id", "max_load", "schedule", "sim", "motors"});
  core::BusSettings bus;
  bus.name = read_name(r, node, path);
  if (!node["interface"]) {
    r.fail(node, path,
           "missing 'interface' (sim, a SocketCAN interface such as can0, or serial:/dev/ttyUSB0 for RobStride's "
           "USB-CAN adapter)");
  }
  bus.interface = r.text(node, "interface", path, "");
  if (bus.interface != "sim") {
    if (const auto problem = can::bus_interface_problem(bus.interface)) {
      r.fail(node["interface"], child_path(path, "interface"), *problem);
    }
  }
  if (node["baud"]) {
    if (!can::serial_path(bus.interface)) {
      r.fail(node["baud"], child_path(path, "baud"),
             "only a serial adapter (interface: serial:PATH) has a baud; a CAN bus has a bitrate");
    }
    const double baud = r.number(node, "baud", path, bus.serial_baud);
    if (!can::serial_baud_accepted(static_cast<std::uint32_t>(baud)) || baud != std::floor(baud)) {
      r.fail(node["baud"], child_path(path, "baud"),
             fmt::format("{} is not a baud the adapter runs at ({}); RobStride's adapter uses 921600", baud,
                         can::serial_baud_list()));
    }
    bus.serial_baud = static_cast<std::uint32_t>(baud);
  }
  const double bitrate = r.number(node, "bitrate", path, bus.bitrate);
  if (bitrate != 1'000'000 && bitrate != 500'000 && bitrate != 250'000 && bitrate != 125'000) {
    r.fail(node["bitrate"], child_path(path, "bitrate"), "RobStride motors run at 1000000, 500000, 250000 or 125000");
  }
  bus.bitrate = static_cast<std::uint32_t>(bitrate);
  bus.host_id = read_host_id(r, node, path);
  if (node["schedule"]) {
    bus.schedule = r.choice(node["schedule"], child_path(path, "schedule"), "schedule", core::kSchedulePlans);
  }
  bus.max_load = r.number(node, "max_load", path, bus.max_load);
  if (!(bus.max_load > 0 && bus.max_load <= 1)) {
    r.fail(node["max_load"], child_path(path, "max_load"), "must be a fraction above 0 and at most 1, e.g. 0.8");
  }
  SimSetup* sim = nullptr;
  if (bus.interface == "sim") {
    sim = &out.sim_buses[bus.name];
    sim->bus.name = bus.name;
    sim->bus.bitrate = bus.bitrate;
    if (const YAML::Node sim_node = node["sim"]) {
      r.only_keys(sim_node, child_path(path, "sim"), {"seed", "tx_queue_frames", "wire_faults"});
      read_bus_sim(r, sim_node, child_path(path, "sim"), *sim);
    }
  } else if (node["sim"]) {
    r.fail(node["sim"], child_path(path, "sim"), "only an 'interface: sim' bus takes a 'sim' block");
  }
  const YAML::Node motors = node["motors"];
  if (!motors || !motors.IsSequence() || motors.size() == 0) {
    r.fail(motors ? motors : node, child_path(path, "motors"), "expected a list of at least one motor");
  }
  if (motors.size() > core::kMaxMotorsPerBus) {
    r.fail(motors, child_path(path, "motors"),
           fmt::format("{} motors on one bus; a bus serves at most {} (its state sample holds that many): put the "
                       "rest on another bus",
                       motors.size(), core::kMaxMotorsPerBus));
  }
  std::set<int> ids;
  for (std::size_t i = 0; i < motors.size(); ++i) {
    const std::string motor_path = fmt::format("{}.motors[{}]", path, i);
    core::MotorSettings m = read_motor(r, motors[i], motor_path, bus, sim);
    if (!ids.insert(m.id).second) {
      r.fail(motors[i]["id"], motor_path + ".id", fmt::format("motor id {} is used twice on bus {}", m.id, bus.name));
    }
    bus.motors.push_back(std::move(m));
  }
  return bus;
}

DaemonConfig read_config(const YamlReader& r, const YAML::Node& root) {
  DaemonConfig config;
  r.only_keys(root, "", {"dds", "realtime", "buses"});
  if (const YAML::Node dds = root["dds"]) {
    r.only_keys(dds, "dds", {"domain", "topic_prefix", "state_rate_hz", "diagnostics_rate_hz", "security"});
    if (const YAML::Node security = dds["security"]) {
      auto& s = config.dds.security;
      r.only_keys(security, "dds.security", {"enabled", "keystore", "identity"});
      s.enabled = r.flag(security, "enabled", "dds.security", true);
      s.keystore = r.text(security, "keystore", "dds.security", s.keystore);
      s.identity = r.text(security, "identity", "dds.security", s.identity);
      if (!s.keystore.starts_with('/')) {
        r.fail(security["keystore"], "dds.security.keystore",
               "must be an absolute path, e.g. /etc/robstrided/keystore (robstridectl security init makes one)");
      }
    }
    config.dds.domain = r.integer(dds, "domain", "dds", config.dds.domain);
    if (config.dds.domain < 0 || config.dds.domain > 232) {
      r.fail(dds["domain"], "dds.domain", "a DDS domain id is from 0 to 232");
    }
    if (config.dds.security.enabled && config.dds.domain > kMaxSecuredDomain) {
      r.fail(dds["domain"], "dds.domain",
             fmt::format("with dds.security the domain id is from 0 to {} (the keystore's range)", kMaxSecuredDomain));
    }
    config.dds.topic_prefix = r.text(dds, "topic_prefix", "dds", config.dds.topic_prefix);
    if (config.dds.topic_prefix.empty() || config.dds.topic_prefix.back() != '/') {
      r.fail(dds["topic_prefix"], "dds.topic_prefix", "must end with '/', e.g. rt/robstride/");
    }
    config.dds.state_rate_hz = r.number(dds, "state_rate_hz", "dds", config.dds.state_rate_hz);
    if (config.dds.state_rate_hz < 0 || config.dds.state_rate_hz > 2000) {
      r.fail(dds["state_rate_hz"], "dds.state_rate_hz", "from 1 to 2000 Hz, or 0 for the fastest motor's rate");
    }
    config.dds.diagnostics_rate_hz = r.number(dds, "diagnostics_rate_hz", "dds", config.dds.diagnostics_rate_hz);
    if (config.dds.diagnostics_rate_hz <= 0 || config.dds.diagnostics_rate_hz > 100) {
      r.fail(dds["diagnostics_rate_hz"], "dds.diagnostics_rate_hz", "from 0.01 to 100 Hz");
    }
  }
  if (const YAML::Node rt = root["realtime"]) {
    r.only_keys(rt, "realtime", {"priority", "cpus", "lock_memory"});
    config.realtime.priority = r.integer(rt, "priority", "realtime", 0);
    if (config.realtime.priority < 0 || config.realtime.priority > 99) {
      r.fail(rt["priority"], "realtime.priority", "SCHED_FIFO priority is 1..99 (0: not real-time)");
    }
    if (const YAML::Node cpus = rt["cpus"]) {
      if (!cpus.IsSequence()) {
        r.fail(cpus, "realtime.cpus", "expected a list of CPU numbers, e.g. [2, 3]");
      }
      for (std::size_t i = 0; i < cpus.size(); ++i) {
        const int cpu = r.value<int>(cpus[i], fmt::format("realtime.cpus[{}]", i), "a CPU number");
        if (cpu < 0) {
          r.fail(cpus[i], fmt::format("realtime.cpus[{}]", i), "a CPU number is 0 or more");
        }
        config.realtime.cpus.push_back(cpu);
      }
    }
    config.realtime.lock_memory = r.flag(rt, "lock_memory", "realtime", false);
  }
  const YAML::Node buses = root["buses"];
  if (!buses || !buses.IsSequence() || buses.size() == 0) {
    r.fail(buses ? buses : root, "buses", "expected a list of at least one bus");
  }
  std::size_t motor_count = 0;
  for (const YAML::Node& bus : buses) {
    const YAML::Node motors = bus.IsMap() ? bus["motors"] : YAML::Node();
    motor_count += motors && motors.IsSequence() ? motors.size() : 0;
  }
  if (motor_count > core::kMaxMotors) {
    r.fail(buses, "buses",
           fmt::format("{} motors in all; one daemon serves at most {} (its parameters sample holds that many): run "
                       "a second daemon with its own dds.topic_prefix for the rest",
                       motor_count, core::kMaxMotors));
  }
  std::set<std::string> bus_names;
  std::set<std::string> motor_names;
  std::set<std::string> interfaces;
  for (std::size_t i = 0; i < buses.size(); ++i) {
    const std::string path = fmt::format("buses[{}]", i);
    core::BusSettings bus = read_bus(r, buses[i], path, config);
    if (!bus_names.insert(bus.name).second) {
      r.fail(buses[i]["name"], path + ".name", fmt::format("bus name '{}' is used twice", bus.name));
    }
    if (bus.interface != "sim" && !interfaces.insert(can::bus_lock_key(bus.interface)).second) {
      r.fail(
          buses[i]["interface"], path + ".interface",
          fmt::format("interface '{}' is used by two buses (a serial adapter by either of its paths)", bus.interface));
    }
    for (std::size_t k = 0; k < bus.motors.size(); ++k) {
      if (!motor_names.insert(bus.motors[k].name).second) {
        r.fail(buses[i]["motors"][k]["name"], fmt::format("{}.motors[{}].name", path, k),
               fmt::format("motor name '{}' is used twice (names are unique across buses)", bus.motors[k].name));
      }
    }
    core::BudgetInput budget{bus.name, bus.bitrate, bus.max_load, {}};
    budget.serial_baud = can::serial_path(bus.interface) ? bus.serial_baud : 0;
    for (const auto& m : bus.motors) {
      budget.motors.push_back({m.name, m.rate_hz, m.protocol == protocol::Protocol::mit});
    }
    config.budgets.push_back(core::compute_budget(budget));
    if (!config.budgets.back().fits) {
      r.fail(buses[i], path, "the motors' rates do not fit the bus:\n" + config.budgets.back().arithmetic);
    }
    config.buses.push_back(std::move(bus));
  }
  return config;
}

}  // namespace

DaemonConfig parse_daemon_config(const std::string& yaml_text, const std::string& source_name) {
  return read_config(YamlReader(source_name), parse_yaml(yaml_text, source_name));
}

DaemonConfig load_daemon_config(const std::string& path) {
  return parse_daemon_config(read_text_file(path, "configuration"), path);
}

}  // namespace robstride::config
