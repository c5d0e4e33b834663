// SPDX-License-Identifier: Apache-2.0
#include "compat_commands.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <numbers>
#include <ostream>
#include <thread>

#include "bringup_commands.hpp"
#include "client_types.hpp"
#include "direct_ops.hpp"
#include "direct_requester.hpp"
#include "exit_codes.hpp"
#include "robstride/can/bus_lock.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstridectl {

namespace rp = robstride::protocol;
namespace core = robstride::core;
namespace can = robstride::can;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> interrupted{false};

extern "C" void on_interrupt(int /*signal*/) { interrupted.store(true); }

// Who carries out a command on `target.channel`, and how it names the motor there.
using Body =
    std::function<int(Requester& requester, const std::string& motor, DaemonClient* daemon, DirectRequester* direct)>;

bool check_target(const CompatTarget& t, std::ostream& err) {
  if (t.vendor != "robstride") {
    err << fmt::format("robstridectl: --vendor {}: robstridectl speaks RobStride (and CyberGear): --vendor robstride\n",
                       t.vendor);
    return false;
  }
  if (t.motor_id < 1 || t.motor_id > 127) {
    err << fmt::format("robstridectl: --motor-id {}: RobStride ids are 1..127 (robstridectl scan finds them)\n",
                       t.motor_id);
    return false;
  }
  if (!rp::model_named(t.model)) {
    err << fmt::format("robstridectl: unknown --model '{}'; one of {}\n", t.model, rp::model_name_list());
    return false;
  }
  return true;
}

// Through the daemon when robstrided owns the channel; straight on the bus when nobody does.
int route(const CompatTarget& t, const DaemonOptions& daemon, std::ostream& err, const Body& body) {
  if (const auto owner = can::BusLock::owner(t.channel); owner && owner->program == "robstrided") {
    DaemonClient client(daemon.domain, daemon.prefix, daemon.timeout_s, daemon.identity ? &*daemon.identity : nullptr,
                        "robstridectl");
    const auto bus = client.bus_on_interface(t.channel);
    if (!bus) {
      err << fmt::format("robstridectl: robstrided (PID {}) owns {}, but {}\n", owner->pid, t.channel,
                         client.unreachable_message());
      return kExitNoDaemon;
    }
    const std::string motor = fmt::format("{}:{}", *bus, t.motor_id);
    // The daemon scales and limits by its configuration's model: a different --model means one of
    // them is wrong, and the limits checked here would not be the ones applied.
    const std::string model(rp::model_name(rp::model_named(t.model).value_or(rp::Model::rs00)));
    if (const auto who = client.identify(motor); t.model_given && who && who->model != model) {
      err << fmt::format(
          "robstridectl: --model {}, but robstrided drives {} ({}) as an {} (its configuration); pass --model {} or "
          "fix the configuration; nothing was sent\n",
          t.model, motor, who->name, who->model, who->model);
      return kExitUsage;
    }
    const int code = body(client, motor, &client, nullptr);
    print_warnings(client, err);
    return code;
  }
  const DirectOptions direct{t.channel, t.model, t.feedback_id, t.reply_timeout_ms};
  return with_direct_requester(direct, err, [&](DirectRequester& requester) {
    return body(requester, std::to_string(t.motor_id), nullptr, &requester);
  });
}

const rp::ParamInfo* find_param_id(const std::string& text, const std::string& type, std::ostream& err) {
  const rp::ParamInfo* info = nullptr;
  try {
    std::size_t used = 0;
    const unsigned long index = std::stoul(text, &used, 0);
    info = used == text.size() && index <= 0xFFFF ? rp::find_parameter(static_cast<std::uint16_t>(index)) : nullptr;
  } catch (const std::exception&) {
    info = rp::find_parameter(std::string_view(text));
  }
  if (info == nullptr) {
    err << fmt::format("robstridectl: --param-id {}: not in the parameter table (robstridectl param list)\n", text);
    return nullptr;
  }
  if (!type.empty() && type != rp::param_type_name(info->type)) {
    err << fmt::format("robstridectl: --type {} disagrees with the table: {} (0x{:04X}) is {}\n", type, info->name,
                       info->index, rp::param_type_name(info->type));
    return nullptr;
  }
  return info;
}

void print_feedback(const DirectOps& ops, std::ostream& out) {
  const auto& f = ops.last_feedback();
  if (!f) {
    return;
  }
  static constexpr std::string_view kModes[] = {"reset", "calibration", "run"};
  out << fmt::format(
      "motor {}: {}, position {:.4f} rad, velocity {:.4f} rad/s, torque {:.3f} N·m, temperature {:.1f} °C, "
      "faults {}\n",
      ops.target().id, kModes[static_cast<int>(f->mode)], f->position, f->velocity, f->torque, f->temperature,
      f->faults == 0 ? std::string("-") : fmt::format("0x{:02X}", f->faults));
}

