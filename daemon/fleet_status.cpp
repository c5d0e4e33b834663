// SPDX-License-Identifier: Apache-2.0
#include "fleet_status.hpp"

namespace robstrided {

BusCounts count_motors(const robstride::core::BusSnapshot& s) noexcept {
  namespace core = robstride::core;
  BusCounts c;
  c.motors = s.count;
  for (std::size_t i = 0; i < s.count; ++i) {
    const core::MotorStatus& m = s.motors[i];
    c.online += m.lifecycle != core::Lifecycle::offline ? 1U : 0U;
    c.configured += m.configured ? 1U : 0U;
    c.enabled += m.lifecycle == core::Lifecycle::enabled ? 1U : 0U;
    c.faulted += m.lifecycle == core::Lifecycle::fault ? 1U : 0U;
  }
  return c;
}

}  // namespace robstrided
