// SPDX-License-Identifier: Apache-2.0
#include "daemon_commands.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include <thread>
#include "robstride/dds/wire.hpp"

#include "decode_command.hpp"
#include "exit_codes.hpp"
#include "mode_choices.hpp"
#include "motor_table.hpp"
#include "robstride/client/json.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/motor_event.hpp"
#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstridectl {

namespace dds = robstride::dds;
namespace core = robstride::core;
namespace rp = robstride::protocol;
using nlohmann::json;

namespace {

dds::msg::Request request_for(core::AdminOp op, const std::string& motor) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  return r;
}

// Motor names asked for that no bus has: said, with the known ones.

// A parameter by name or 0xINDEX, from the table.
const rp::ParamInfo* find_param(const std::string& text, std::ostream& err) {
  const rp::ParamInfo* info = nullptr;
  if (text.rfind("0x", 0) == 0 || text.rfind("0X", 0) == 0) {
    try {
      info = rp::find_parameter(static_cast<std::uint16_t>(std::stoul(text, nullptr, 16)));
    } catch (const std::exception&) {
      info = nullptr;
    }
  } else {
    info = rp::find_parameter(std::string_view(text));
  }
  if (info == nullptr) {
    err << fmt::format("robstridectl: unknown parameter '{}'; `robstridectl param list` shows them\n", text);
  }
  return info;
}

}  // namespace

bool check_known(const std::vector<BusView>& buses, const std::vector<std::string>& wanted, std::ostream& err) {
  std::vector<std::string> known;
  for (const auto& bus : buses) {
    for (const auto& m : bus.motors) {
      known.push_back(m.name);
      known.push_back(fmt::format("{}:{}", m.bus, m.id));
    }
  }
  bool ok = true;
  for (const auto& name : wanted) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::vector<std::string> names;
      for (const auto& bus : buses) {
        for (const auto& m : bus.motors) {
          names.push_back(m.name);
        }
      }
      err << fmt::format("robstridectl: unknown motor '{}'; the daemon has: {}\n", name, fmt::join(names, ", "));
      ok = false;
    }
  }
  return ok;
}

