// SPDX-License-Identifier: Apache-2.0
#include "command_line.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <stdexcept>

#include "bus_check_command.hpp"
#include "busload_command.hpp"
#include "command_suggestion.hpp"
#include "completion_motors.hpp"
#include "direct_telemetry.hpp"
#include "exit_codes.hpp"
#include "mode_choices.hpp"
#include "record_mcap.hpp"
#include "robstride/cli_docs/cli_docs.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/dds/domain.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/protocol/parameters.hpp"
#include "robstride/security/identity.hpp"
#include "robstride/version.hpp"

namespace robstridectl {

namespace {

// Each subcommand's callback sets its action; CLI11 calls it only for the subcommand parsed.
void offline(CLI::App* sub, CommandLine& c, std::string name, std::function<int()> run) {
  sub->callback([&c, name = std::move(name), run = std::move(run)] { c.action = Action{name, true, run, {}, {}, {}}; });
}

void routed(CLI::App* sub, CommandLine& c, std::string name, std::function<int()> run) {
  sub->callback(
      [&c, name = std::move(name), run = std::move(run)] { c.action = Action{name, false, run, {}, {}, {}}; });
}

void requests(CLI::App* sub, CommandLine& c, std::string name, std::function<int(Requester&)> request) {
  sub->callback([&c, name = std::move(name), request = std::move(request)] {
    c.action = Action{name, false, {}, request, {}, {}};
  });
}

void needs_daemon(CLI::App* sub, CommandLine& c, std::string name, std::function<int(DaemonClient&)> daemon,
                  std::function<int(DirectRequester&)> direct = {}) {
  sub->callback([&c, name = std::move(name), daemon = std::move(daemon), direct = std::move(direct)] {
    c.action = Action{name, false, {}, {}, daemon, direct};
  });
}

int run_decode_command(CommandLine& c) {
  try {
    for (const auto& model : c.decode_models) {
      apply_model_option(c.decode, model);
    }
    for (const auto& host : c.decode_host_ids) {
      c.decode.host_ids.push_back(parse_byte_value(host, "--host-id"));
    }
    for (const auto& filter : c.decode_filters) {
      c.decode.id_filters.push_back(parse_id_filter(filter));
    }
    for (const int motor : c.decode_motors) {
      c.decode.motors.push_back(static_cast<std::uint8_t>(motor));
    }
    for (const int type : c.decode_types) {
      c.decode.types.push_back(static_cast<std::uint8_t>(type));
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "robstridectl decode: " << e.what() << '\n';
    return kExitUsage;
  }
  if (c.frames.empty()) {
    return run_decode(c.decode, std::cin, std::cout, std::cerr);
  }
  return run_decode(c.decode, c.frames, std::cout, std::cerr);
}

void add_busload(CLI::App& app, CommandLine& c) {
  CLI::App* busload = app.add_subcommand(
      "busload", "How busy a CAN interface is, listening only (robstridectl busload can0 --duration 5)");
  busload->add_option("interface", c.busload.interface, "CAN interface, e.g. can0")->required();
  busload->add_option("--duration", c.busload.duration_s, "Seconds to listen")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  busload->add_option("--bitrate", c.busload.bitrate, "The bus's bitrate, bit/s")
      ->capture_default_str()
      ->check(CLI::Range(10000, 1000000));
  busload->add_flag("--json", c.busload.json, "Print JSON");
  offline(busload, c, "busload", [&c] { return run_busload(c.busload, std::cout, std::cerr); });
}

void add_bus_check(CLI::App& app, CommandLine& c) {
  CLI::App* bus_check = app.add_subcommand(
      "bus-check", "Open CAN interfaces as the daemon would and say what is wrong (no interface lists them)");
  bus_check->add_option("interfaces", c.interfaces, "CAN interfaces, e.g. can0");
  offline(bus_check, c, "bus-check", [&c] { return run_bus_check(c.interfaces, std::cout, std::cerr); });
}

void add_decode(CLI::App& app, CommandLine& c) {
  CLI::App* decode =
      app.add_subcommand("decode",
                         "Decode RobStride CAN frames from stdin or arguments (candump, candump -L or cansend text), "
                         "e.g. candump -L can0 | robstridectl decode --model rs-03");
  decode->add_option("frames", c.frames, "Frames to decode instead of reading stdin, e.g. 02000AFD#A6D4808C7FFF0140");
  decode->add_option("--model", c.decode_models,
                     "Motor model for scaling: MODEL for every motor, or ID=MODEL for one (repeatable; default rs-00)");
  decode
      ->add_option("--host-id", c.decode_host_ids,
                   "Host ids on this bus, to tell requests from replies (repeatable; default 0xFD,0xFF,0xFE,0x00,0xAA)")
      ->delimiter(',');
  decode->add_flag("--json", c.decode.json, "Print one JSON object per frame");
  decode->add_option("--filter", c.decode_filters,
                     "Only frames whose id passes ID:MASK (or fails ID~MASK), hex, as "
                     "candump's (repeatable: any one passing is enough)");
  decode->add_option("--motor", c.decode_motors, "Only frames to or from this motor id (repeatable)")
      ->check(CLI::Range(0, 255));
  decode->add_option("--type", c.decode_types, "Only frames of this communication type, 0..31 (repeatable)")
      ->check(CLI::Range(0, 31));
  offline(decode, c, "decode", [&c] { return run_decode_command(c); });
}

void add_security_commands(CLI::App& app, CommandLine& c) {
  app.add_option("--keystore", c.keystore,
                 "DDS Security keystore (default: $ROS_SECURITY_KEYSTORE, else "
                 "/etc/robstrided/keystore)");
  app.add_option("--identity", c.identity,
                 "Join a secured domain as this identity of the keystore (robstridectl --identity operator estop "
                 "--release); without it robstridectl talks in the clear");
  auto* security = app.add_subcommand("security", "DDS Security keystores (/usr/share/doc/robstrided/security.md)");
  security->require_subcommand(1);
  auto* init = security->add_subcommand(
      "init", "Create a keystore: CA, signed governance, the daemon's identity (robstridectl security init DIR)");
  init->add_option("dir", c.security_init.dir, "Directory of the new keystore (must not exist or be empty)")
      ->required();
  init->add_option("--prefix", c.security_init.prefix, "Topic prefix the governance protects")->capture_default_str();
  init->add_option("--protection", c.security_init.protection, "sign or encrypt the robstride topics' data")
      ->capture_default_str();
  init->add_option("--days", c.security_init.days, "Days the CA and the daemon's identity are valid")
      ->capture_default_str()
      ->check(CLI::Range(1, 36500));
  offline(init, c, "security init", [&c] { return run_security_init(c.security_init, std::cout, std::cerr); });
  auto* add = security->add_subcommand(
      "add", "Add an identity with its signed permissions (robstridectl security add arm-ctl --role controller)");
  add->add_option("name", c.security_name, "Identity name: letters, digits, '_' or '-'")->required();
  add->add_option("--role", c.security_role, "controller, operator or observer (/usr/share/doc/robstrided/security.md)")
      ->required();
  add->add_option("--days", c.security_days, "Days the identity is valid")
      ->capture_default_str()
      ->check(CLI::Range(1, 36500));
  offline(add, c, "security add", [&c] {
    return run_security_add(c.keystore, c.security_name, c.security_role, c.security_days, std::cout, std::cerr);
  });
  auto* check =
      security->add_subcommand("check", "Check every file of an identity (robstridectl security check operator)");
  check->add_option("name", c.security_name, "Identity name")->required();
  offline(check, c, "security check",
          [&c] { return run_security_check(c.keystore, c.security_name, std::cout, std::cerr); });
  auto* xml =
      security->add_subcommand("xml",
                               "Print a Cyclone DDS configuration that secures any Cyclone program as this identity "
                               "(CYCLONEDDS_URI=\"$(robstridectl security xml observer)\" print_state)");
  xml->add_option("name", c.security_name, "Identity name")->required();
  offline(xml, c, "security xml", [&c] { return run_security_xml(c.keystore, c.security_name, std::cout, std::cerr); });
}

// MotorBridge's --channel --model --motor-id --feedback-id.
void add_compat_target(CLI::App* sub, CompatTarget& t, bool with_motor) {
  sub->add_option("--vendor", t.vendor, "robstride (the only vendor here)")->capture_default_str();
  sub->add_option("--channel", t.channel, "CAN interface")->capture_default_str();
  sub->add_option("--feedback-id", t.feedback_id, "Host id the motor answers to")->capture_default_str();
  sub->add_option("--reply-timeout-ms", t.reply_timeout_ms, "How long to wait for each answer (direct)")
      ->capture_default_str()
      ->check(CLI::Range(1, 5000));
  if (with_motor) {
    sub->add_option("--model", t.model, "Motor model: rs-00 … rs-06, el-05, cybergear")
        ->capture_default_str()
        ->each([&t](const std::string&) { t.model_given = true; });
    sub->add_option("--motor-id", t.motor_id, "CAN id of the motor")->required();
  }
}

void add_compat_commands(CLI::App& app, CommandLine& c) {
  const char* routing = " Goes through robstrided when it owns --channel, straight on the bus otherwise.";
  auto* read = app.add_subcommand(
      "robstride-read-param",
      std::string("MotorBridge form of param get (robstridectl robstride-read-param --channel can0 --model rs-06 "
                  "--motor-id 2 --feedback-id 0xFD --param-id 0x7019 --type f32).") +
          routing);
  add_compat_target(read, c.compat_param.target, true);
  read->add_option("--param-id", c.compat_param.param_id, "0xINDEX or name")->required();
  read->add_option("--type", c.compat_param.type, "u8, u16, u32, i16 or f32; must agree with the table");
  read->add_flag("--json", c.options.json, "Print JSON");
  routed(read, c, "robstride-read-param",
         [&c] { return run_compat_read_param(c.compat_param, c.options, std::cout, std::cerr); });
  auto* write = app.add_subcommand(
      "robstride-write-param",
      std::string("MotorBridge form of param set (robstridectl robstride-write-param --channel can0 --model rs-06 "
                  "--motor-id 2 --feedback-id 0xFD --param-id 0x702A --type u8 --value 1 --verify 1 --store 1).") +
          routing);
  add_compat_target(write, c.compat_param.target, true);
  write->add_option("--param-id", c.compat_param.param_id, "0xINDEX or name")->required();
  write->add_option("--type", c.compat_param.type, "u8, u16, u32, i16 or f32; must agree with the table");
  write->add_option("--value", c.compat_param.value, "Value")->required();
  write->add_option("--verify", c.compat_param.verify, "1: read it back and compare")->check(CLI::Range(0, 1));
  write->add_option("--store", c.compat_param.store, "1: save to flash afterwards (type 22)")->check(CLI::Range(0, 1));
  routed(write, c, "robstride-write-param",
         [&c] { return run_compat_write_param(c.compat_param, c.options, std::cout, std::cerr); });

  auto& r = c.compat_run;
  auto* run = app.add_subcommand(
      "run", std::string("MotorBridge's run (robstridectl run --vendor robstride --channel can0 --model rs-00 "
                         "--motor-id 1 --feedback-id 0xFD --mode pos-vel --pos 1.5 --vlim 1.0 --loc-kp 5 --loop 1 "
                         "--dt-ms 20). enable reports the state --loop times; pos-vel streams the target until the "
                         "motor is there and leaves it holding (through robstrided it disables it at the end: the "
                         "daemon's watchdog wants a streaming client); mit and vel run --loop frames, then stop the "
                         "motor; Ctrl-C stops it.") +
                 routing);
  add_compat_target(run, r.target, true);
  run->add_option("--mode", r.mode, "enable, disable, set-zero, save, pos-vel, mit or vel")->required();
  run->add_option("--zero-exp", r.zero_exp, "1: really send set-zero (without it nothing is sent)")
      ->check(CLI::Range(0, 1));
  run->add_option("--store", r.store, "1: save to flash after set-zero")->check(CLI::Range(0, 1));
  run->add_option("--pos", r.pos, "rad (pos-vel, mit)");
  run->add_option("--vlim", r.vlim, "rad/s speed limit (pos-vel)")->capture_default_str();
  run->add_option("--loc-kp", r.loc_kp, "Position loop gain, written first (pos-vel)")->each([&r](const std::string&) {
    r.loc_kp_given = true;
  });
  run->add_option("--vel", r.vel, "rad/s (vel, mit)");
  run->add_option("--kp", r.kp, "mit");
  run->add_option("--kd", r.kd, "mit");
  run->add_option("--tau", r.tau, "N·m feed-forward (mit)");
  run->add_option("--loop", r.loop, "How many frames (or state reads)")->capture_default_str();
  run->add_option("--dt-ms", r.dt_ms, "Milliseconds between them")->capture_default_str();
  routed(run, c, "run", [&c] { return run_compat_run(c.compat_run, c.options, std::cout, std::cerr); });
}

void add_daemon_commands(CLI::App& app, CommandLine& c) {
  app.add_option("--domain", c.options.domain, robstride::dds::kDomainHelp)
      ->envname(robstride::dds::kDomainVariable)
      ->check(CLI::Range(0, robstride::dds::kMaxDomain));
  app.add_option("--prefix", c.options.prefix, "Topic prefix of the daemon")->capture_default_str();
  app.add_option("--timeout", c.options.timeout_s, "Seconds to wait for the daemon")->capture_default_str();
  app.add_option("--direct", c.direct.interface,
                 "Talk to the motors on this CAN interface (or serial:/dev/ttyUSB0, RobStride's USB-CAN adapter) "
                 "yourself, without the daemon (refused while a daemon owns it); MOTOR is then a CAN id, e.g. "
                 "robstridectl --direct can0 param get 1 mechPos");
  app.add_option("--model", c.direct.model, "--direct and param list: the motors' model, for scaling and ranges")
      ->capture_default_str();
  app.add_option("--host-id", c.direct.host_id, "--direct: the host id to send as")->capture_default_str();
  app.add_flag("--disable-owned-param-guard", c.direct.disable_owned_param_guard,
               "--direct: let param set write run_mode, canTimeout (0 turns the motor's own watchdog off) and the "
               "setpoint refs loc_ref, spd_ref, iq_ref, which the daemon otherwise owns");
  app.add_option("--motor-protocol", c.direct.motor_protocol,
                 "--direct: the protocol the motor speaks, private or mit (robstridectl scan says which)")
      ->check(CLI::IsMember({"private", "mit"}))
      ->capture_default_str();
  app.add_option("--reply-timeout-ms", c.direct.reply_timeout_ms, "--direct: how long to wait for each answer")
      ->capture_default_str()
      ->check(CLI::Range(1, 5000));
  const auto json_flag = [&](CLI::App* sub) { sub->add_flag("--json", c.options.json, "Print JSON"); };

  auto* list = app.add_subcommand("list", "List the daemon's buses and motors (robstridectl list)");
  json_flag(list);
  needs_daemon(list, c, "list", [&c](DaemonClient& d) { return run_list(d, c.options, std::cout, std::cerr); });
  auto* status = app.add_subcommand("status", "One state line per motor (robstridectl status shoulder elbow)");
  status->add_option("motors", c.motors, "Motor names or BUS:ID, or a comma list (default: all)")->delimiter(',');
  json_flag(status);
  needs_daemon(
      status, c, "status", [&c](DaemonClient& d) { return run_status(d, c.options, c.motors, std::cout, std::cerr); },
      [&c](DirectRequester& r) { return run_direct_status(r, c.motors, c.options.json, std::cout, std::cerr); });
  auto* watch =
      app.add_subcommand("watch", "A live table of every motor and bus, refreshed in place (robstridectl watch)");
  watch->add_option("motors", c.motors, "Motor names or BUS:ID, or a comma list (default: all)")->delimiter(',');
  watch->add_option("--duration", c.duration, "Stop after S seconds (default: until Ctrl-C)");
  json_flag(watch);
  needs_daemon(
      watch, c, "watch",
      [&c](DaemonClient& d) { return run_watch(d, c.options, c.motors, c.duration, std::cout, std::cerr); },
      [&c](DirectRequester& r) {
        return run_direct_watch(r, c.motors, c.duration, c.options.json, std::cout, std::cerr);
      });
  for (const char* op : {"enable", "disable", "stop", "clear-fault", "save", "version"}) {
    auto* sub = app.add_subcommand(op, fmt::format("{} motors (robstridectl {} shoulder)", op, op));
    sub->add_option("motors", c.motors, "Motor names or BUS:ID, or a comma list")->required()->delimiter(',');
    if (std::string(op) == "version") {
      json_flag(sub);
    }
    requests(sub, c, op,
             [&c, op](Requester& r) { return run_motor_op(r, c.options, op, c.motors, std::cout, std::cerr); });
  }
  auto* estop =
      app.add_subcommand("estop", "Stop every motor on every bus, latched (robstridectl estop; --release ends it)");
  estop->add_flag("--release", c.release, "Release the e-stop");
  needs_daemon(estop, c, "estop", [&c](DaemonClient& d) { return run_estop(d, c.release, std::cout, std::cerr); });

  auto* set_mode = app.add_subcommand(
      "set-mode", "Switch a motor's control mode (robstridectl set-mode shoulder position); a running motor runs on");
  set_mode->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  set_mode->add_option("mode", c.mode, control_mode_choices())
      ->required()
      ->check(CLI::IsMember(robstride::core::names_in(robstride::core::kControlModes)));
  requests(set_mode, c, "set-mode",
           [&c](Requester& r) { return run_set_mode(r, c.motor, c.mode, std::cout, std::cerr); });

  auto* events = app.add_subcommand(
      "events", "The daemon's events, the newest it kept; -f follows (robstridectl events shoulder -f)");
  events->add_option("motors", c.motors, "Motor names, or a comma list (default: all)")->delimiter(',');
  events->add_flag("-f,--follow", c.follow.follow, "Keep printing events as they come, until Ctrl-C");
  events->add_option("--duration", c.follow.duration_s, "With -f: stop after S seconds");
  json_flag(events);
  needs_daemon(events, c, "events",
               [&c](DaemonClient& d) { return run_events(d, c.options, c.motors, c.follow, std::cout, std::cerr); });
  auto* diagnostics = app.add_subcommand(
      "diagnostics", "Each bus's newest diagnostics: load, period error, frame and motor counters; -f follows");
  diagnostics->add_option("buses", c.buses, "Bus names (default: all)");
  diagnostics->add_flag("-f,--follow", c.follow.follow, "Print every sample as it comes, until Ctrl-C");
  diagnostics->add_option("--duration", c.follow.duration_s, "With -f: stop after S seconds");
  json_flag(diagnostics);
  needs_daemon(diagnostics, c, "diagnostics", [&c](DaemonClient& d) {
    return run_diagnostics(d, c.options, c.buses, c.follow, std::cout, std::cerr);
  });

  auto* param = app.add_subcommand(
      "param", "Motor parameters: list, get, set, dump, load (robstridectl param get shoulder loc_kp)");
  param->require_subcommand(1);
  auto* plist = param->add_subcommand("list", "The parameter table (robstridectl param list)");
  plist->add_flag("--json", c.param_list_json, "Print JSON");
  offline(plist, c, "param list",
          [&c] { return run_param_list(c.param_list_json, c.direct.model, std::cout, std::cerr); });
  auto* get = param->add_subcommand("get", "Read a parameter (robstridectl param get shoulder loc_kp)");
  get->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  get->add_option("param", c.param, "Parameter name or 0xINDEX")->required();
  json_flag(get);
  requests(get, c, "param get",
           [&c](Requester& r) { return run_param_get(r, c.options, c.motor, c.param, std::cout, std::cerr); });
  auto* set =
      param->add_subcommand("set", "Write a parameter (robstridectl param set shoulder limit_spd 3.5 --verify)");
  set->add_option("motor", c.set.motor, "Motor name or BUS:ID")->required();
  set->add_option("param", c.set.param, "Parameter name or 0xINDEX")->required();
  set->add_option("value", c.set.value, "Value")->required();
  set->add_option("--type", c.set.type, "u8, u16, u32, i16 or f32; must agree with the table");
  set->add_flag("--verify", c.set.verify, "Read it back and compare");
  set->add_flag("--store", c.set.store, "Save to flash afterwards (type 22)");
  requests(set, c, "param set", [&c](Requester& r) { return run_param_set(r, c.set, std::cout, std::cerr); });

  auto* dump =
      param->add_subcommand("dump", "Back up a motor's parameters (robstridectl param dump shoulder -o shoulder.yaml)");
  dump->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  dump->add_option("-o,--output", c.file, "YAML file (default: standard output)");
  requests(dump, c, "param dump",
           [&c](Requester& r) { return run_param_dump(r, c.motor, c.file, std::cout, std::cerr); });
  auto* load =
      param->add_subcommand("load", "Restore a backup (robstridectl param load shoulder shoulder.yaml --store)");
  load->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  load->add_option("file", c.file, "YAML file written by param dump")->required()->check(CLI::ExistingFile);
  load->add_flag("--store", c.store, "Save to flash afterwards");
  load->add_flag("--force", c.force, "Load a dump of another motor model too");
  requests(load, c, "param load",
           [&c](Requester& r) { return run_param_load(r, c.motor, c.file, c.store, c.force, std::cout, std::cerr); });

  auto* move =
      app.add_subcommand("move",
                         "Bring-up setpoints for a while, then disable (robstridectl move shoulder --mode position "
                         "--position 0.5 --duration 2)");
  move->add_option("motor", c.move.motor, "Motor name or BUS:ID")->required();
  move->add_option("--mode", c.move.mode, control_mode_choices())
      ->capture_default_str()
      ->check(CLI::IsMember(robstride::core::names_in(robstride::core::kControlModes)));
  move->add_option("--position", c.move.position, "rad (mit, position)");
  move->add_option("--velocity", c.move.velocity, "rad/s (mit, velocity)");
  move->add_option("--kp", c.move.kp, "mit");
  move->add_option("--kd", c.move.kd, "mit, damp");
  move->add_option("--torque", c.move.torque, "N·m feed-forward (mit)");
  move->add_option("--current", c.move.current, "A (current)");
  move->add_option("--velocity-limit", c.move.velocity_limit, "rad/s (position)");
  move->add_option("--current-limit", c.move.current_limit, "A (velocity)");
  move->add_option("--acceleration", c.move.acceleration, "rad/s² (velocity)");
  move->add_option("--duration", c.move.duration_s, "s")->capture_default_str()->check(CLI::Range(0.01, 600.0));
  move->add_option("--rate", c.move.rate_hz, "setpoints/s")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  needs_daemon(move, c, "move", [&c](DaemonClient& d) { return run_move(d, c.move, std::cout, std::cerr); });
  auto* record =
      app.add_subcommand("record",
                         "State samples to CSV, or the daemon's topics to MCAP (robstridectl record "
                         "shoulder -o run.csv --duration 10; record -o run.mcap --format mcap --duration 60)");
  record->add_option("motors", c.motors, "Motor names, or a comma list (default: all; csv only)")->delimiter(',');
  record->add_option("-o,--output", c.file, "CSV file, or - for standard output; MCAP file")->required();
  record->add_option("--duration", c.duration, "s")->required()->check(CLI::Range(0.01, 86400.0));
  record->add_option("--format", c.record_format, "csv (state samples) or mcap (ROS 2 CDR, for Foxglove and ros2 bag)")
      ->capture_default_str()
      ->check(CLI::IsMember({"csv", "mcap"}));
  record
      ->add_option("--topics", c.topics, "mcap: a comma list of state, events, diagnostics, parameters (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"state", "events", "diagnostics", "parameters"}));
  record->add_option("--max-mib", c.max_mib, "mcap: end the recording before the file passes this size (MiB)")
      ->check(CLI::Range(0.0625, 1.0e6));
  needs_daemon(
      record, c, "record",
      [&c](DaemonClient& d) {
        if (c.record_format == "csv") {
          return run_record(d, c.motors, c.file, c.duration, std::cout, std::cerr);
        }
        if (!c.motors.empty()) {
          std::cerr << "robstridectl: record --format mcap keeps whole topics (every motor's state): give no motor "
                       "names\n";
          return kExitUsage;
        }
        return run_record_mcap(d, McapRecordOptions{c.file, c.duration, c.topics, c.max_mib}, std::cout, std::cerr);
      },
      [&c](DirectRequester& r) {
        if (c.record_format == "mcap") {
          std::cerr << "robstridectl: record --format mcap records the daemon's topics; with --direct use csv\n";
          return kExitUsage;
        }
        return run_direct_record(r, c.motors, c.file, c.duration, std::cout, std::cerr);
      });

  auto* zero = app.add_subcommand("zero", "Make the current position zero (robstridectl zero shoulder --confirm)");
  zero->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  zero->add_flag("--confirm", c.confirm, "Needed: without it nothing is sent");
  zero->add_flag("--store", c.store, "Save to flash afterwards");
  requests(zero, c, "zero",
           [&c](Requester& r) { return run_zero(r, c.motor, c.confirm, c.store, std::cout, std::cerr); });
  auto* calibrate = app.add_subcommand(
      "calibrate",
      "Encoder calibration as RobStride's manual describes it: iq_test, a boot unloaded, the check; and cogging "
      "compensation (robstridectl calibrate knee shows the plan, sends nothing)");
  calibrate->add_option("motor", c.calibrate.motor, "Motor name or BUS:ID")->required();
  calibrate->add_flag("--confirm", c.calibrate.confirm, "Needed to write anything: without it the plan is printed");
  calibrate->add_flag("--check", c.calibrate.check, "After the boot: read back what the calibration left");
  calibrate->add_option("--cogging", c.calibrate.cogging, "on or off: cogging compensation (alveolous_open)")
      ->check(CLI::IsMember({"on", "off"}));
  needs_daemon(
      calibrate, c, "calibrate",
      [&c](DaemonClient& d) {
        std::optional<MotorView> state;
        for (const auto& bus : d.buses()) {
          for (const auto& m : bus.motors) {
            if (m.name == c.calibrate.motor || robstride::client::where(m) == c.calibrate.motor) {
              state = m;
            }
          }
        }
        return run_calibrate(d, state, c.calibrate, std::cout, std::cerr);
      },
      [&c](DirectRequester& r) { return run_direct_calibrate(r, c.calibrate, std::cout, std::cerr); });
  auto* set_id = app.add_subcommand("set-id", "Change a motor's CAN id (robstridectl set-id shoulder 5 --confirm)");
  set_id->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  set_id->add_option("new_id", c.new_id, "1..127")->required();
  set_id->add_flag("--confirm", c.confirm, "Needed: without it nothing is sent");
  requests(set_id, c, "set-id",
           [&c](Requester& r) { return run_set_id(r, c.motor, c.new_id, c.confirm, std::cout, std::cerr); });
  auto* set_protocol =
      app.add_subcommand("set-protocol",
                         "Switch a motor between the private and the MIT protocol, from its next power cycle "
                         "(robstridectl set-protocol knee mit --confirm)");
  set_protocol->add_option("motor", c.motor, "Motor name or BUS:ID")->required();
  set_protocol->add_option("protocol", c.protocol, "private or mit")->required();
  set_protocol->add_flag("--confirm", c.confirm, "Needed: without it nothing is sent");
  requests(set_protocol, c, "set-protocol",
           [&c](Requester& r) { return run_set_protocol(r, c.motor, c.protocol, c.confirm, std::cout, std::cerr); });
  auto* scan = app.add_subcommand("scan", "Find the motors on a bus (robstridectl scan left_leg --end-id 20)");
  scan->add_option("bus", c.scan.bus, "Bus name from the daemon's configuration (not with --direct)");
  scan->add_option("--start-id", c.scan.first, "First id")->capture_default_str();
  scan->add_option("--end-id", c.scan.last, "Last id")->capture_default_str();
  scan->add_option("--host-ids,--feedback-ids", c.scan.host_ids, "Host ids to try, e.g. 0xFD,0xFF,0xFE,0x00,0xAA")
      ->delimiter(',');
  scan->add_option("--protocol", c.scan.protocol,
                   "Probe in both protocols (default), private or mit; an MIT-protocol probe is an 11-bit frame "
                   "that other vendors' motors on the bus may read as a command")
      ->check(CLI::IsMember({"both", "private", "mit"}))
      ->capture_default_str();
  scan->add_option("--vendor", c.compat_scan.vendor, "MotorBridge form: robstride");
  scan->add_option("--channel", c.compat_scan.channel,
                   "MotorBridge form: scan this CAN interface, through robstrided when it owns it, else directly "
                   "(robstridectl scan --vendor robstride --channel can0 --start-id 1 --end-id 127 --feedback-ids "
                   "0xFD,0xFF,0xFE,0x00,0xAA)");
  json_flag(scan);
  // MotorBridge's form (--channel) routes itself; the daemon's form names a configured bus.
  scan->callback([&c, scan] {
    if (scan->count("--channel") > 0) {
      c.action = Action{
          "scan", false, [&c] { return run_compat_scan(c.compat_scan, c.scan, c.options, std::cout, std::cerr); },
          {},     {},    {}};
    } else {
      c.action =
          Action{"scan", false, {}, [&c](Requester& r) { return run_scan(r, c.options, c.scan, std::cout, std::cerr); },
                 {},     {}};
    }
  });
}

// robstridectl help [COMMAND [SUBCOMMAND]]: the same text as COMMAND --help.
void add_help(CLI::App& app, CommandLine& c) {
  CLI::App* help = app.add_subcommand("help", "Help on a command (robstridectl help param set)");
  help->add_option("command", c.help_words, "The command, e.g. param set");
  offline(help, c, "help", [&app, &c] {
    const CLI::App* target = &app;
    for (const std::string& word : c.help_words) {
      if (const auto unknown = unknown_command(*target, {word})) {
        std::cerr << unknown_command_message(*unknown);
        return kExitUsage;
      }
      target = target->get_subcommand(word);
    }
    std::cout << target->help();
    return kExitOk;
  });
}

constexpr std::array<robstride::cli_docs::ManPageEntry, 3> kManPageFiles{
    {{"/etc/robstrided/cyclonedds.xml", "The DDS configuration used when CYCLONEDDS_URI is unset (loopback only)."},
     {"/etc/robstrided/keystore", "The default DDS Security keystore (--keystore, $ROS_SECURITY_KEYSTORE)."},
     {"/usr/share/doc/robstrided/bring-up.md", "The first day with a motor, command by command."}}};
constexpr std::array<robstride::cli_docs::ManPageEntry, 6> kManPageExamples{
    {{"robstridectl status", "One state line per motor of the running daemon."},
     {"robstridectl param get shoulder loc_kp", "Read a parameter from the motor."},
     {"robstridectl param set shoulder limit_spd 5 --verify", "Write a parameter and read it back."},
     {"robstridectl move shoulder --mode position --position 0.5 --duration 2",
      "Bring-up: hold a position for two seconds, within the daemon's limits, then disable."},
     {"robstridectl estop", "Stop every motor on every bus, latched; robstridectl estop --release ends it."},
     {"robstridectl --direct can0 scan", "Find the motors on can0 with no daemon running."}}};

// Hidden: the build generates the man page and the bash completion with these.
void add_generated_docs(CLI::App& app, CommandLine& c) {
  CLI::App* man = app.add_subcommand("man", "Print robstridectl's manual page (roff)")->group("");
  offline(man, c, "man", [&app] {
    std::cout << robstride::cli_docs::man_page(
        app, "robstridectl", 1, robstride::kVersion,
        {"admin and operator tool for RobStride actuators and robstrided",
         "Through a running robstrided (over DDS) or, with --direct IFACE, straight on a CAN bus no daemon owns: "
         "motor state, parameters, enable and disable, zero, save, scan, set-id, e-stop, and MotorBridge's command "
         "forms. It never moves a motor beyond the daemon's configured limits; --direct applies the motor model's "
         "ranges.",
         kManPageFiles, kManPageExamples, "robstrided(8), robstride-sim(1), robstride-web(1), candump(1)"});
    return kExitOk;
  });
  CLI::App* completion =
      app.add_subcommand("completion", "Print a shell completion script (robstridectl completion bash)")->group("");
  completion->add_option("shell", c.shell, "bash")->required()->check(CLI::IsMember({"bash"}));
  offline(completion, c, "completion", [&app] {
    std::string models(robstride::protocol::model_name_list());
    models.erase(std::remove(models.begin(), models.end(), ','), models.end());
    std::string params;
    for (const auto& p : robstride::protocol::parameter_table()) {
      params += fmt::format("{}{}", params.empty() ? "" : " ", p.name);
    }
    robstride::cli_docs::CompletionSources sources;
    sources.motor_lister = kCompletionMotorLister;
    sources.helpers = kCompletionHelpers;
    sources.values = {{"--model", models},
                      {"--direct", std::string(kCompletionInterfaceLister)},
                      {"--channel", std::string(kCompletionInterfaceLister)},
                      {"param", params}};
    sources.no_motor_names_with = {"--direct"};
    std::cout << robstride::cli_docs::bash_completion(app, "robstridectl", sources);
    return kExitOk;
  });
}

}  // namespace

void define_command_line(CLI::App& app, CommandLine& c) {
  c.keystore = robstride::security::default_keystore().string();
  add_help(app, c);
  add_decode(app, c);
  add_bus_check(app, c);
  add_busload(app, c);
  add_daemon_commands(app, c);
  add_compat_commands(app, c);
  add_security_commands(app, c);
  add_generated_docs(app, c);
}

int run_action(CommandLine& c) {
  Action& action = c.action;
  if (!action.run && !action.request && !action.daemon) {
    std::cerr << "robstridectl: no command given (robstridectl --help lists them)\n";
    return kExitUsage;
  }
  if (action.offline) {
    return action.run();
  }
  if (!c.identity.empty()) {
    try {
      c.options.identity = robstride::security::load_identity(c.keystore, c.identity);
    } catch (const std::exception& e) {
      std::cerr << "robstridectl: --identity " << c.identity << ": " << e.what() << '\n';
      return kExitUsage;
    }
  }
  if (action.run) {
    return action.run();
  }
  if (!c.direct.interface.empty()) {
    if (action.direct) {
      return with_direct_requester(c.direct, std::cerr, [&](DirectRequester& bus) { return action.direct(bus); });
    }
    if (action.daemon) {
      std::cerr << fmt::format(
          "robstridectl: {} needs the daemon; without it use run --vendor robstride --channel {} ... (see "
          "robstridectl run --help)\n",
          action.name, c.direct.interface);
      return kExitUsage;
    }
    return with_direct_requester(c.direct, std::cerr, [&](DirectRequester& requester) {
      c.scan.bus = c.direct.interface;
      return action.request(requester);
    });
  }
  DaemonClient client(c.options.domain, c.options.prefix, c.options.timeout_s,
                      c.options.identity ? &*c.options.identity : nullptr, "robstridectl");
  const int code = action.request ? action.request(client) : action.daemon(client);
  print_warnings(client, std::cerr);
  return code;
}

}  // namespace robstridectl
