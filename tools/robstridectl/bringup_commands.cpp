// SPDX-License-Identifier: Apache-2.0
#include "bringup_commands.hpp"

#include <fmt/format.h>

#include <cmath>
#include <csignal>

#include <chrono>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "exit_codes.hpp"
#include "mode_choices.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/param_backup/param_backup.hpp"
#include "stop_signals.hpp"

namespace robstridectl {

namespace dds = robstride::dds;
namespace core = robstride::core;
namespace param_backup = robstride::param_backup;
using Clock = std::chrono::steady_clock;

namespace {

std::optional<ReplyView> ask_simple(Requester& client, core::AdminOp op, const std::string& motor) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  return client.ask(r);
}

int failed(const std::optional<ReplyView>& reply, Requester& client, std::ostream& err) {
  err << "robstridectl: " << (reply ? reply->message : client.unreachable_message()) << '\n';
  return reply ? kExitMotorError : kExitNoDaemon;
}

}  // namespace

namespace {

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
    if (const int signal_number = stop_signal_received(); signal_number != 0) {
      return end_move(client, motor, fmt::format("interrupted ({})", stop_signal_name(signal_number)), kExitInterrupted,
                      err);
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
  while (Clock::now() - start < std::chrono::duration<double>(duration_s) && stop_signal_received() == 0) {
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
  if (const int signal_number = stop_signal_received(); signal_number != 0) {
    (to_stdout ? err : out) << fmt::format("{} rows written to {}; interrupted ({})\n", rows,
                                           to_stdout ? "standard output" : file, stop_signal_name(signal_number));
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

int exit_code(const param_backup::Failure& failure) {
  switch (failure.kind) {
    case param_backup::Failure::Kind::bad_file:
      return kExitUsage;
    case param_backup::Failure::Kind::unreachable:
      return kExitNoDaemon;
    case param_backup::Failure::Kind::motor:
      break;
  }
  return kExitMotorError;
}

int print_failure(const param_backup::Failure& failure, std::ostream& err) {
  err << "robstridectl: " << failure.message << '\n';
  return exit_code(failure);
}

param_backup::Notes notes_to(std::ostream& err) {
  return [&err](const std::string& note) { err << "robstridectl: " << note << '\n'; };
}

}  // namespace

int run_param_dump(Requester& client, const std::string& motor, const std::string& file, std::ostream& out,
                   std::ostream& err) {
  auto result = param_backup::dump(client, motor, notes_to(err));
  if (const auto* failure = std::get_if<param_backup::Failure>(&result)) {
    return print_failure(*failure, err);
  }
  const auto& dump = std::get<param_backup::Dump>(result);
  if (file.empty()) {
    out << dump.text;
  } else {
    std::ofstream f(file);
    if (!(f << dump.text)) {
      err << fmt::format("robstridectl: cannot write {}; check the directory and permissions\n", file);
      return kExitUsage;
    }
    out << fmt::format("{} parameters of {} ({}, {}) written to {}\n", dump.written, dump.motor.name, dump.motor.where,
                       dump.motor.model, file);
  }
  if (dump.not_read.empty()) {
    return kExitOk;
  }
  err << "robstridectl: " << param_backup::incomplete_message(motor, dump) << '\n';
  return kExitMotorError;
}

int run_param_load(Requester& client, const std::string& motor, const std::string& file, bool store, bool force,
                   std::ostream& out, std::ostream& err) {
  std::ifstream in(file);
  std::stringstream text;
  if (!in || !(text << in.rdbuf())) {
    err << fmt::format("robstridectl: cannot read {}; check the path and permissions\n", file);
    return kExitUsage;
  }
  auto planned = param_backup::plan_load(client, motor, text.str(), file, force, "--force", notes_to(err));
  if (const auto* failure = std::get_if<param_backup::Failure>(&planned)) {
    return print_failure(*failure, err);
  }
  const auto& plan = std::get<param_backup::LoadPlan>(planned);
  const auto loaded = param_backup::load(client, plan, store, {});
  if (loaded.failed) {
    return print_failure(*loaded.failed, err);
  }
  out << fmt::format("{} parameters of {} written and read back from {}\n", loaded.written, motor, file);
  if (store) {
    out << loaded.stored << '\n';
  }
  return kExitOk;
}

}  // namespace robstridectl