int run_list(DaemonClient& client, const DaemonOptions& options, std::ostream& out, std::ostream& err) {
  const auto buses = client.buses();
  if (buses.empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  if (options.json) {
    json all = json::array();
    for (const auto& bus : buses) {
      for (const auto& m : bus.motors) {
        all.push_back(robstride::client::motor_layout_json(m));
      }
    }
    out << all.dump() << '\n';
    return kExitOk;
  }
  for (const auto& bus : buses) {
    out << fmt::format("bus {}: {} motor(s)\n", bus.bus, bus.motors.size());
    for (const auto& m : bus.motors) {
      out << fmt::format("  {:<12} {}:{:<3} {:<9} mode {}\n", m.name, m.bus, m.id, m.model, mode_name(m.mode));
    }
  }
  return kExitOk;
}

int run_status(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& motors,
               std::ostream& out, std::ostream& err) {
  const auto buses = client.buses();
  if (buses.empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  if (!check_known(buses, motors, err)) {
    return kExitMotorError;  // like every command the daemon answers "unknown motor"
  }
  if (options.json) {
    json all = json::array();
    for (const auto& bus : buses) {
      for (const auto& m : bus.motors) {
        const bool wanted = motors.empty() || std::find(motors.begin(), motors.end(), m.name) != motors.end() ||
                            std::find(motors.begin(), motors.end(), fmt::format("{}:{}", m.bus, m.id)) != motors.end();
        if (wanted) {
          json j = robstride::client::motor_json(m);
          const std::int64_t age = robstride::client::sample_age_ns(bus.wall_ns);
          j["sample_age_ms"] = static_cast<double>(age) / 1e6;
          j["stale"] = age > robstride::client::kStaleStateNs;
          all.push_back(std::move(j));
        }
      }
    }
    out << all.dump() << '\n';
    return kExitOk;
  }
  for (const auto& bus : buses) {
    if (const std::int64_t age = robstride::client::sample_age_ns(bus.wall_ns);
        age > robstride::client::kStaleStateNs) {
      out << fmt::format(
          "STALE: the newest state of bus {} is {:.1f} s old (is robstrided stopped, hung or "
          "overloaded?)\n",
          bus.bus, static_cast<double>(age) * 1e-9);
    }
  }
  SetupFailures failures;
  client.take_events([&failures](const EventView& e) { failures.take(e); });
  print_motor_table(buses, motors, failures, colour_wanted(), out);
  for (const auto& bus : buses) {
    out << fmt::format("bus {}: state sample {:.1f} ms old\n", bus.bus,
                       static_cast<double>(robstride::client::sample_age_ns(bus.wall_ns)) / 1e6);
  }
  return kExitOk;
}

int run_watch(DaemonClient& client, const DaemonOptions& options, const std::vector<std::string>& motors,
              double duration_s, std::ostream& out, std::ostream& err) {
  using Clock = std::chrono::steady_clock;
  // No state for this long, or the state writer's liveliness lost: what is shown is old.
  constexpr auto kStaleAfter = std::chrono::seconds(1);
  const bool terminal = isatty(STDOUT_FILENO) == 1;
  const auto start = Clock::now();
  std::map<std::string, BusView> latest;
  std::map<std::string, Clock::time_point> arrived;
  for (auto& bus : client.buses()) {
    arrived[bus.bus] = Clock::now();
    latest[bus.bus] = std::move(bus);
  }
  if (latest.empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  std::vector<BusView> buses;
  buses.reserve(latest.size());
  for (const auto& [name, view] : latest) {
    buses.push_back(view);
  }
  if (!check_known(buses, motors, err)) {
    return kExitMotorError;  // like every command the daemon answers "unknown motor"
  }
  SetupFailures failures;
  const bool colour = colour_wanted();
  while (duration_s <= 0 || Clock::now() - start < std::chrono::duration<double>(duration_s)) {
    client.take_state([&](const BusView& view) {
      latest[view.bus] = view;
      arrived[view.bus] = Clock::now();
    });
    const auto now = Clock::now();
    const bool alive = client.daemon_alive();
    buses.clear();
    std::vector<std::string> stale;
    for (const auto& [name, view] : latest) {
      buses.push_back(view);
      if (!alive || now - arrived[name] > kStaleAfter) {
        stale.push_back(fmt::format("{} ({:.1f} s)", name, std::chrono::duration<double>(now - arrived[name]).count()));
      }
    }
    if (terminal) {
      out << "\x1b[H\x1b[2J";  // home and clear: the table refreshes in place
    }
    if (options.json) {
      json all = json::array();
      for (const auto& bus : buses) {
        const bool bus_stale = !alive || now - arrived[bus.bus] > kStaleAfter;
        for (const auto& m : bus.motors) {
          json j = robstride::client::motor_json(m);
          j["stale"] = bus_stale;
          all.push_back(std::move(j));
        }
      }
      out << all.dump() << '\n';
    } else {
      if (!stale.empty()) {
        out << fmt::format(
            "STALE: no state from robstrided on {}{}; below is the last it sent (is it stopped, hung or "
            "overloaded?)\n",
            fmt::join(stale, ", "), alive ? "" : ", and its liveliness is lost");
      }
      client.take_events([&failures](const EventView& e) { failures.take(e); });
      print_motor_table(buses, motors, failures, colour, out);
      for (const auto& bus : buses) {
        if (const auto d = client.diagnostics(bus.bus)) {
          out << fmt::format(
              "bus {} ({}): load {:.1f} %, period error p99 {} us max {} us, overruns {}, {}, "
              "{} error frames, {} dropped, {} failed\n",
              d->bus, d->interface, d->bus_load * 100.0, d->error_p99_ns / 1000, d->error_max_ns / 1000, d->overruns,
              d->bus_state, d->error_frames, d->frames_dropped, d->send_failed);
        }
      }
    }
    out.flush();
    print_warnings(client, err);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return kExitOk;
}

int run_motor_op(Requester& client, const DaemonOptions& options, const std::string& op,
                 const std::vector<std::string>& motors, std::ostream& out, std::ostream& err) {
  core::AdminOp admin_op = core::AdminOp::enable;
  if (op == "enable") {
    admin_op = core::AdminOp::enable;
  } else if (op == "disable" || op == "stop") {
    admin_op = core::AdminOp::disable;
  } else if (op == "clear-fault") {
    admin_op = core::AdminOp::clear_fault;
  } else if (op == "save") {
    admin_op = core::AdminOp::save;
  } else if (op == "version") {
    admin_op = core::AdminOp::version;
  }
  int worst = kExitOk;
  json all = json::array();
  for (const auto& motor : motors) {
    const auto reply = client.ask(request_for(admin_op, motor));
    if (options.json && reply && admin_op == core::AdminOp::version) {
      all.push_back(json{{"motor", motor},
                         {"status", reply->status},
                         {"message", reply->message},
                         {"version", fmt::format("{}.{}.{}.{}", reply->version[0], reply->version[1], reply->version[2],
                                                 reply->version[3])}});
      worst = std::max(worst, reply->ok() ? kExitOk : kExitMotorError);
      continue;
    }
    if (op == "stop" && reply && reply->ok()) {
      // What the user asked for, in the user's word: stop is a disable (type 4).
      out << fmt::format("stop {}: ok: the motor is disabled and holds no torque\n", motor);
      continue;
    }
    worst = std::max(worst, report(reply, client, out, err));
  }
  if (options.json && admin_op == core::AdminOp::version) {
    out << all.dump() << '\n';
  }
  return worst;
}

int run_set_mode(Requester& client, const std::string& motor, const std::string& mode_name, std::ostream& out,
                 std::ostream& err) {
  const auto mode = core::control_mode_named(mode_name);
  if (!mode) {
    err << fmt::format("robstridectl: set-mode {}: use {}\n", mode_name, control_mode_choices());
    return kExitUsage;
  }
  dds::msg::Request r = request_for(core::AdminOp::set_mode, motor);
  r.mode = dds::wire::to_wire(*mode);
  return report(client.ask(r), client, out, err);
}

int run_estop(DaemonClient& client, bool release, std::ostream& out, std::ostream& err) {
  dds::msg::Request r{};
  r.op = release ? dds::wire::kOpEstopRelease : dds::wire::kOpEstop;
  return report(client.ask(r), client, out, err);
}

int run_param_get(Requester& client, const DaemonOptions& options, const std::string& motor, const std::string& param,
                  std::ostream& out, std::ostream& err) {
  const rp::ParamInfo* info = find_param(param, err);
  if (info == nullptr) {
    return kExitUsage;
  }
  auto r = request_for(core::AdminOp::read_param, motor);
  r.param = info->index;
  const auto reply = client.ask(r);
  if (options.json && reply && reply->ok()) {
    out << json{{"motor", motor},
                {"param", info->name},
                {"index", fmt::format("0x{:04X}", info->index)},
                {"type", rp::param_type_name(info->type)},
                {"unit", info->unit},
                {"value", reply->value}}
               .dump()
        << '\n';
    return kExitOk;
  }
  return report(reply, client, out, err);
}

int run_param_set(Requester& client, const ParamSetOptions& o, std::ostream& out, std::ostream& err) {
  const rp::ParamInfo* info = find_param(o.param, err);
  if (info == nullptr) {
    return kExitUsage;
  }
  if (!o.type.empty() && rp::param_type_named(o.type) != info->type) {
    err << fmt::format("robstridectl: --type {} disagrees with the table: {} (0x{:04X}) is {}; drop --type or fix it\n",
                       o.type, info->name, info->index, rp::param_type_name(info->type));
    return kExitUsage;
  }
  auto r = request_for(core::AdminOp::write_param, o.motor);
  r.param = info->index;
  r.value = o.value;
  r.verify = o.verify;
  r.store = o.store;
  return report(client.ask(r), client, out, err);
}

int run_zero(Requester& client, const std::string& motor, bool confirm, bool store, std::ostream& out,
             std::ostream& err) {
  if (!confirm) {
    err << fmt::format(
        "robstridectl: zero makes where {} stands now its new zero position; nothing was sent. "
        "Disable the motor, place the joint, then run: robstridectl zero {} --confirm\n",
        motor, motor);
    return kExitUsage;
  }
  auto r = request_for(core::AdminOp::zero, motor);
  r.store = store;
  return report(client.ask(r), client, out, err);
}

int run_set_id(Requester& client, const std::string& motor, int new_id, bool confirm, std::ostream& out,
               std::ostream& err) {
  if (new_id < 1 || new_id > 127) {
    err << fmt::format("robstridectl: new id {} is outside 1..127\n", new_id);
    return kExitUsage;
  }
  if (!confirm) {
    err << fmt::format(
        "robstridectl: set-id changes the CAN id {} answers to (the configuration must follow); nothing was sent. "
        "Run: robstridectl set-id {} {} --confirm\n",
        motor, motor, new_id);
    return kExitUsage;
  }
  auto r = request_for(core::AdminOp::set_id, motor);
  r.new_id = static_cast<std::uint8_t>(new_id);
  return report(client.ask(r), client, out, err);
}

int run_set_protocol(Requester& client, const std::string& motor, const std::string& protocol, bool confirm,
                     std::ostream& out, std::ostream& err) {
  if (protocol != "private" && protocol != "mit") {
    err << fmt::format("robstridectl: protocol '{}': private or mit\n", protocol);
    return kExitUsage;
  }
  if (!confirm) {
    err << fmt::format(
        "robstridectl: set-protocol makes {} speak the {} protocol after its next power cycle: until its "
        "configuration says protocol: {}, the daemon cannot drive it; nothing was sent. Run: robstridectl "
        "set-protocol {} {} --confirm\n",
        motor, protocol == "mit" ? "MIT" : "private", protocol, motor, protocol);
    return kExitUsage;
  }
  auto r = request_for(core::AdminOp::set_protocol, motor);
  r.protocol = dds::wire::to_wire(protocol == "mit" ? rp::Protocol::mit : rp::Protocol::private_can);
  return report(client.ask(r), client, out, err);
}

namespace {

std::optional<ReplyView> ask_simple_request(Requester& client, core::AdminOp op, const std::string& motor) {
  return client.ask(request_for(op, motor));
}

}  // namespace

int run_scan(Requester& client, const DaemonOptions& options, const ScanOptions& scan, std::ostream& out,
             std::ostream& err) {
  if (scan.bus.empty()) {
    err << "robstridectl: scan: which bus? e.g. robstridectl scan left_leg (robstridectl list shows them), or "
           "robstridectl --direct can0 scan without a daemon\n";
    return kExitUsage;
  }
  if (scan.first < 1 || scan.last > 127 || scan.first > scan.last) {
    err << fmt::format("robstridectl: scan ids {}..{}: use 1 <= --start-id <= --end-id <= 127\n", scan.first,
                       scan.last);
    return kExitUsage;
  }
  std::vector<std::uint8_t> hosts;
  try {
    for (const auto& h : scan.host_ids) {
      hosts.push_back(parse_byte_value(h, "--host-ids"));
    }
  } catch (const std::invalid_argument& e) {
    err << "robstridectl: " << e.what() << '\n';
    return kExitUsage;
  }
  if (hosts.size() > 8) {
    err << "robstridectl: at most 8 --host-ids\n";
    return kExitUsage;
  }
  const std::optional<core::ScanProtocols> protocols = scan.protocol == "both"      ? core::ScanProtocols::both
                                                       : scan.protocol == "private" ? core::ScanProtocols::private_only
                                                       : scan.protocol == "mit"     ? core::ScanProtocols::mit_only
                                                                                : std::optional<core::ScanProtocols>{};
  if (!protocols) {
    err << fmt::format("robstridectl: scan --protocol '{}': both, private or mit\n", scan.protocol);
    return kExitUsage;
  }
  std::string bus = scan.bus;
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(core::AdminOp::scan);
  dds::set_text(r.bus, bus);
  r.scan_first = static_cast<std::uint8_t>(scan.first);
  r.scan_last = static_cast<std::uint8_t>(scan.last);
  r.scan_protocols = dds::wire::to_wire(*protocols);
  r.host_ids = {static_cast<std::uint32_t>(hosts.size()), static_cast<std::uint32_t>(hosts.size()), hosts.data(),
                false};
  const bool terminal = isatty(STDERR_FILENO) == 1;
  const auto reply = client.ask(r, [&](const ReplyView& progress) {
    if (terminal) {
      err << fmt::format("\rscanning {} ids {}..{}: probe {} of {}, {} found", bus, scan.first, scan.last,
                         progress.probed, progress.to_probe, progress.found.size())
          << std::flush;
    }
  });
  if (terminal) {
    err << '\n';
  }
  if (!reply || !reply->ok()) {
    return report(reply, client, out, err);
  }
  // What each id is: its configured name and model (through the daemon) and its firmware.
  struct Described {
    ReplyView::Found found;
    std::optional<MotorIdentity> who;
    std::string firmware;
  };
  std::vector<Described> described;
  for (const auto& f : reply->found) {
    // Through the daemon an unconfigured id cannot be asked anything; directly, every id can.
    const auto who = client.identify(fmt::format("{}:{}", bus, f.id));
    const bool configured = who && who->configured;
    Described d{f, configured ? who : std::nullopt, {}};
    if (who && !f.mit) {  // the MIT protocol has no version query
      const auto version = ask_simple_request(client, core::AdminOp::version, configured ? who->where : who->name);
      if (version && version->ok()) {
        d.firmware = fmt::format("{}.{}.{}.{}", version->version[0], version->version[1], version->version[2],
                                 version->version[3]);
      }
    }
    described.push_back(std::move(d));
  }
  if (options.json) {
    json all = json::array();
    for (const auto& d : described) {
      all.push_back(json{{"id", d.found.id},
                         {"protocol", d.found.mit ? "mit" : "private"},
                         {"host_id", d.found.mit ? json(nullptr) : json(d.found.host_id)},
                         {"uid", d.found.mit ? json(nullptr) : json(fmt::format("{:02X}", fmt::join(d.found.uid, "")))},
                         {"name", d.who ? json(d.who->name) : json(nullptr)},
                         {"model", d.who ? json(d.who->model) : json(nullptr)},
                         {"firmware", d.firmware.empty() ? json(nullptr) : json(d.firmware)}});
    }
    out << all.dump() << '\n';
    return described.empty() ? kExitMotorError : kExitOk;
  }
  out << reply->message << '\n';
  for (const auto& d : described) {
    const std::string name = d.who ? d.who->name : "(not configured)";
    if (d.found.mit) {
      out << fmt::format("  id {:>3}  {:<12} {:<9} MIT protocol (no firmware version or uid in it)\n", d.found.id, name,
                         d.who ? d.who->model : "?");
      continue;
    }
    out << fmt::format("  id {:>3}  {:<12} {:<9} firmware {:<9} host id 0x{:02X}  uid {:02X}\n", d.found.id, name,
                       d.who ? d.who->model : "?", d.firmware.empty() ? "?" : d.firmware, d.found.host_id,
                       fmt::join(d.found.uid, ""));
  }
  if (described.empty()) {
    err << fmt::format(
        "robstridectl: no motor answered on {} (ids {}..{}): check the motors' power, the wiring and its two 120 Ω "
        "terminations, the bitrate (1 Mbit/s), and that the motors answer one of the host ids tried "
        "(--host-ids); docs/bring-up.md walks through it\n",
        bus, scan.first, scan.last);
    return kExitMotorError;
  }
  return kExitOk;
}

namespace {

json range_json(const rp::ParamInfo& p, const rp::ModelSpec& spec) {
  const auto range = rp::param_range(p, spec);
  if (!range) {
    return nullptr;
  }
  return json{{"min", range->min}, {"max", std::isinf(range->max) ? json(nullptr) : json(range->max)}};
}

}  // namespace

int run_param_list(bool json_output, const std::string& model_name, std::ostream& out, std::ostream& err) {
  const auto model = rp::model_named(model_name);
  if (!model) {
    err << fmt::format("robstridectl: --model {}: unknown model; use rs-00 … rs-06, el-05 or cybergear\n", model_name);
    return kExitUsage;
  }
  const rp::ModelSpec spec = rp::model_spec(*model);
  if (json_output) {
    json all = json::array();
    for (const auto& p : rp::parameter_table()) {
      all.push_back(json{{"index", fmt::format("0x{:04X}", p.index)},
                         {"name", p.name},
                         {"type", rp::param_type_name(p.type)},
                         {"unit", p.unit},
                         {"access", rp::param_access_name(p.access)},
                         {"default", p.default_text},
                         {"range", range_json(p, spec)},
                         {"description", p.description}});
    }
    out << all.dump() << '\n';
    return kExitOk;
  }
  out << fmt::format("{:<7} {:<15} {:<4} {:<10} {:<3} {:<22} {}\n", "index", "name", "type", "unit", "rw",
                     fmt::format("range ({})", rp::model_name(*model)), "description");
  for (const auto& p : rp::parameter_table()) {
    std::string range = "-";
    if (const auto r = rp::param_range(p, spec)) {
      range = rp::format_range(*r, "");
    }
    out << fmt::format("0x{:04X}  {:<15} {:<4} {:<10} {:<3} {:<22} {}\n", p.index, p.name, rp::param_type_name(p.type),
                       p.unit, rp::param_access_name(p.access), range, p.description);
  }
  return kExitOk;
}

int report(const std::optional<ReplyView>& reply, Requester& client, std::ostream& out, std::ostream& err) {
  if (!reply) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  if (!reply->ok()) {
    err << "robstridectl: " << reply->message << '\n';
    return kExitMotorError;
  }
  out << reply->message << '\n';
  return kExitOk;
}

}  // namespace robstridectl
