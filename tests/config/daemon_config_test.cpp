// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "robstride/config/daemon_config.hpp"

using robstride::config::parse_daemon_config;

namespace {

std::string one_motor(const std::string& motor_extra, const std::string& bus_extra = "") {
  return "buses:\n"
         "  - name: leg\n"
         "    interface: sim\n" +
         bus_extra +
         "    motors:\n"
         "      - name: hip\n"
         "        id: 1\n"
         "        model: rs-03\n" +
         motor_extra;
}

}  // namespace

TEST_CASE("the shipped configurations load and fit their buses") {
  const auto sim = robstride::config::load_daemon_config(ROBSTRIDE_SOURCE_DIR "/config/sim.yaml");
  REQUIRE(sim.buses.size() == 1);
  CHECK(sim.buses[0].motors.size() == 4);
  CHECK(sim.sim_buses.at("sim_arm").motors.size() == 4);
  CHECK(sim.budgets[0].fits);
  const auto reference = robstride::config::load_daemon_config(ROBSTRIDE_SOURCE_DIR "/config/robstrided.yaml");
  REQUIRE(reference.buses.size() == 1);
  const auto& m = reference.buses[0].motors[0];
  CHECK(m.name == "hip_pitch");
  CHECK(m.rate_hz == 500);
  CHECK(m.limits.position_min == -1.5F);
  CHECK(m.params.size() == 1);
  CHECK(reference.buses[0].host_id == 0xFD);
  CHECK_FALSE(reference.dds.security.enabled);
  const auto secure = robstride::config::load_daemon_config(ROBSTRIDE_SOURCE_DIR "/config/secure.yaml");
  CHECK(secure.dds.security.enabled);
  CHECK(secure.dds.security.keystore == "/etc/robstrided/keystore");
  CHECK(secure.dds.security.identity == "robstrided");
}

TEST_CASE("dds.security is off without its section, on with it, and checked") {
  const auto with_dds = [](const std::string& dds) { return "dds: " + dds + "\n" + one_motor(""); };
  CHECK_FALSE(parse_daemon_config(one_motor(""), "c.yaml").dds.security.enabled);
  const auto on = parse_daemon_config(with_dds("{security: {keystore: /k, identity: d}}"), "c.yaml");
  CHECK(on.dds.security.enabled);
  CHECK(on.dds.security.keystore == "/k");
  CHECK(on.dds.security.identity == "d");
  CHECK_FALSE(parse_daemon_config(with_dds("{security: {enabled: false}}"), "c.yaml").dds.security.enabled);
  CHECK_THROWS_WITH(parse_daemon_config(with_dds("{security: {keystore: keys}}"), "c.yaml"),
                    Catch::Contains("dds.security.keystore: must be an absolute path"));
  CHECK_THROWS_WITH(parse_daemon_config(with_dds("{security: {idenity: d}}"), "c.yaml"),
                    Catch::Contains("dds.security.idenity: unknown key"));
  CHECK_THROWS_WITH(parse_daemon_config(with_dds("{domain: 231, security: {}}"), "c.yaml"),
                    Catch::Contains("with dds.security the domain id is from 0 to 230"));
  CHECK(parse_daemon_config(with_dds("{domain: 231}"), "c.yaml").dds.domain == 231);
}

TEST_CASE("defaults: limits are the model's ranges, damp on timeout, not enabled at start") {
  const auto c = parse_daemon_config(one_motor(""), "c.yaml");
  const auto& m = c.buses[0].motors[0];
  CHECK(m.limits.torque == 60.0F);
  CHECK(m.limits.kp == 5000.0F);
  CHECK(m.on_timeout == robstride::core::TimeoutAction::damp);
  CHECK_FALSE(m.enable_on_start);
  CHECK(m.command_timeout_ms == 100);
  CHECK(m.motor_can_timeout_ms == 200);
  CHECK(c.dds.topic_prefix == "rt/robstride/");
  CHECK(c.dds.state_rate_hz == 0.0);  // the fastest motor's rate
  CHECK(c.dds.diagnostics_rate_hz == 1.0);
  CHECK(m.hold.kp == 100.0F);  // 2 % and 10 % of rs-03's kp and kd ranges
  CHECK(m.hold.kd == 10.0F);
  CHECK(m.position_limit_approach == m.position_limit_margin);
}

TEST_CASE("hold gains: the model's default capped by the limits, or given, never kp 0") {
  const auto capped = parse_daemon_config(one_motor("        limits: {kp: 40, kd: 2}\n"), "c.yaml");
  CHECK(capped.buses[0].motors[0].hold.kp == 40.0F);
  CHECK(capped.buses[0].motors[0].hold.kd == 2.0F);
  const auto given = parse_daemon_config(one_motor("        hold: {kp: 30, kd: 1.5}\n"), "c.yaml");
  CHECK(given.buses[0].motors[0].hold.kp == 30.0F);
  CHECK(given.buses[0].motors[0].hold.kd == 1.5F);
}

