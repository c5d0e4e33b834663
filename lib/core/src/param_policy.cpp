// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/param_policy.hpp"

#include <algorithm>

namespace robstride::core {

namespace rp = protocol;
namespace index = rp::param_index;

std::string_view owner_of(std::uint16_t param) noexcept {
  switch (param) {
    case index::run_mode:
      return "run_mode follows the motor's mode: send a setpoint of that mode, or robstridectl set-mode MOTOR MODE";
    case index::can_timeout:
      return "canTimeout is the motor's own watchdog, set from motor_can_timeout_ms in the configuration "
             "(edit it there and restart)";
    case index::loc_ref:
      return "loc_ref is the position setpoint: send a position setpoint on the command topic (robstridectl move)";
    case index::spd_ref:
      return "spd_ref is the velocity setpoint: send a velocity setpoint on the command topic (robstridectl move)";
    case index::iq_ref:
      return "iq_ref is the current setpoint: send a current setpoint on the command topic";
    default:
      break;
  }
  return "the daemon sets this parameter itself";
}

double configured_bound(std::uint16_t param, const MotorLimits& limits) noexcept {
  switch (param) {
    case index::limit_spd:
    case index::vel_max:
      return limits.velocity;
    case index::limit_cur:
      return limits.current;
    case index::limit_torque:
      return limits.torque;
    default:
      break;
  }
  return 0;
}

ParamWriteVerdict check_param_write(const rp::ParamInfo& info, double value, const MotorSettings& motor,
                                    bool motor_enabled, bool unguarded) noexcept {
  ParamWriteVerdict verdict;
  const auto packed = rp::pack_param_write(info, motor.spec, value);
  if (!packed.ok()) {
    verdict.detail = AdminDetail::invalid_value;
    verdict.value_error = packed.error_or(rp::ParamValueError::out_of_range);
    return verdict;
  }
  const bool set_by_config =
      std::any_of(motor.params.begin(), motor.params.end(), [&info](const auto& p) { return p.first == info.name; });
  switch (info.param_class) {
    case rp::ParamClass::measured:
      verdict.detail = AdminDetail::invalid_value;
      verdict.value_error = rp::ParamValueError::read_only;
      return verdict;
    case rp::ParamClass::daemon_owned:
      if (!unguarded) {
        verdict.detail = AdminDetail::owned_by_daemon;
        return verdict;
      }
      break;
    case rp::ParamClass::limit:
      verdict.bound = configured_bound(info.index, motor.limits);
      if (value > verdict.bound) {
        verdict.detail = AdminDetail::beyond_limit;
        return verdict;
      }
      break;
    case rp::ParamClass::zero_frame:
      if (motor_enabled) {
        verdict.detail = AdminDetail::motor_enabled;
        return verdict;
      }
      break;
    case rp::ParamClass::tuning:
      break;
  }
  if (set_by_config && !unguarded) {
    verdict.detail = AdminDetail::set_by_config;
  }
  return verdict;
}

}  // namespace robstride::core
