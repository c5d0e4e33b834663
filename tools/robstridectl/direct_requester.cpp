// SPDX-License-Identifier: Apache-2.0
#include "direct_requester.hpp"

#include <fmt/format.h>

#include <ostream>
#include <stdexcept>
#include <vector>

#include "decode_command.hpp"
#include "direct_ops.hpp"
#include "exit_codes.hpp"
#include "robstride/can/open_port.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/core/param_policy.hpp"
#include "robstride/dds/wire.hpp"

namespace robstridectl {

namespace rp = robstride::protocol;
namespace core = robstride::core;
namespace can = robstride::can;
namespace dds = robstride::dds;

namespace {

ReplyView view_of(const core::AdminResult& r, const std::string& label, const std::string& interface,
                  const DirectLink& link) {
  ReplyView v;
  v.status = r.status;
  v.message = core::describe(r, label);
  if (r.status == core::AdminStatus::timeout) {
    v.message += fmt::format(
        " (waited {} ms each); is the motor powered, are its id and host id right? "
        "robstridectl --direct {} scan lists what answers",
        link.reply_timeout().count(), interface);
  }
  v.value = r.value;
  v.expected = r.expected;
  std::copy(r.version.parts.begin(), r.version.parts.end(), v.version.begin());
  v.probed = r.probed;
  v.to_probe = r.to_probe;
  for (std::size_t k = 0; k < r.found_count; ++k) {
    v.found.push_back(
        ReplyView::Found{r.found[k].id, r.found[k].host_id, r.found[k].uid, r.found[k].protocol == rp::Protocol::mit});
  }
  return v;
}

ReplyView refused(const std::string& text) {
  ReplyView v;
  v.status = core::AdminStatus::rejected;
  v.message = text;
  return v;
}

std::uint16_t param_of(const dds::msg::Request& r) {
  if (r.param != 0) {
    return r.param;
  }
  const rp::ParamInfo* info = rp::find_parameter(dds::text_of(r.param_name));
  return info != nullptr ? info->index : 0;
}

}  // namespace

robstride::Result<DirectBus, std::string> open_direct_bus(const std::string& interface) {
  auto lock = can::BusLock::acquire(interface, "robstridectl");
  if (!lock.ok()) {
    return lock.error() + "; robstridectl without --direct goes through the daemon";
  }
  auto port = can::open_port(interface, can::PortOptions{});
  if (!port.ok()) {
    return port.error().message;
  }
  return DirectBus{std::move(lock).value(), std::move(port).value()};
}

int with_direct_requester(const DirectOptions& options, std::ostream& err,
                          const std::function<int(DirectRequester&)>& body) {
  const auto model = rp::model_named(options.model);
  if (!model) {
    err << fmt::format("robstridectl: unknown --model '{}'; one of {}\n", options.model, rp::model_name_list());
    return kExitUsage;
  }
  std::uint8_t host_id = 0;
  try {
    host_id = parse_byte_value(options.host_id, "--host-id");
  } catch (const std::invalid_argument& e) {
    err << "robstridectl: " << e.what() << '\n';
    return kExitUsage;
  }
  auto bus = open_direct_bus(options.interface);
  if (!bus.ok()) {
    err << "robstridectl: " << bus.error() << '\n';
    return kExitNoDaemon;
  }
  const auto protocol = options.motor_protocol == "mit"       ? std::optional(rp::Protocol::mit)
                        : options.motor_protocol == "private" ? std::optional(rp::Protocol::private_can)
                                                              : std::nullopt;
  if (!protocol) {
    err << fmt::format("robstridectl: --motor-protocol '{}' is neither private nor mit\n", options.motor_protocol);
    return kExitUsage;
  }
  DirectLink link(*bus.value().port, rp::model_spec(*model), std::chrono::milliseconds(options.reply_timeout_ms),
                  DirectProtocol{*protocol, host_id});
  DirectRequester requester(link, options.interface, host_id, options.disable_owned_param_guard);
  return body(requester);
}

std::optional<std::uint8_t> DirectRequester::parse_motor_id(const std::string& motor) {
  const std::string id = motor.substr(motor.rfind(':') == std::string::npos ? 0 : motor.rfind(':') + 1);
  try {
    std::size_t used = 0;
    const unsigned long value = std::stoul(id, &used, 0);
    if (used == id.size() && value >= 1 && value <= 127) {
      return static_cast<std::uint8_t>(value);
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return std::nullopt;
}

std::string DirectRequester::not_a_motor_id(const std::string& motor) const {
  return fmt::format("direct mode names a motor by its CAN id (1..127) or {}:ID, not '{}'", interface_, motor);
}

std::string DirectRequester::unreachable_message() const {
  return fmt::format("the CAN interface {} did not take the frame; is it up (ip -details link show {})?", interface_,
                     interface_);
}

std::optional<ReplyView> DirectRequester::ask(dds::msg::Request r,
                                              const std::function<void(const ReplyView&)>& progress) {
  if (r.op == dds::wire::kOpEstop || r.op == dds::wire::kOpEstopRelease) {
    return refused(
        "the e-stop is the daemon's; on a bus you drive directly, stop a motor with "
        "robstridectl --direct IFACE stop ID");
  }
  const auto wire_op = dds::wire::admin_op(r.op);
  if (!wire_op) {
    return refused(fmt::format("op {} is not one robstridectl --direct knows; see robstridectl --help", r.op));
  }
  const core::AdminOp op = *wire_op;
  if (op == core::AdminOp::scan) {
    std::vector<std::uint8_t> hosts(r.host_ids._buffer, r.host_ids._buffer + r.host_ids._length);
    if (hosts.empty()) {
      hosts.push_back(host_id_);
    }
    const auto protocols = dds::wire::scan_protocols(r.scan_protocols);
    if (!protocols) {
      return refused(fmt::format("scan: scan_protocols {} is not 0 (both), 1 or 2", r.scan_protocols));
    }
    DirectOps ops(link_, DirectTarget{1, host_id_});
    const std::string& label = interface_;
    const auto result = ops.scan(r.scan_first, r.scan_last, hosts, *protocols, std::chrono::milliseconds(10),
                                 [&](const core::AdminResult& step) {
                                   if (progress) {
                                     progress(view_of(step, label, interface_, link_));
                                   }
                                 });
    return view_of(result, label, interface_, link_);
  }
  const std::string motor = std::string(dds::text_of(r.motor));
  const auto id = parse_motor_id(motor);
  if (!id) {
    return refused(fmt::format("{}: {}", core::admin_op_name(op), not_a_motor_id(motor)));
  }
  const std::string label = fmt::format("{}:{}", interface_, *id);
  DirectOps ops(link_, DirectTarget{*id, host_id_}, disable_owned_param_guard_);
  core::AdminRequest request;
  request.op = op;
  request.param = param_of(r);
  request.value = r.value;
  request.verify = r.verify;
  request.store = r.store;
  request.new_id = r.new_id;
  const auto mode = dds::wire::control_mode(r.mode);
  if (op == core::AdminOp::set_mode && !mode) {
    return refused(fmt::format("set-mode: mode {} is not 0..5 (mit, position, velocity, current, damp, hold)", r.mode));
  }
  request.mode = mode.value_or(core::ControlMode::damp);
  const auto protocol = dds::wire::motor_protocol(r.protocol);
  if (op == core::AdminOp::set_protocol && !protocol) {
    return refused(fmt::format("set-protocol: protocol {} is not 0 (private) or 2 (mit)", r.protocol));
  }
  request.protocol = protocol.value_or(rp::Protocol::private_can);
  const core::AdminResult result = op == core::AdminOp::set_mode ? ops.set_mode(request.mode) : ops.run(request);
  ReplyView view = view_of(result, label, interface_, link_);
  if (result.detail == core::AdminDetail::owned_by_daemon) {
    view.message += "; --disable-owned-param-guard writes it anyway, with nothing to stop a wrong value";
  }
  return view;
}

std::optional<MotorIdentity> DirectRequester::identify(const std::string& motor) {
  const auto id = parse_motor_id(motor);
  if (!id) {
    return std::nullopt;
  }
  return MotorIdentity{motor, fmt::format("{}:{}", interface_, *id), *id,
                       std::string(rp::model_name(link_.spec().model)), false};
}

}  // namespace robstridectl