TEST_CASE("bad configurations are refused with file, line, column, key and what was expected") {
  struct Case {
    std::string yaml;
    std::string message;
  };
  const std::vector<Case> cases{
      {one_motor("        modle: mit\n"), "c.yaml:8:9: buses[0].motors[0].modle: unknown key"},
      {one_motor("        ? {rate_hz: 5}\n"),
       "buses[0].motors[0]: a key must be a plain word, not a list or a mapping"},
      {one_motor("        params: {[loc_kp]: 5}\n"), "params: a key must be a plain word"},
      {"dds: {domian: 3}\nbuses: []\n", "c.yaml:1:7: dds.domian: unknown key"},
      {"dds: {state_rate_hz: 5000}\nbuses: []\n", "dds.state_rate_hz: from 1 to 2000 Hz, or 0 for the fastest"},
      {"dds: {diagnostics_rate_hz: 0}\nbuses: []\n", "dds.diagnostics_rate_hz: from 0.01 to 100 Hz"},
      {"buses: []\n", "buses: expected a list of at least one bus"},
      {one_motor("        mode: torque\n"), "buses[0].motors[0].mode: unknown mode 'torque' (known: mit, position"},
      {one_motor("        rate_hz: 5000\n"), "buses[0].motors[0].rate_hz: 5000 Hz must be from 1 to 2000"},
      {one_motor("        limits: {torque: 80}\n"), "torque limit 80 must be from 0 to the model's 60"},
      {one_motor("        limits: {position: [1, -1]}\n"), "must have min < max"},
      {one_motor("        limits: {position: 1}\n"), "limits.position: expected [min, max] in rad"},
      {one_motor("        command_timeout_ms: 2\n        rate_hz: 500\n"),
       "2 ms is shorter than two periods at 500 Hz (4.0 ms)"},
      {one_motor("        motor_can_timeout_ms: 5\n"), "motor_can_timeout_ms: 5 ms must be from three clock periods"},
      {one_motor("        trigger: event\n"), "unknown trigger 'event' (known: clock, setpoint)"},
      {one_motor("        min_rate_hz: 10\n"), "only a motor with 'trigger: setpoint' takes min_rate_hz"},
      {one_motor("        trigger: setpoint\n        rate_hz: 200\n        min_rate_hz: 300\n"),
       "min_rate_hz: 300 Hz must be from 1 to rate_hz (200 Hz)"},
      {one_motor("        trigger: setpoint\n        min_rate_hz: 5\n"),
       "5 Hz polls every 200.0 ms: the command watchdog (100 ms) would act up to a poll late; set min_rate_hz to 20"},
      {one_motor("        trigger: setpoint\n        min_rate_hz: 12\n        command_timeout_ms: 200\n"),
       "motor_can_timeout_ms: 200 ms (the default) must be from three clock periods (250.0 ms)"},
      {one_motor("", "    schedule: burst\n"), "unknown schedule 'burst' (known: spread, grouped)"},
      {one_motor("        on_timeout: brake\n"), "unknown timeout action 'brake' (known: damp, hold, disable)"},
      {one_motor("        params: {loc_kpp: 3}\n"), "params.loc_kpp: unknown parameter"},
      {one_motor("        params: {run_mode: 1}\n"),
       "params.run_mode: the daemon sets it itself: run_mode follows the motor's mode"},
      {one_motor("        params: {limit_spd: 50}\n"), "params.limit_spd: 50 value is outside the parameter's range"},
      {one_motor("        params: {loc_kp: -5}\n"),
       "params.loc_kp: -5 value is outside the parameter's range for this motor model (range ≥ 0)"},
      {one_motor("        params: {mechPos: 1}\n"), "params.mechPos: 1 parameter is read-only"},
      {one_motor("        params: {loc_kp: 1, LOC_KP: 2}\n"), "params.LOC_KP: the parameter appears twice"},
      {one_motor("        damp_kd: 500\n"), "damp_kd: 500 must be from 0 to the kd limit 100"},
      {one_motor("        hold: {kp: 0}\n"), "hold.kp: 0 must be above 0 and at most the kp limit 5000"},
      {one_motor("        limits: {kp: 0}\n"), "hold.kp: 0 (the model's default, capped by limits.kp) must be above 0"},
      {one_motor("        hold: {kp: 10, kd: 200}\n"), "hold.kd: 200 must be from 0 to the kd limit 100"},
      {one_motor("        hold: {kp: 10, ki: 1}\n"), "hold.ki: unknown key"},
      {one_motor("        position_limit_approach: 2\n"), "position_limit_approach: 2 rad must be from 0 to 1"},
      {one_motor("        rate_hz: 100\n        rate_hz: 200\n"), "buses[0].motors[0].rate_hz: the key appears twice"},
      {one_motor("", "    host_id: 0xFE\n"), "host id 254 must be 0..255 and not 0xFE"},
      {one_motor("", "    bitrate: 800000\n"), "RobStride motors run at 1000000, 500000, 250000 or 125000"},
      {one_motor("", "    max_load: 1.5\n"), "max_load: must be a fraction above 0 and at most 1"},
      {one_motor("").replace(one_motor("").find("name: hip"), 9, "name: Hip"),
       "'Hip' must start with a lower-case letter"},
      {"buses:\n  - name: leg\n    interface: can0\n    sim: {seed: 1}\n    motors:\n      - {name: a, id: 1, model: "
       "rs-00}\n",
       "only an 'interface: sim' bus takes a 'sim' block"},
      {"buses:\n  - name: leg\n    interface: sim\n    motors:\n      - {name: a, id: 1, model: rs-00}\n      - {name: "
       "b, id: 1, model: rs-00}\n",
       "motor id 1 is used twice on bus leg"},
      {"buses:\n  - name: a\n    interface: sim\n    motors:\n      - {name: m, id: 1, model: rs-00}\n  - name: b\n  "
       "  interface: sim\n    motors:\n      - {name: m, id: 2, model: rs-00}\n",
       "motor name 'm' is used twice (names are unique across buses)"},
      {"buses:\n  - name: a\n    interface: can0\n    motors:\n      - {name: m, id: 1, model: rs-00}\n  - name: b\n  "
       "  interface: can0\n    motors:\n      - {name: n, id: 2, model: rs-00}\n",
       "interface 'can0' is used by two buses"},
      {"buses:\n  - name: leg\n    interface: sim\n    motors:\n      - {name: a, id: 253, model: rs-00}\n",
       "outside 1..127"},
      {"buses: [\n", "not valid YAML"},
  };
  for (const Case& c : cases) {
    INFO(c.yaml);
    CHECK_THROWS_WITH(parse_daemon_config(c.yaml, "c.yaml"), Catch::Contains(c.message));
  }
}

