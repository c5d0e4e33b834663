#pragma once

#include <cstdint>
#include <string_view>

#include "robstride/core/config.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/protocol/messages.hpp"

namespace robstride::core {

enum class Lifecycle : std::uint8_t { disabled, enabling, enabled, fault, timeout, offline, estop };

std::string_view lifecycle_name(Lifecycle lifecycle) noexcept;

// What the bus thread knows of one motor, copied into each bus snapshot.
struct MotorStatus {
  Lifecycle lifecycle = Lifecycle::disabled;
  ControlMode mode = ControlMode::mit;
  protocol::MotorMode motor_mode = protocol::MotorMode::reset;
  std::uint8_t fault_bits = 0;     // type-2 bits, latched
  std::uint32_t fault_word = 0;    // type-21 word, latched
  std::uint32_t warning_word = 0;  // type-21 warnings, current
  float position = 0;
  float velocity = 0;
  float torque = 0;
  float temperature = 0;
  std::int64_t feedback_ns = 0;  // when the last reply arrived; 0: never
  std::uint64_t applied_sequence = 0;
  std::uint32_t missed_in_a_row = 0;
  std::uint64_t missed_replies = 0;
  std::uint64_t replies = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t clamped_setpoints = 0;   // setpoints the limits changed
  std::uint64_t rejected_setpoints = 0;  // setpoints with a non-finite field, dropped
};

// One motor's state machine on the bus thread. Pure logic: it is told what
// arrived and asked what to send, so it runs the same on the sim and on
// hardware and in tests without threads. Nothing allocates.
class MotorChannel {
 public:
  static constexpr std::uint32_t kOfflineAfterMissed = 3;

  MotorChannel(const MotorSettings& settings, std::uint8_t host_id) noexcept;

  // The frame for this motor's slot at `now_ns`. `fresh` is a setpoint that
  // arrived since the last slot, or null; it is limited here.
  protocol::Message command(std::int64_t now_ns, const Setpoint* fresh) noexcept;
  // A reply from this motor (feedback, fault report, device id).
  void on_reply(const protocol::Message& reply, std::int64_t now_ns) noexcept;

  // False when the motor cannot be enabled in its mode yet: this channel
  // streams the operation-control modes (mit, damp, hold); the position,
  // velocity and current modes need the run_mode switch sequence (to come).
  bool request_enable() noexcept;
  void request_disable() noexcept;
  void clear_fault() noexcept;
  void set_estop(bool on) noexcept;

  [[nodiscard]] const MotorStatus& status() const noexcept { return status_; }
  [[nodiscard]] const MotorSettings& settings() const noexcept { return settings_; }

 private:
  static bool streams_in_operation_control(ControlMode mode) noexcept;
  [[nodiscard]] protocol::Message streaming_command() const noexcept;
  [[nodiscard]] protocol::Message hold(float position) const noexcept;
  protocol::Message stop() const noexcept { return protocol::Stop{host_id_, settings_.id}; }
  protocol::Message damp() const noexcept {
    return protocol::MitCommand{settings_.id, 0.0F, 0.0F, 0.0F, settings_.damp_kd, 0.0F};
  }

  MotorSettings settings_;
  std::uint8_t host_id_;
  MotorStatus status_;
  Setpoint setpoint_;
  bool have_setpoint_ = false;
  std::int64_t setpoint_ns_ = 0;
  float hold_position_ = 0;
  bool awaiting_reply_ = false;
  bool estop_ = false;
  bool clear_pending_ = false;
  bool clearing_ = false;  // a clear was sent; its answer decides
};

}  // namespace robstride::core
