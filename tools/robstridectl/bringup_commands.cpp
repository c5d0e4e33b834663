// SPDX-License-Identifier: Apache-2.0
#include "bringup_commands.hpp"

#include <fmt/format.h>

#include <yaml-cpp/yaml.h>
#include <atomic>
#include <cmath>
#include <csignal>

#include <chrono>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <thread>

#include "exit_codes.hpp"
#include "mode_choices.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/parameters.hpp"
#include "robstride/version.hpp"

namespace robstridectl {

namespace dds = robstride::dds;
namespace core = robstride::core;
namespace rp = robstride::protocol;
using Clock = std::chrono::steady_clock;

namespace {

// A backup carries the motor's tuning and its zero frame. The daemon sets the
// rest itself (daemon-owned parameters from the configuration and the
// setpoints, limit parameters from the limits, on every enable).
bool in_backup(const rp::ParamInfo& info) {
  return info.param_class == rp::ParamClass::tuning || info.param_class == rp::ParamClass::zero_frame;
}

std::optional<ReplyView> ask_param(Requester& client, core::AdminOp op, const std::string& motor, std::uint16_t index,
                                   double value, bool verify) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  r.param = index;
  r.value = value;
  r.verify = verify;
  return client.ask(r);
}

std::optional<ReplyView> ask_simple(Requester& client, core::AdminOp op, const std::string& motor) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  return client.ask(r);
}

constexpr int kDumpAttempts = 3;

int failed(const std::optional<ReplyView>& reply, Requester& client, std::ostream& err) {
  err << "robstridectl: " << (reply ? reply->message : client.unreachable_message()) << '\n';
  return reply ? kExitMotorError : kExitNoDaemon;
}

}  // namespace

namespace {

std::atomic<int> stop_signal{0};

extern "C" void on_stop_signal(int signal_number) { stop_signal.store(signal_number); }

// SIGINT and SIGTERM end a move (through its disable) or a recording, not the process; restored afterwards.
class StopSignals {
 public:
  StopSignals() {
    stop_signal.store(0);
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Every way out of a move that enabled the motor goes through here.
int end_move(DaemonClient& client, const std::string& motor, const std::string& why, int code, std::ostream& err) {
  err << fmt::format("robstridectl: move {}: {}; disabling {}\n", motor, why, motor);
  const auto disabled = ask_simple(client, core::AdminOp::disable, motor);
  if (!disabled || !disabled->ok()) {
    err << "robstridectl: the disable failed too: " << (disabled ? disabled->message : client.unreachable_message())
        << "; the motor's own canTimeout stops it if the daemon is gone\n";
    return code;
  }
  err << "robstridectl: " << disabled->message << '\n';
  return code;
}

}  // namespace

int run_move(DaemonClient& client, const MoveOptions& o, std::ostream& out, std::ostream& err) {
  if (!client.can_command()) {
    err << fmt::format("robstridectl: move: {}; use a controller or operator identity\n", client.command_refusal());
    return kExitUsage;
  }
  const auto mode = core::control_mode_named(o.mode);
  if (!mode) {
    err << fmt::format("robstridectl: move --mode {}: use {}\n", o.mode, control_mode_choices());
    return kExitUsage;
  }
  const std::pair<const char*, double> values[] = {
      {"--position", o.position},
      {"--velocity", o.velocity},
      {"--kp", o.kp},
      {"--kd", o.kd},
      {"--torque", o.torque},
      {"--current", o.current},
      {"--velocity-limit", o.velocity_limit},
      {"--current-limit", o.current_limit},
      {"--acceleration", o.acceleration},
  };
  for (const auto& [flag, value] : values) {
    if (!std::isfinite(value)) {
      err << fmt::format("robstridectl: move {} {}: not a finite number; nothing was sent\n", flag, value);
      return kExitUsage;
    }
  }
  std::string motor = o.motor;
  dds::msg::MotorSetpoint s{};
  dds::set_text(s.motor, motor);
  s.mode = dds::wire::to_wire(*mode);
  s.position = static_cast<float>(o.position);
  s.velocity = static_cast<float>(o.velocity);
  s.kp = static_cast<float>(o.kp);
  s.kd = static_cast<float>(o.kd);
  s.torque = static_cast<float>(o.torque);
  s.current = static_cast<float>(o.current);
  s.velocity_limit = static_cast<float>(o.velocity_limit);
  s.current_limit = static_cast<float>(o.current_limit);
  s.acceleration = static_cast<float>(o.acceleration);
  const StopSignals signals;
  // The setpoint goes first, so the motor switches to its mode before it is enabled.
  client.send(s);
  const auto enabled = ask_simple(client, core::AdminOp::enable, motor);
  if (!enabled || !enabled->ok()) {
    return failed(enabled, client, err);
  }
  out << enabled->message << std::endl;  // whoever watches the move sees it begin
  const auto start = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate_hz));
  const auto daemon_silence = std::chrono::duration<double>(std::max(1.0, 20.0 / o.rate_hz));
  auto next = start;
  auto last_state = start;
  std::optional<MotorView> last;
  std::optional<std::uint64_t> clamped_at_start;
  bool clamp_said = false;
  while (Clock::now() - start < std::chrono::duration<double>(o.duration_s)) {
    if (const int signal_number = stop_signal.load(); signal_number != 0) {
      return end_move(client, motor, fmt::format("interrupted ({})", signal_number == SIGINT ? "SIGINT" : "SIGTERM"),
                      kExitInterrupted, err);
    }
    if (const auto refusal = client.take_own_refusal()) {
      return end_move(client, motor, "the daemon refused a setpoint: " + *refusal, kExitMotorError, err);
    }
    client.send(s);
    if (client.take_state([&](const BusView& bus) {
          for (const auto& m : bus.motors) {
            if (m.name == motor || robstride::client::where(m) == motor) {
              last = m;
            }
          }
        }) > 0) {
      last_state = Clock::now();
      // Each setpoint sent is a fresh one: a count that grows means the daemon clamps them.
      clamped_at_start = clamped_at_start.value_or(last ? last->clamped_setpoints : 0);
      if (!clamp_said && last && last->clamped_setpoints > *clamped_at_start) {
        clamp_said = true;
        err << fmt::format(
                   "robstridectl: note: the daemon clamps these setpoints into {}'s configured limits (limits: in "
                   "its configuration); the motor goes only as far as they allow\n",
                   last->name)
            << std::flush;
      }
    } else if (Clock::now() - last_state > daemon_silence) {
      return end_move(client, motor, "no state from the daemon for a while (has it stopped?)", kExitNoDaemon, err);
    }
    print_warnings(client, err);
    next += period;
    std::this_thread::sleep_until(next);
  }
  if (last) {
    out << fmt::format("{} after {:.3g} s of {}: {}, position {:.3f} rad, velocity {:.3f} rad/s, torque {:.3f} N·m\n",
                       last->name, o.duration_s, o.mode, lifecycle_name(last->lifecycle), last->position,
                       last->velocity, last->torque);
  }
  const auto disabled = ask_simple(client, core::AdminOp::disable, motor);
  if (!disabled || !disabled->ok()) {
    return failed(disabled, client, err);
  }
  out << disabled->message << '\n';
  return kExitOk;
}