TEST_CASE(
    "trigger and schedule: clock and spread by default, setpoint polls at min_rate_hz, derived from the watchdog") {
  const auto plain = parse_daemon_config(one_motor(""), "c.yaml");
  CHECK(plain.buses[0].schedule == robstride::core::SchedulePlan::spread);
  CHECK(plain.buses[0].motors[0].trigger == robstride::core::Trigger::clock);
  CHECK(robstride::core::clock_rate_hz(plain.buses[0].motors[0]) == 100);
  const auto triggered = parse_daemon_config(
      one_motor("        trigger: setpoint\n        rate_hz: 1000\n        command_timeout_ms: 50\n",
                "    schedule: grouped\n"),
      "c.yaml");
  const auto& m = triggered.buses[0].motors[0];
  CHECK(triggered.buses[0].schedule == robstride::core::SchedulePlan::grouped);
  CHECK(m.trigger == robstride::core::Trigger::setpoint);
  CHECK(m.min_rate_hz == 40);  // two polls within the 50 ms watchdog
  CHECK(robstride::core::clock_rate_hz(m) == 40);
  CHECK(triggered.budgets[0].bits_per_second == Approx(1000 * 2 * 160.0).epsilon(0.01));  // at rate_hz, its most
}

TEST_CASE("eight motors at 1 kHz on one 1 Mbit/s bus are refused with the arithmetic") {
  std::string yaml = "buses:\n  - name: legs\n    interface: can0\n    motors:\n";
  for (int i = 1; i <= 8; ++i) {
    yaml += "      - {name: m" + std::to_string(i) + ", id: " + std::to_string(i) + ", model: rs-00, rate_hz: 1000}\n";
  }
  CHECK_THROWS_WITH(parse_daemon_config(yaml, "legs.yaml"),
                    Catch::Contains("legs.yaml:2:5: buses[0]: the motors' rates do not fit the bus:") &&
                        Catch::Contains("total 2560000 bit/s = 256.0 % of 1000000 bit/s; limit 80 %"));
}

