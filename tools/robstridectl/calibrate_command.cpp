// SPDX-License-Identifier: Apache-2.0
#include "calibrate_command.hpp"

#include <fmt/format.h>

#include <ostream>

#include "daemon_commands.hpp"
#include "direct_ops.hpp"
#include "exit_codes.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/firmware.hpp"

namespace robstridectl {

namespace core = robstride::core;
namespace dds = robstride::dds;
namespace rp = robstride::protocol;

namespace {

std::optional<ReplyView> ask_param(Requester& client, core::AdminOp op, const std::string& motor, std::uint16_t index,
                                   double value = 0) {
  dds::msg::Request r{};
  r.op = dds::wire::to_wire(op);
  dds::set_text(r.motor, motor);
  r.param = index;
  r.value = value;
  r.verify = op == core::AdminOp::write_param;
  r.store = op == core::AdminOp::write_param;
  return client.ask(r);
}

void print_plan(const std::string& motor, bool direct, std::ostream& out) {
  out << fmt::format(
      "calibrate {0}: the encoder calibration of RobStride's manual, in three steps.\n"
      "  1. robstridectl calibrate {0} --confirm: checks that {0} is disabled, then writes iq_test = 1\n"
      "     (read back) and stores it to flash. Nothing moves.\n"
      "  2. You: take every load off {0} (nothing coupled to it, its rotor free to turn) and power-cycle\n"
      "     it. At boot it runs its long initialisation calibration and may turn; it reports mode\n"
      "     'calibration' and refuses enable meanwhile. A load on it makes the calibration fail.\n"
      "  3. robstridectl calibrate {0} --check: reads back what the calibration left: the faults\n"
      "     (uncalibrated, encoder), iq_test, zero_sta and mechPos.\n"
      "Cogging compensation: the cogging calibration itself runs in RobStride's MotorStudio (no CAN\n"
      "frame for it is documented); after it, robstridectl calibrate {0} --cogging on --confirm writes\n"
      "alveolous_open = 1 (read back, stored).\n"
      "Conditions: {0} disabled and unloaded, its power under your hand. Nothing was sent: add --confirm.\n",
      motor);
  if (direct) {
    out << fmt::format(
        "With --direct no daemon's state says whether {0} is disabled: --confirm and --check stop it first (a "
        "type-4 stop, no torque) and read its faults from the stop's status reply.\n",
        motor);
  }
}

// Disabled (or faulted, which a calibration may be for): else what stands in the way.
std::optional<std::string> not_ready(const std::optional<MotorView>& state) {
  if (!state) {
    return std::string("the daemon's state does not list it");
  }
  switch (state->lifecycle.value_or(core::Lifecycle::offline)) {
    case core::Lifecycle::disabled:
    case core::Lifecycle::fault:
      return std::nullopt;
    case core::Lifecycle::offline:
      return std::string("it is offline: it must answer to be calibrated");
    case core::Lifecycle::estop:
      return std::string("the e-stop is active; release it first (robstridectl estop --release)");
    default:
      return fmt::format("its state is {}: disable it first (robstridectl disable {})",
                         lifecycle_name(state->lifecycle), state->name);
  }
}

int write_switch(Requester& client, const std::string& motor, std::uint16_t index, double value, std::ostream& out,
                 std::ostream& err) {
  return report(ask_param(client, core::AdminOp::write_param, motor, index, value), client, out, err);
}

int check(Requester& client, const std::optional<MotorView>& state, const std::string& motor, std::ostream& out,
          std::ostream& err) {
  if (!state || state->lifecycle == core::Lifecycle::offline) {
    err << fmt::format("robstridectl: calibrate {} --check: {} is not answering; wait for it to boot and check again\n",
                       motor, motor);
    return kExitMotorError;
  }
  const auto bits = static_cast<std::uint8_t>(state->fault_bits);
  const bool uncalibrated = (bits & (rp::feedback_fault::uncalibrated | rp::feedback_fault::encoder)) != 0 ||
                            (state->fault_word & ((1U << 7) | (1U << 9))) != 0;
  double values[3] = {0, 0, 0};
  const std::uint16_t indices[3] = {rp::param_index::iq_test, rp::param_index::zero_sta, rp::param_index::mech_pos};
  for (int i = 0; i < 3; ++i) {
    const auto reply = ask_param(client, core::AdminOp::read_param, motor, indices[i]);
    if (!reply || !reply->ok()) {
      err << "robstridectl: " << (reply ? reply->message : client.unreachable_message()) << '\n';
      return reply ? kExitMotorError : kExitNoDaemon;
    }
    values[i] = reply->value;
  }
  out << fmt::format(
      "calibrate {} --check: faults: {}; iq_test = {}; zero_sta = {} ({}); mechPos = {:.4f} rad, "
      "the state's position {:.4f} rad\n",
      motor,
      bits == 0 && state->fault_word == 0 ? std::string("none") : rp::fault_names_any_model(bits, state->fault_word),
      values[0], values[1], values[1] == 1 ? "-π..π" : "0..2π", values[2], state->position);
  if (uncalibrated) {
    err << fmt::format(
        "robstridectl: calibrate {}: NOT calibrated: the motor reports its encoder uncalibrated. Take every load "
        "off it and power-cycle it again with iq_test = 1 (robstridectl calibrate {} --confirm)\n",
        motor, motor);
    return kExitMotorError;
  }
  out << fmt::format("calibrate {}: the encoder reads calibrated (no uncalibrated or encoder fault)", motor);
  if (values[0] == 1) {
    out << fmt::format(
        "; iq_test is still 1, so every boot calibrates again: robstridectl param set {} iq_test 0 --store "
        "to boot quickly",
        motor);
  }
  out << '\n';
  return kExitOk;
}

}  // namespace

int run_calibrate(Requester& client, const std::optional<MotorView>& state, const CalibrateOptions& options,
                  std::ostream& out, std::ostream& err) {
  const std::string& motor = options.motor;
  if (options.check) {
    return check(client, state, motor, out, err);
  }
  if (!options.cogging.empty() && options.cogging != "on" && options.cogging != "off") {
    err << fmt::format("robstridectl: calibrate --cogging: use on or off, not '{}'\n", options.cogging);
    return kExitUsage;
  }
  if (!options.confirm) {
    print_plan(motor, options.direct, out);
    return kExitUsage;
  }
  if (const auto why = not_ready(state)) {
    err << fmt::format("robstridectl: calibrate {}: refused, nothing was sent: {}\n", motor, *why);
    return kExitMotorError;
  }
  if (!options.cogging.empty()) {
    return write_switch(client, motor, rp::param_index::alveolous_open, options.cogging == "on" ? 1 : 0, out, err);
  }
  const int written = write_switch(client, motor, rp::param_index::iq_test, 1, out, err);
  if (written == kExitOk) {
    out << fmt::format(
        "calibrate {0}: next, take every load off {0} and power-cycle it; its boot calibration then runs. "
        "Afterwards: robstridectl calibrate {0} --check\n",
        motor);
  }
  return written;
}

int run_direct_calibrate(DirectRequester& bus, CalibrateOptions options, std::ostream& out, std::ostream& err) {
  options.direct = true;
  const auto id = DirectRequester::parse_motor_id(options.motor);
  if (!id) {
    err << "robstridectl: calibrate: " << bus.not_a_motor_id(options.motor) << '\n';
    return kExitUsage;
  }
  if (!options.confirm && !options.check) {
    return run_calibrate(bus, std::nullopt, options, out, err);
  }
  DirectOps ops(bus.link(), DirectTarget{*id, bus.host_id()});
  const auto stopped = ops.stop();
  const auto& feedback = ops.last_feedback();
  if (stopped.status != core::AdminStatus::ok || !feedback) {
    err << fmt::format("robstridectl: calibrate {}: {}; nothing else was sent\n", options.motor,
                       core::describe(stopped, fmt::format("{}:{}", bus.interface(), *id)));
    return kExitMotorError;
  }
  if (feedback->mode == rp::MotorMode::calibration) {
    err << fmt::format(
        "robstridectl: calibrate {}: the motor reports mode 'calibration': its boot calibration is still running. "
        "Wait until it reports another mode, then run the command again\n",
        options.motor);
    return kExitMotorError;
  }
  MotorView state;
  state.name = options.motor;
  state.lifecycle = feedback->faults != 0 ? core::Lifecycle::fault : core::Lifecycle::disabled;
  state.fault_bits = feedback->faults;
  state.position = feedback->position;
  out << fmt::format("calibrate {}: stopped it first (--direct: no daemon state to check)\n", options.motor);
  return run_calibrate(bus, state, options, out, err);
}

}  // namespace robstridectl
