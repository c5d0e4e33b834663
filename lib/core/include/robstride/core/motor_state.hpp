// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>
#include <variant>

#include "robstride/core/motor_event.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/protocol/firmware.hpp"

namespace robstride::core {

// One motor's lifecycle on the bus thread, each state with the data only it has.
namespace motor_state {

struct Disabled {};
// The writes that make the firmware mode safe to enable, then type 3, until the motor reports run mode.
struct Enabling {
  int prime_step = 0;
};
struct Enabled {};
// on_position_limit acts: every slot carries the hold (or damping) at `target`, the limit crossed.
// Reported as enabled, or as timeout once the command watchdog ran out while holding.
struct Holding {
  float target = 0;
  bool timed_out = false;
};
// stop → write run_mode → read it back, retried; then enabling when `resume`.
struct Switching {
  enum class Step : std::uint8_t { stop, write, read, verify };
  ControlMode mode = ControlMode::mit;
  Step step = Step::stop;
  int attempts = 0;
  bool resume = false;
  std::int32_t run_mode_read = protocol::run_mode::unknown;
};
// A clear was asked (`clear_pending`), or sent and its answer decides (`clearing`).
struct Fault {
  bool clear_pending = false;
  bool clearing = false;
};
struct Timeout {};
// No answer for a while. `estopped`: it went silent under the e-stop, and comes back under it.
struct Offline {
  bool estopped = false;
};
struct Estop {};

}  // namespace motor_state

using MotorState = std::variant<motor_state::Disabled, motor_state::Enabling, motor_state::Enabled,
                                motor_state::Holding, motor_state::Switching, motor_state::Fault, motor_state::Timeout,
                                motor_state::Offline, motor_state::Estop>;

// Every state is plain data: a MotorState is never left valueless, and the lifecycle below needs no visit.
static_assert(std::is_trivially_copyable_v<MotorState>);

// The lifecycle clients see.
constexpr Lifecycle lifecycle_of(const MotorState& state) noexcept {
  if (const auto* holding = std::get_if<motor_state::Holding>(&state)) {
    return holding->timed_out ? Lifecycle::timeout : Lifecycle::enabled;
  }
  constexpr std::array<Lifecycle, std::variant_size_v<MotorState>> by_index{
      Lifecycle::disabled, Lifecycle::enabling, Lifecycle::enabled, Lifecycle::enabled, Lifecycle::switching,
      Lifecycle::fault,    Lifecycle::timeout,  Lifecycle::offline, Lifecycle::estop};
  return state.index() < by_index.size() ? by_index[state.index()] : Lifecycle::fault;
}

}  // namespace robstride::core