int report_result(const core::AdminResult& r, const DirectOps& ops, std::ostream& out, std::ostream& err) {
  const std::string text = core::describe(r, fmt::format("motor {}", ops.target().id));
  if (r.status != core::AdminStatus::ok) {
    err << "robstridectl: " << text << '\n';
    return kExitMotorError;
  }
  out << text << '\n';
  return kExitOk;
}

// Sleeps `dt` unless Ctrl-C came; false when it did.
bool pause(std::chrono::milliseconds dt) {
  const auto until = Clock::now() + dt;
  while (Clock::now() < until) {
    if (interrupted.load()) {
      return false;
    }
    std::this_thread::sleep_for(std::min<Clock::duration>(until - Clock::now(), std::chrono::milliseconds(5)));
  }
  return !interrupted.load();
}

int motor_silent(DirectOps& ops, std::ostream& err) {
  err << fmt::format("robstridectl: motor {} stopped answering; stopping it\n", ops.target().id);
  ops.stop();
  return kExitMotorError;
}

int stop_after_interrupt(DirectOps& ops, std::ostream& out, std::ostream& err) {
  out << "interrupted: stopping the motor\n";
  report_result(ops.stop(), ops, out, err);
  return kExitMotorError;
}

// pos-vel: CSP with limit_spd written before loc_ref; streams the target until the motor is
// there (or the time a move at vlim needs has passed twice), then leaves it holding the target.
int direct_pos_vel(DirectOps& ops, const CompatRunOptions& o, std::ostream& out, std::ostream& err) {
  auto r = ops.set_mode(core::ControlMode::position);
  if (r.status != core::AdminStatus::ok) {
    return report_result(r, ops, out, err);
  }
  r = ops.write_param(rp::param_index::limit_spd, o.vlim, true, false);
  if (r.status != core::AdminStatus::ok) {
    return report_result(r, ops, out, err);
  }
  if (o.loc_kp_given) {
    r = ops.write_param(rp::param_index::loc_kp, o.loc_kp, true, false);
    if (r.status != core::AdminStatus::ok) {
      return report_result(r, ops, out, err);
    }
  }
  // The measured position first, so that enabling moves nothing until the target is sent.
  const double start = ops.last_feedback() ? ops.last_feedback()->position : 0.0;
  if (!ops.set_reference(rp::param_index::loc_ref, start)) {
    return motor_silent(ops, err);
  }
  r = ops.enable();
  if (r.status != core::AdminStatus::ok) {
    return report_result(r, ops, out, err);
  }
  const auto dt = std::chrono::milliseconds(o.dt_ms);
  const auto budget = std::chrono::duration<double>(2.0 * std::fabs(o.pos - start) / o.vlim + 1.0);
  const auto began = Clock::now();
  int sent = 0;
  while (true) {
    if (!ops.set_reference(rp::param_index::loc_ref, o.pos)) {
      return motor_silent(ops, err);
    }
    ++sent;
    if (sent <= o.loop) {
      print_feedback(ops, out);
    }
    const bool arrived = std::fabs(ops.last_feedback()->position - o.pos) < 0.02;
    if ((sent >= o.loop && arrived) || Clock::now() - began > budget) {
      break;
    }
    if (!pause(dt)) {
      return stop_after_interrupt(ops, out, err);
    }
  }
  print_feedback(ops, out);
  const bool arrived = std::fabs(ops.last_feedback()->position - o.pos) < 0.02;
  out << fmt::format("motor {} {} {:.4f} rad; left enabled, holding it in position mode (--mode disable stops it)\n",
                     ops.target().id, arrived ? "at" : "still moving to", o.pos);
  return arrived ? kExitOk : kExitMotorError;
}

// mit and vel: a bounded test, --loop frames --dt-ms apart, then the motor is stopped.
int direct_stream(DirectOps& ops, const CompatRunOptions& o, std::ostream& out, std::ostream& err) {
  const bool mit = o.mode == "mit";
  auto r = ops.set_mode(mit ? core::ControlMode::mit : core::ControlMode::velocity);
  if (r.status != core::AdminStatus::ok) {
    return report_result(r, ops, out, err);
  }
  if (!mit) {
    if (!ops.set_reference(rp::param_index::spd_ref, 0)) {  // enabling must not move it yet
      return motor_silent(ops, err);
    }
  }
  r = ops.enable();
  if (r.status != core::AdminStatus::ok) {
    return report_result(r, ops, out, err);
  }
  for (int i = 0; i < o.loop; ++i) {
    const bool answered = mit ? ops.mit(static_cast<float>(o.pos), static_cast<float>(o.vel), static_cast<float>(o.kp),
                                        static_cast<float>(o.kd), static_cast<float>(o.tau))
                              : ops.set_reference(rp::param_index::spd_ref, o.vel);
    if (!answered) {
      return motor_silent(ops, err);
    }
    print_feedback(ops, out);
    if (i + 1 < o.loop && !pause(std::chrono::milliseconds(o.dt_ms))) {
      return stop_after_interrupt(ops, out, err);
    }
  }
  if (!mit) {
    ops.set_reference(rp::param_index::spd_ref, 0);
  }
  r = ops.stop();
  out << fmt::format("motor {}: {} test over after {} frame(s); stopped\n", ops.target().id, o.mode, o.loop);
  return report_result(r, ops, out, err);
}

