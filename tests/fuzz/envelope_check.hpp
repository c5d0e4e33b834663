// SPDX-License-Identifier: Apache-2.0
// The promise both setpoint fuzzers check on every frame the bus loop sent:
// nothing commands a motor outside its envelope (docs/safety.md). A broken
// promise traps, so libFuzzer keeps the input.
#pragma once

#include <cmath>
#include <variant>

#include "robstride/core/limits.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/protocol/parameters.hpp"

namespace fuzz {

namespace rp = robstride::protocol;
namespace core = robstride::core;

inline void require(bool promise) {
  if (!promise) {
    __builtin_trap();
  }
}

inline constexpr double kCanTimeoutTicks = 4000;  // the rig's motor_can_timeout_ms of 200

// One step of a 16-bit MIT field over ±range, with room for rounding.
inline float mit_step(float range) { return 2.0F * range / 65535.0F * 1.5F; }

inline void check_frame(const rp::Message& m, const core::MotorLimits& l, const rp::Ranges& r) {
  if (const auto* mit = std::get_if<rp::MitCommand>(&m)) {
    require(mit->position >= l.position_min - mit_step(r.position_max));
    require(mit->position <= l.position_max + mit_step(r.position_max));
    require(std::fabs(mit->velocity) <= l.velocity + mit_step(r.velocity_max));
    require(std::fabs(mit->torque) <= l.torque + mit_step(r.torque_max));
    require(mit->kp <= l.kp + mit_step(r.kp_max));
    require(mit->kd <= l.kd + mit_step(r.kd_max));
    return;
  }
  const auto* write = std::get_if<rp::ParamWrite>(&m);
  if (write == nullptr) {
    return;
  }
  const rp::ParamInfo* info = rp::find_parameter(write->index);
  require(info != nullptr);
  const double v = rp::unpack_param_value(info->type, write->value);
  require(std::isfinite(v));
  switch (write->index) {
    case rp::param_index::loc_ref:
      require(v >= l.position_min - 1e-4 && v <= l.position_max + 1e-4);
      break;
    case rp::param_index::spd_ref:
      require(std::fabs(v) <= l.velocity + 1e-4);
      break;
    case rp::param_index::limit_spd:
    case rp::param_index::vel_max:
      require(v >= 0 && v <= l.velocity + 1e-4);
      break;
    case rp::param_index::iq_ref:
      require(std::fabs(v) <= l.current + 1e-4);
      break;
    case rp::param_index::limit_cur:
      require(v >= 0 && v <= l.current + 1e-4);
      break;
    case rp::param_index::limit_torque:
      require(v >= 0 && v <= l.torque + 1e-4);
      break;
    case rp::param_index::can_timeout:
      require(v == kCanTimeoutTicks);
      break;
    case rp::param_index::run_mode:
      require(v == 0 || v == 2 || v == 3 || v == 5);
      break;
    default:
      break;
  }
}

}  // namespace fuzz
