// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "robstride/core/admin.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::core {

// Why a client's parameter write is refused before anything is sent.
struct ParamWriteVerdict {
  AdminDetail detail = AdminDetail::none;                                           // none: the write may go out
  protocol::ParamValueError value_error = protocol::ParamValueError::out_of_range;  // with invalid_value
  double bound = 0;                                                                 // with beyond_limit
};

// The parameter classes of docs/safety.md applied to one write request:
// daemon-owned parameters and those the configuration's `params` set are
// refused; limit parameters only inside the configured limits; zero-frame
// parameters only on a disabled motor; everything within the model's range.
// `unguarded` (robstridectl --direct --allow-owned-params) lets daemon-owned
// and config-set parameters through, still inside limits and ranges.
ParamWriteVerdict check_param_write(const protocol::ParamInfo& info, double value, const MotorSettings& motor,
                                    bool motor_enabled, bool unguarded = false) noexcept;

// "set it with motor_can_timeout_ms in the configuration" and the like: who controls a daemon-owned parameter.
std::string_view owner_of(std::uint16_t param) noexcept;

// The configured bound of a limit parameter (limit_spd ≤ limits.velocity, …).
double configured_bound(std::uint16_t param, const MotorLimits& limits) noexcept;

}  // namespace robstride::core