int direct_run(DirectRequester& requester, const CompatRunOptions& o, std::ostream& out, std::ostream& err) {
  DirectOps ops(requester.link(), DirectTarget{static_cast<std::uint8_t>(o.target.motor_id), requester.host_id()});
  if (o.mode == "enable") {
    for (int i = 0; i < o.loop; ++i) {
      const auto r = ops.enable();  // enabling an enabled motor changes nothing and answers its state
      if (r.status != core::AdminStatus::ok) {
        return report_result(r, ops, out, err);
      }
      print_feedback(ops, out);
      if (i + 1 < o.loop && !pause(std::chrono::milliseconds(o.dt_ms))) {
        return stop_after_interrupt(ops, out, err);
      }
    }
    return kExitOk;
  }
  if (o.mode == "disable") {
    const auto r = ops.stop();
    print_feedback(ops, out);
    return report_result(r, ops, out, err);
  }
  if (o.mode == "set-zero") {
    const auto r = ops.zero(o.store != 0);
    print_feedback(ops, out);
    return report_result(r, ops, out, err);
  }
  if (o.mode == "save") {
    return report_result(ops.save(), ops, out, err);
  }
  if (o.mode == "pos-vel") {
    return direct_pos_vel(ops, o, out, err);
  }
  return direct_stream(ops, o, out, err);
}

int daemon_run(DaemonClient& client, const std::string& motor, const CompatRunOptions& o, const DaemonOptions& d,
               std::ostream& out, std::ostream& err) {
  if (o.mode == "enable" || o.mode == "disable" || o.mode == "save") {
    const int code = run_motor_op(client, d, o.mode, {motor}, out, err);
    return code == kExitOk && o.mode == "enable" ? run_status(client, d, {motor}, out, err) : code;
  }
  if (o.mode == "set-zero") {
    return run_zero(client, motor, true, o.store != 0, out, err);
  }
  if (o.mode == "pos-vel" && o.loc_kp_given) {
    ParamSetOptions kp{motor, "loc_kp", o.loc_kp, "", true, false};
    if (const int code = run_param_set(client, kp, out, err); code != kExitOk) {
      return code;
    }
  }
  MoveOptions move;
  move.motor = motor;
  move.duration_s = o.loop * o.dt_ms / 1000.0;
  if (o.mode == "pos-vel") {
    double from = 0;
    for (const auto& bus : client.buses()) {
      for (const auto& m : bus.motors) {
        from = fmt::format("{}:{}", m.bus, m.id) == motor ? m.position : from;
      }
    }
    move.mode = "position";
    move.position = o.pos;
    move.velocity_limit = o.vlim;
    move.duration_s += 2.0 * std::fabs(o.pos - from) / o.vlim + 0.5;
  } else if (o.mode == "mit") {
    move.mode = "mit";
    move.position = o.pos;
    move.velocity = o.vel;
    move.kp = o.kp;
    move.kd = o.kd;
    move.torque = o.tau;
  } else {
    move.mode = "velocity";
    move.velocity = o.vel;
  }
  move.rate_hz = std::clamp(1000.0 / o.dt_ms, 10.0, 1000.0);
  const int code = run_move(client, move, out, err);
  if (code == kExitOk && o.mode == "pos-vel") {
    out << "pos-vel: disabled at the end: through robstrided a motor holds only while a client streams setpoints "
           "(its command watchdog); with no daemon on the bus, run leaves it holding\n";
  }
  return code;
}

}  // namespace

int run_compat_read_param(const CompatParamOptions& o, const DaemonOptions& daemon, std::ostream& out,
                          std::ostream& err) {
  if (!check_target(o.target, err)) {
    return kExitUsage;
  }
  const rp::ParamInfo* info = find_param_id(o.param_id, o.type, err);
  if (info == nullptr) {
    return kExitUsage;
  }
  return route(o.target, daemon, err,
               [&](Requester& requester, const std::string& motor, DaemonClient*, DirectRequester*) {
                 return run_param_get(requester, daemon, motor, std::string(info->name), out, err);
               });
}