TEST_CASE("a sim bus gets simulated motors with the bus's ids, models and per-motor sim settings") {
  const auto c = parse_daemon_config(
      one_motor("        sim: {bus_voltage: 40, quirks: {save_replies_with_type0: true}}\n", "    sim: {seed: 9}\n"),
      "c.yaml");
  const auto& setup = c.sim_buses.at("leg");
  REQUIRE(setup.motors.size() == 1);
  CHECK(setup.motors[0].id == 1);
  CHECK(setup.motors[0].spec.model == robstride::protocol::Model::rs03);
  CHECK(setup.motors[0].bus_voltage == 40.0);
  CHECK(setup.motors[0].quirks.save_replies_with_type0);
  CHECK(setup.bus.seed == 9);
}

TEST_CASE("a bus on RobStride's serial adapter: serial:PATH, its baud, and one bus per adapter") {
  const auto bus = [](const std::string& interface, const std::string& extra = "") {
    return "buses:\n  - name: arm\n    interface: " + interface + "\n" + extra +
           "    motors:\n      - {name: hip, id: 1, model: rs-03}\n";
  };
  const auto config = parse_daemon_config(bus("serial:/dev/ttyUSB0", "    baud: 460800\n"), "c.yaml");
  CHECK(config.buses[0].interface == "serial:/dev/ttyUSB0");
  CHECK(config.buses[0].serial_baud == 460800);
  CHECK(parse_daemon_config(bus("serial:/dev/serial/by-id/usb-1a86_USB_Serial-if00-port0"), "c.yaml")
            .buses[0]
            .serial_baud == 921600);
  CHECK_THROWS_WITH(parse_daemon_config(bus("can0", "    baud: 921600\n"), "c.yaml"),
                    Catch::Contains("buses[0].baud") && Catch::Contains("only a serial adapter"));
  CHECK_THROWS_WITH(parse_daemon_config(bus("serial:/dev/ttyUSB0", "    baud: 9600\n"), "c.yaml"),
                    Catch::Contains("9600 is not a baud") && Catch::Contains("921600"));
  CHECK_THROWS_WITH(parse_daemon_config(bus("serial:ttyUSB0"), "c.yaml"),
                    Catch::Contains("absolute path") && Catch::Contains("serial:/dev/ttyUSB0"));
  const std::string two =
      "buses:\n"
      "  - name: a\n    interface: serial:/dev/ttyUSB0\n"
      "    motors:\n      - {name: hip, id: 1, model: rs-03}\n"
      "  - name: b\n    interface: serial:/dev/./ttyUSB0\n"
      "    motors:\n      - {name: knee, id: 2, model: rs-03}\n";
  CHECK_THROWS_WITH(parse_daemon_config(two, "c.yaml"), Catch::Contains("is used by two buses"));
}

TEST_CASE("a motor's protocol: private by default, mit without current mode, nothing else") {
  const auto with = [](const std::string& interface, const std::string& extra) {
    return "buses:\n  - name: arm\n    interface: " + interface +
           "\n    motors:\n      - {name: hip, id: 5, model: rs-02" + extra + "}\n";
  };
  using robstride::protocol::Protocol;
  CHECK(parse_daemon_config(with("can0", ""), "c.yaml").buses[0].motors[0].protocol == Protocol::private_can);
  CHECK(parse_daemon_config(with("can0", ", protocol: private"), "c.yaml").buses[0].motors[0].protocol ==
        Protocol::private_can);
  for (const std::string mode : {"mit", "position", "velocity"}) {
    const auto config = parse_daemon_config(with("serial:/dev/ttyUSB0", ", protocol: mit, mode: " + mode), "c.yaml");
    CHECK(config.buses[0].motors[0].protocol == Protocol::mit);
  }
  CHECK_THROWS_WITH(parse_daemon_config(with("can0", ", protocol: mit, mode: current"), "c.yaml"),
                    Catch::Contains("buses[0].motors[0].mode") && Catch::Contains("no current mode") &&
                        Catch::Contains("set-protocol hip private"));
  CHECK_THROWS_WITH(parse_daemon_config(with("can0", ", protocol: canopen"), "c.yaml"),
                    Catch::Contains("unknown protocol 'canopen'"));
}

TEST_CASE("a simulated motor speaks its configured protocol unless its sim block says otherwise") {
  const auto with = [](const std::string& sim) {
    return "buses:\n  - name: arm\n    interface: sim\n    motors:\n      - {name: hip, id: 5, model: rs-02, "
           "protocol: mit" +
           sim + "}\n";
  };
  using robstride::protocol::Protocol;
  CHECK(parse_daemon_config(with(""), "c.yaml").sim_buses.at("arm").motors[0].protocol == Protocol::mit);
  CHECK(parse_daemon_config(with(", sim: {protocol: private}"), "c.yaml").sim_buses.at("arm").motors[0].protocol ==
        Protocol::private_can);
}