int run_record(DaemonClient& client, const std::vector<std::string>& motors, const std::string& file, double duration_s,
               std::ostream& out, std::ostream& err) {
  const auto buses = client.buses();
  if (buses.empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  std::vector<std::string> known;
  for (const auto& bus : buses) {
    for (const auto& m : bus.motors) {
      known.push_back(m.name);
    }
  }
  for (const auto& name : motors) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      err << fmt::format("robstridectl: record: unknown motor '{}'; the daemon has: {}\n", name,
                         fmt::join(known, ", "));
      return kExitMotorError;
    }
  }
  const bool to_stdout = file == "-";  // as with other tools: "-" is standard output
  std::ofstream file_out;
  if (!to_stdout) {
    file_out.open(file);
    if (!file_out) {
      err << fmt::format("robstridectl: cannot write {}; check the directory and permissions\n", file);
      return kExitUsage;
    }
  }
  std::ostream& csv = to_stdout ? out : file_out;
  csv << "wall_time_s,bus,motor,id,state,mode,position,velocity,torque,temperature,feedback_age_us\n";
  std::size_t rows = 0;
  const auto start = Clock::now();
  const StopSignals signals;  // Ctrl-C ends the recording, with every row taken so far on disk
  while (Clock::now() - start < std::chrono::duration<double>(duration_s) && stop_signal.load() == 0) {
    const std::size_t before = rows;
    client.take_state([&](const BusView& bus) {
      for (const auto& m : bus.motors) {
        const bool wanted = motors.empty() || std::find(motors.begin(), motors.end(), m.name) != motors.end();
        if (wanted) {
          csv << fmt::format("{:.6f},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.2f},{}\n",
                             static_cast<double>(bus.wall_ns) * 1e-9, m.bus, m.name, m.id, lifecycle_name(m.lifecycle),
                             mode_name(m.mode), m.position, m.velocity, m.torque, m.temperature,
                             m.feedback_age_ns < 0 ? -1 : m.feedback_age_ns / 1000);
          ++rows;
        }
      }
    });
    if (rows != before) {
      csv.flush();  // a recording killed or cut off keeps what it took: nothing waits in a buffer
    }
    print_warnings(client, err);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (const int signal_number = stop_signal.load(); signal_number != 0) {
    (to_stdout ? err : out) << fmt::format("{} rows written to {}; interrupted ({})\n", rows,
                                           to_stdout ? "standard output" : file,
                                           signal_number == SIGINT ? "SIGINT" : "SIGTERM");
    return kExitInterrupted;
  }
  if (rows == 0) {
    err << "robstridectl: no state recorded: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  (to_stdout ? err : out) << fmt::format("{} rows written to {}\n", rows, to_stdout ? "standard output" : file);
  return kExitOk;
}

namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday,
                     utc.tm_hour, utc.tm_min, utc.tm_sec);
}