int run_compat_write_param(const CompatParamOptions& o, const DaemonOptions& daemon, std::ostream& out,
                           std::ostream& err) {
  if (!check_target(o.target, err)) {
    return kExitUsage;
  }
  const rp::ParamInfo* info = find_param_id(o.param_id, o.type, err);
  if (info == nullptr) {
    return kExitUsage;
  }
  return route(
      o.target, daemon, err, [&](Requester& requester, const std::string& motor, DaemonClient*, DirectRequester*) {
        const ParamSetOptions set{motor, std::string(info->name), o.value, o.type, o.verify != 0, o.store != 0};
        return run_param_set(requester, set, out, err);
      });
}

int run_compat_scan(const CompatTarget& target, const ScanOptions& scan, const DaemonOptions& daemon, std::ostream& out,
                    std::ostream& err) {
  if (target.vendor != "robstride" && target.vendor != "all") {
    err << fmt::format("robstridectl: --vendor {}: robstridectl scans RobStride (and CyberGear) motors\n",
                       target.vendor);
    return kExitUsage;
  }
  return route(target, daemon, err,
               [&](Requester& requester, const std::string& motor, DaemonClient*, DirectRequester*) {
                 ScanOptions on_bus = scan;
                 on_bus.bus = motor.substr(0, motor.rfind(':') == std::string::npos ? 0 : motor.rfind(':'));
                 if (on_bus.bus.empty()) {
                   on_bus.bus = target.channel;
                 }
                 return run_scan(requester, daemon, on_bus, out, err);
               });
}

int run_compat_run(const CompatRunOptions& o, const DaemonOptions& daemon, std::ostream& out, std::ostream& err) {
  static constexpr std::string_view kModes[] = {"enable", "disable", "set-zero", "save", "pos-vel", "mit", "vel"};
  if (std::find(std::begin(kModes), std::end(kModes), o.mode) == std::end(kModes)) {
    err << fmt::format("robstridectl: run --mode {}: use enable, disable, set-zero, save, pos-vel, mit or vel\n",
                       o.mode);
    return kExitUsage;
  }
  if (!check_target(o.target, err)) {
    return kExitUsage;
  }
  if (o.mode == "set-zero" && o.zero_exp != 1) {
    err << "robstridectl: run --mode set-zero: nothing sent. Zeroing moves the joint's reference: a motor in a "
           "position loop jumps to its new zero. Put the joint at its mechanical zero, then add --zero-exp 1 "
           "(and --store 1 to keep it after a power cycle)\n";
    return kExitUsage;
  }
  if (o.loop < 1 || o.dt_ms < 1) {
    err << fmt::format("robstridectl: --loop {} --dt-ms {}: both must be at least 1\n", o.loop, o.dt_ms);
    return kExitUsage;
  }
  const double velocity_max = rp::model_spec(*rp::model_named(o.target.model)).ranges.velocity_max;
  if (o.mode == "pos-vel" &&
      (!std::isfinite(o.pos) || std::fabs(o.pos) > 4 * std::numbers::pi || !(o.vlim > 0) || o.vlim > velocity_max)) {
    err << fmt::format(
        "robstridectl: pos-vel --pos {} --vlim {}: the target must be within ±4π rad and the speed limit in "
        "(0, {}] rad/s for {}\n",
        o.pos, o.vlim, velocity_max, o.target.model);
    return kExitUsage;
  }
  const bool mit_finite = std::isfinite(o.pos) && std::isfinite(o.vel) && std::isfinite(o.kp) && std::isfinite(o.kd) &&
                          std::isfinite(o.tau);
  if (o.mode == "mit" && !mit_finite) {
    err << "robstridectl: mit --pos --vel --kp --kd --tau: every value must be a finite number; nothing sent\n";
    return kExitUsage;
  }
  if (o.mode == "vel" && (!std::isfinite(o.vel) || std::fabs(o.vel) > velocity_max)) {
    err << fmt::format("robstridectl: vel --vel {}: must be within ±{} rad/s for {}\n", o.vel, velocity_max,
                       o.target.model);
    return kExitUsage;
  }
  return route(o.target, daemon, err,
               [&](Requester&, const std::string& motor, DaemonClient* client, DirectRequester* direct) {
                 if (client != nullptr) {
                   // Ctrl-C ends the tool; the daemon's command timeout then takes the motor.
                   return daemon_run(*client, motor, o, daemon, out, err);
                 }
                 // Directly, nobody else would stop the motor: Ctrl-C must reach the loop.
                 interrupted.store(false);
                 if (std::signal(SIGINT, on_interrupt) == SIG_ERR) {
                   err << "robstridectl: cannot catch Ctrl-C, so it could not stop the motor; not starting\n";
                   return kExitUsage;
                 }
                 return direct_run(*direct, o, out, err);
               });
}

}  // namespace robstridectl
