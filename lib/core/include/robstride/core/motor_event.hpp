// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "robstride/core/setpoint.hpp"
#include "robstride/protocol/models.hpp"

namespace robstride::core {

enum class Lifecycle : std::uint8_t { disabled, enabling, enabled, switching, fault, timeout, offline, estop };

std::string_view lifecycle_name(Lifecycle lifecycle) noexcept;

// The motor is (being) enabled: its torque is on, or about to be.
constexpr bool is_enabled_state(Lifecycle l) noexcept {
  return l == Lifecycle::enabling || l == Lifecycle::enabled || l == Lifecycle::switching || l == Lifecycle::timeout;
}

// Why a motor changed state.
enum class Reason : std::uint8_t {
  requested,           // a client or the daemon asked
  motor_confirmed,     // the motor's feedback shows the new state
  command_timeout,     // no fresh setpoint within command_timeout_ms
  setpoint_resumed,    // a fresh setpoint ended a timeout
  fault_reported,      // fault bits in type-2 feedback or a type-21 report
  fault_cleared,       // the motor's answer to a clear showed no fault
  missed_replies,      // MotorChannel::kOfflineAfterMissed slots without a reply
  answered_again,      // an offline motor replied
  left_run_mode,       // the motor dropped to reset by itself (its canTimeout, a reboot)
  estop,               // the e-stop was set
  estop_released,      // the e-stop was released
  mode_switched,       // run_mode was written and read back
  mode_switch_failed,  // run_mode did not read back after every retry
  // Reports that do not change the lifecycle (from == to) unless an action says so:
  position_limit,        // the measured position left the limits by more than the margin
  inside_limits,         // back inside after a position_limit: setpoints apply again
  implausible_feedback,  // replies jumped further than the motor can move, several in a row: a fault
  param_drift,           // a limit parameter or canTimeout read back other than the daemon set it; written again
  duplicate_id,          // more replies than requests: two devices answer as this id
  wrong_protocol,        // silent in its configured protocol, it answers in the other (value: the one it speaks)
};

std::string_view reason_name(Reason reason) noexcept;

// One state change of one motor, recorded on the bus thread.
struct MotorEvent {
  Lifecycle from = Lifecycle::disabled;
  Lifecycle to = Lifecycle::disabled;
  Reason reason = Reason::requested;
  ControlMode mode = ControlMode::mit;  // the mode after the change
  std::int32_t run_mode_read = -1;      // mode_switch_failed: what run_mode read back (-1: no answer)
  std::int64_t time_ns = 0;
  std::uint16_t param = 0;      // param_drift: the parameter
  float value = 0;              // param_drift: what it read; position_limit, implausible_feedback: the position
  float expected = 0;           // param_drift: what the daemon set; position_limit: the limit
  std::uint8_t fault_bits = 0;  // the motor's latched faults at the change (type-2 bits, type-21 word)
  std::uint32_t fault_word = 0;
  protocol::Model model = protocol::Model::rs00;  // names the fault bits
};

// "disabled -> enabled: confirmed by the motor" and the details some reasons carry.
std::string describe(const MotorEvent& event);

// A few events between two drains of the bus thread, in fixed storage. When
// it is full the oldest stay and the newest are counted as dropped.
class MotorEventBuffer {
 public:
  static constexpr std::size_t kCapacity = 8;

  void push(const MotorEvent& event) noexcept {
    if (count_ == kCapacity) {
      ++dropped_;
      return;
    }
    events_[count_++] = event;
  }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] const MotorEvent& operator[](std::size_t i) const noexcept { return events_[i]; }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }
  void clear() noexcept { count_ = 0; }

 private:
  std::array<MotorEvent, kCapacity> events_{};
  std::size_t count_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace robstride::core