std::string text_of(const YAML::Node& root, const char* key) {
  const YAML::Node node = root[key];
  return node && node.IsScalar() ? node.as<std::string>() : std::string();
}

}  // namespace

int run_param_dump(Requester& client, const std::string& motor, const std::string& file, std::ostream& out,
                   std::ostream& err) {
  // A slow or busy bus loses single answers: each read is asked up to kDumpAttempts times before
  // the dump leaves it out, so one lost answer does not cost the whole dump.
  const auto ask_again = [&client, &err, &motor](const char* what,
                                                 const std::function<std::optional<ReplyView>()>& ask) {
    std::optional<ReplyView> reply;
    for (int attempt = 1; attempt <= kDumpAttempts; ++attempt) {
      reply = ask();
      if (reply && reply->status != core::AdminStatus::timeout) {
        break;
      }
      if (attempt < kDumpAttempts) {
        err << fmt::format("robstridectl: {} of {}: {}; asking again ({} of {})\n", what, motor,
                           reply ? reply->message : client.unreachable_message(), attempt + 1, kDumpAttempts);
      }
    }
    return reply;
  };
  const auto version = ask_again("version", [&] { return ask_simple(client, core::AdminOp::version, motor); });
  if (!version) {
    return failed(version, client, err);
  }
  // A motor on the MIT protocol has no version query: its dump says so and goes on.
  const bool no_version =
      version->status == core::AdminStatus::rejected && version->message.find("MIT protocol") != std::string::npos;
  if (!no_version && !version->ok() && version->status != core::AdminStatus::timeout) {
    return failed(version, client, err);
  }
  std::map<std::string, std::string> left_out;  // parameter: why
  std::string firmware;
  if (no_version) {
    firmware = "unknown (MIT protocol)";
  } else if (version->ok()) {
    firmware =
        fmt::format("{}.{}.{}.{}", version->version[0], version->version[1], version->version[2], version->version[3]);
  } else {
    firmware = fmt::format("unknown (no answer in {} attempts)", kDumpAttempts);
    left_out["firmware"] = version->message;
  }
  const MotorIdentity who = client.identify(motor).value_or(MotorIdentity{motor, motor, 0, ""});
  YAML::Emitter yaml;
  yaml.SetFloatPrecision(7);  // what a 32-bit float holds, so 0.17 reads 0.17
  yaml << YAML::Comment(fmt::format("robstridectl param dump {}: restore with robstridectl param load", motor));
  // Where it came from, so that a load can tell a dump of another motor or model.
  yaml << YAML::BeginMap << YAML::Key << "motor" << YAML::Value << who.name << YAML::Key << "where" << YAML::Value
       << who.where << YAML::Key << "model" << YAML::Value << who.model << YAML::Key << "firmware" << YAML::Value
       << firmware << YAML::Key << "date" << YAML::Value << utc_now() << YAML::Key << "robstridectl" << YAML::Value
       << std::string(robstride::kVersion) << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  std::size_t written = 0;
  for (const auto& p : rp::parameter_table()) {
    if (!in_backup(p)) {
      continue;
    }
    const std::string name(p.name);
    const auto reply =
        ask_again(name.c_str(), [&] { return ask_param(client, core::AdminOp::read_param, motor, p.index, 0, false); });
    if (!reply) {
      return failed(reply, client, err);  // the daemon itself went away: nothing more will answer
    }
    if (reply->status == core::AdminStatus::timeout) {
      left_out[name] = reply->message;
      continue;
    }
    if (!reply->ok()) {
      err << fmt::format("robstridectl: {} skipped: {}\n", p.name, reply->message);  // e.g. a CyberGear-only one
      continue;
    }
    // Every parameter is at most a 32-bit float on the wire: print it at that precision.
    yaml << YAML::Key << name << YAML::Value << static_cast<float>(reply->value);
    ++written;
  }
  yaml << YAML::EndMap;
  if (!left_out.empty()) {
    // In the file too, so that whoever loads it later knows it is not the whole motor.
    yaml << YAML::Key << "not_read" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, why] : left_out) {
      yaml << YAML::Key << name << YAML::Value << why;
    }
    yaml << YAML::EndMap;
  }
  yaml << YAML::EndMap;
  if (file.empty()) {
    out << yaml.c_str() << '\n';
  } else {
    std::ofstream f(file);
    if (!(f << yaml.c_str() << '\n')) {
      err << fmt::format("robstridectl: cannot write {}; check the directory and permissions\n", file);
      return kExitUsage;
    }
    out << fmt::format("{} parameters of {} ({}, {}) written to {}\n", written, who.name, who.where, who.model, file);
  }
  if (left_out.empty()) {
    return kExitOk;
  }
  std::vector<std::string> names;
  names.reserve(left_out.size());
  for (const auto& entry : left_out) {
    names.push_back(entry.first);
  }
  err << fmt::format(
      "robstridectl: param dump {}: incomplete: no answer for {} in {} attempts each; the dump lists them under "
      "not_read. Check the bus (robstridectl diagnostics) and dump again\n",
      motor, fmt::join(names, ", "), kDumpAttempts);
  return kExitMotorError;
}

