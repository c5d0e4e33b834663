// SPDX-License-Identifier: Apache-2.0
// Random sequences of what reaches a bus loop — client setpoints, parameter
// writes of every writable parameter with random values, other admin
// operations, reloads, forged and random frames from another node — against
// a simulated motor. The promise checked after every step: no frame the
// daemon sent commands the motor outside its envelope (docs/safety.md), and
// nothing crashes.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "envelope_check.hpp"
#include "fuzz_input.hpp"
#include "robstride/dds/command_check.hpp"
#include "robstride/protocol/parameters.hpp"
#include "sim_rig.hpp"

namespace rp = robstride::protocol;
namespace core = robstride::core;

namespace {

using fuzz::check_frame;
using fuzz::Input;
using fuzz::require;

core::MotorLimits narrow(const rp::Ranges& r, Input& in) {
  core::MotorLimits l;
  const auto fraction = [&in] { return (1 + in.byte()) / 256.0F; };
  l.position_max = r.position_max * fraction();
  l.position_min = -r.position_max * fraction();
  l.velocity = r.velocity_max * fraction();
  l.torque = r.torque_max * fraction();
  l.current = r.current_max * fraction();
  l.kp = r.kp_max * fraction();
  l.kd = r.kd_max * fraction();
  return l;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) {
    return 0;
  }
  Input in(data, size);
  auto motor = rig::motor("hip", 1, rp::Model::rs00);
  motor.limits = narrow(motor.spec.ranges, in);
  motor.mode = static_cast<core::ControlMode>(in.byte() % 4);
  rig::Rig rig({motor});
  require(rig.ready());
  static_cast<void>(rig.simple(core::AdminOp::enable, 0));
  const rp::Ranges ranges = motor.spec.ranges;
  core::MotorLimits limits = motor.limits;
  const auto table = rp::parameter_table();
  for (int step = 0; step < 48 && !in.empty(); ++step) {
    core::AdminRequest request;
    request.motor = 0;
    switch (in.byte() % 7) {
      case 0: {  // a client setpoint, through the DDS command check
        robstride::dds::msg::MotorSetpoint wire{};
        wire.mode = static_cast<std::uint8_t>(in.byte() % 6);
        for (float* f : {&wire.position, &wire.velocity, &wire.kp, &wire.kd, &wire.torque, &wire.current,
                         &wire.velocity_limit, &wire.current_limit, &wire.acceleration}) {
          *f = (in.byte() & 1) != 0 ? in.number() : 0.0F;
        }
        const auto checked = robstride::dds::check_setpoint(wire, static_cast<std::uint64_t>(step) + 1);
        if (checked.ok()) {
          rig.setpoint(0, checked.value());
        }
        break;
      }
      case 1:  // a parameter write of any parameter, any value
        request.op = core::AdminOp::write_param;
        request.param = table[in.byte() % table.size()].index;
        request.value = in.number();
        request.verify = (in.byte() & 1) != 0;
        static_cast<void>(rig.inbox->submit(request));
        break;
      case 2: {  // another admin operation
        static constexpr core::AdminOp kOps[] = {core::AdminOp::enable,      core::AdminOp::disable,
                                                 core::AdminOp::clear_fault, core::AdminOp::set_mode,
                                                 core::AdminOp::zero,        core::AdminOp::read_param};
        request.op = kOps[in.byte() % 6];
        request.mode = static_cast<core::ControlMode>(in.byte() % 6);
        request.param = table[in.byte() % table.size()].index;
        static_cast<void>(rig.inbox->submit(request));
        break;
      }
      case 3: {  // a reload with other limits inside the model's ranges
        request.op = core::AdminOp::set_limits;
        request.limits = narrow(ranges, in);
        request.command_timeout_ms = 20;
        request.damp_kd = std::min(1.0F, request.limits.kd);
        if (rig.inbox->submit(request)) {
          rig.run(rig::kMs);  // taken before any other slot; frames sent meanwhile met the old or new limits
          for (const auto& frame : rig.sniffed_requests()) {
            check_frame(
                frame,
                core::MotorLimits{std::min(limits.position_min, request.limits.position_min),
                                  std::max(limits.position_max, request.limits.position_max),
                                  std::max(limits.velocity, request.limits.velocity),
                                  std::max(limits.torque, request.limits.torque),
                                  std::max(limits.current, request.limits.current),
                                  std::max(limits.kp, request.limits.kp), std::max(limits.kd, request.limits.kd)},
                ranges);
          }
          limits = request.limits;
        }
        break;
      }
      case 4: {  // a forged reply from the motor's id, to this or another host
        rp::Feedback fb;
        fb.motor_id = 1;
        fb.host_id = (in.byte() & 1) != 0 ? 0xFD : in.byte();
        fb.mode = static_cast<rp::MotorMode>(in.byte() % 3);
        fb.faults = static_cast<std::uint8_t>(in.byte() & 0x3F);
        fb.position = std::clamp(in.number(), -12.0F, 12.0F);
        if (const auto frame = rp::encode(fb, ranges); frame.ok()) {
          static_cast<void>(rig.sniffer->send(frame.value()));
        }
        break;
      }
      case 5: {  // any extended frame
        rp::CanFrame f;
        f.id = (static_cast<std::uint32_t>(in.byte()) << 24 | static_cast<std::uint32_t>(in.byte()) << 16 |
                static_cast<std::uint32_t>(in.byte()) << 8 | in.byte()) &
               0x1FFFFFFFU;
        for (auto& b : f.data) {
          b = in.byte();
        }
        // Not a request to the motor: another node's commands are outside what the daemon controls.
        if (rp::guess_direction(f, rp::kCommonHostIds) != rp::Direction::to_motor) {
          static_cast<void>(rig.sniffer->send(f));
        }
        break;
      }
      default:
        break;
    }
    rig.run(static_cast<std::int64_t>(1 + in.byte() % 20) * rig::kMs);
    for (const auto& frame : rig.sniffed_requests()) {
      check_frame(frame, limits, ranges);
    }
  }
  return 0;
}