int run_param_load(Requester& client, const std::string& motor, const std::string& file, bool store, bool force,
                   std::ostream& out, std::ostream& err) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    err << fmt::format("robstridectl: {}: {}\n", file, e.what());
    return kExitUsage;
  }
  const YAML::Node params = root["params"];
  if (!params || !params.IsMap()) {
    err << fmt::format("robstridectl: {}: expected a 'params' mapping (as param dump writes)\n", file);
    return kExitUsage;
  }
  // A dump of another model carries gains and offsets tuned for other hardware.
  const std::string dumped_model = text_of(root, "model");
  const std::string dumped_motor = text_of(root, "motor");
  const std::string dumped_where = text_of(root, "where");
  const auto target = client.identify(motor);
  if (!target) {
    return failed(ask_simple(client, core::AdminOp::version, motor), client, err);  // says unknown or unreachable
  }
  if (dumped_model.empty()) {
    err << fmt::format("robstridectl: note: {} records no model (an older dump); loading it as {} ({})\n", file,
                       target->model, target->where);
  } else if (!target->model.empty() && dumped_model != target->model) {
    if (!force) {
      err << fmt::format(
          "robstridectl: {} is a dump of an {} ({} at {}); {} is an {}: gains and offsets do not carry over between "
          "models; nothing was written (--force loads it anyway)\n",
          file, dumped_model, dumped_motor, dumped_where, target->name, target->model);
      return kExitUsage;
    }
    err << fmt::format("robstridectl: warning: loading a dump of an {} into {}, an {} (--force)\n", dumped_model,
                       target->name, target->model);
  }
  if (!dumped_motor.empty() && dumped_motor != target->name) {
    err << fmt::format("robstridectl: note: {} was dumped from {} ({}); loading it into {} ({})\n", file, dumped_motor,
                       dumped_where, target->name, target->where);
  }
  // Check the whole file before writing anything.
  std::vector<std::pair<const rp::ParamInfo*, double>> writes;
  for (const auto& entry : params) {
    const auto name = entry.first.as<std::string>();
    const rp::ParamInfo* info = rp::find_parameter(std::string_view(name));
    if (info == nullptr || !in_backup(*info)) {
      err << fmt::format("robstridectl: {}: '{}' is not a parameter a backup can restore; nothing was written\n", file,
                         name);
      return kExitUsage;
    }
    try {
      writes.emplace_back(info, entry.second.as<double>());
    } catch (const YAML::Exception&) {
      err << fmt::format("robstridectl: {}: {} must be a number; nothing was written\n", file, name);
      return kExitUsage;
    }
  }
  for (const auto& [info, value] : writes) {
    const auto reply = ask_param(client, core::AdminOp::write_param, motor, info->index, value, true);
    if (!reply || !reply->ok()) {
      return failed(reply, client, err);
    }
  }
  out << fmt::format("{} parameters of {} written and read back from {}\n", writes.size(), motor, file);
  if (store) {
    const auto saved = ask_simple(client, core::AdminOp::save, motor);
    if (!saved || !saved->ok()) {
      return failed(saved, client, err);
    }
    out << saved->message << '\n';
  }
  return kExitOk;
}

}  // namespace robstridectl
