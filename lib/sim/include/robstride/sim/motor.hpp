// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "robstride/protocol/can_frame.hpp"
#include "robstride/protocol/identifier.hpp"
#include "robstride/protocol/messages.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/sim/motor_config.hpp"
#include "robstride/sim/parameter_store.hpp"
#include "robstride/sim/physics.hpp"

namespace robstride::sim {

enum class InjectedFault : std::uint8_t { over_temperature, under_voltage, over_current, encoder, uncalibrated, stall };

// One simulated RobStride motor. It speaks only CAN frames: receive() takes a
// frame off the bus, advance() runs firmware and physics up to a time, and
// next_output() / pop_output() hand over the frames it wants to send, each
// with the time it becomes ready (the reply latency).
class Motor {
 public:
  explicit Motor(const MotorConfig& config, std::int64_t now_ns = 0);

  void receive(const protocol::CanFrame& frame, std::int64_t now_ns);
  void advance(std::int64_t now_ns) noexcept;

  // The earliest time a frame is ready, or INT64_MAX.
  [[nodiscard]] std::int64_t next_output_ns() const noexcept;
  // The earliest time advance() must run for timers (reports, watchdog).
  [[nodiscard]] std::int64_t next_timer_ns() const noexcept;
  bool pop_output(std::int64_t now_ns, protocol::CanFrame& out) noexcept;

  // Fault injection.
  void set_silent(bool silent) noexcept { silent_ = silent; }
  // Parameter reads and writes are lost; polls and commands are still answered.
  void set_deaf_to_parameters(bool deaf) noexcept { deaf_to_parameters_ = deaf; }
  // With iq_test = 1 in flash the boot runs the long encoder calibration: kBootCalibrationNs in
  // calibration mode (enable refused), and it fails (uncalibrated) with a load on the rotor.
  void power_cycle(std::int64_t now_ns) noexcept;
  static constexpr std::int64_t kBootCalibrationNs = 1'000'000'000;
  static constexpr double kCalibrationMaxLoad = 0.05;  // N·m: more and the calibration fails
  void inject_fault(InjectedFault fault, std::int64_t now_ns) noexcept;
  void set_temperature(double celsius) noexcept { physics_.set_temperature(celsius); }
  void set_bus_voltage(double volts) noexcept { bus_voltage_ = volts; }
  void set_load_torque(double newton_metres) noexcept { physics_.params().load_torque = newton_metres; }

  [[nodiscard]] std::uint8_t id() const noexcept { return id_; }
  [[nodiscard]] bool enabled() const noexcept { return mode_ == protocol::MotorMode::run; }
  [[nodiscard]] std::uint32_t fault_word() const noexcept { return fault_word_; }
  [[nodiscard]] double position() const noexcept;  // reported frame, multi-turn
  [[nodiscard]] const PhysicsState& physics() const noexcept { return physics_.state(); }
  [[nodiscard]] const ParameterStore& parameters() const noexcept { return params_; }
  [[nodiscard]] const MotorConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool active_report_on() const noexcept { return report_on_; }
  [[nodiscard]] protocol::Protocol protocol_in_use() const noexcept { return protocol_; }

 private:
  struct Output {
    protocol::CanFrame frame;
    std::int64_t ready_ns;
  };

  void handle(const protocol::Message& message, std::int64_t now);
  // motor_mit.cpp: the same firmware, spoken in the MIT protocol.
  void receive_mit(const protocol::CanFrame& frame, std::int64_t now);
  void handle_mit(const protocol::mit::Message& message, std::int64_t now);
  void set_mit_run_mode(protocol::mit::RunMode mode) noexcept;
  void reply_status(std::int64_t now) noexcept;
  void queue_mit(const protocol::mit::Message& message, std::int64_t now) noexcept;
  void queue_frame(const protocol::CanFrame& frame, std::int64_t now) noexcept;
  void enable() noexcept;
  void clear_fault() noexcept;
  [[nodiscard]] double feedback_angle() const noexcept;  // position() wrapped into the replies' ±4π
  void step_control() noexcept;
  [[nodiscard]] double speed_loop(double velocity_target) noexcept;
  void check_faults(std::int64_t now) noexcept;
  void latch(std::uint32_t word_bits, std::int64_t now) noexcept;
  void disable() noexcept;
  void zero() noexcept;
  void write_parameter(const protocol::ParamWrite& write) noexcept;
  void start_profile_move() noexcept;

  void queue(const protocol::Message& message, std::int64_t now) noexcept;
  void reply_feedback(std::int64_t now, bool active_report) noexcept;
  void reply_device_id(std::int64_t now) noexcept;
  [[nodiscard]] std::uint8_t feedback_fault_bits() const noexcept;
  [[nodiscard]] std::int64_t report_period_ns() const noexcept;
  [[nodiscard]] double read_value(std::uint16_t index) const noexcept;
  [[nodiscard]] int run_mode() const noexcept;

  MotorConfig config_;
  std::uint8_t id_;
  Physics physics_;
  ParameterStore params_;
  protocol::MotorMode mode_ = protocol::MotorMode::reset;
  protocol::Protocol protocol_;
  protocol::Protocol pending_protocol_;
  std::uint8_t last_host_ = protocol::kDefaultHostId;
  std::uint8_t mit_host_ = protocol::kDefaultHostId;  // MIT protocol: where status replies go (command 9)
  double bus_voltage_;

  // Operation-control setpoint (type 1).
  protocol::MitCommand mit_{};
  // Position frame: reported = mechanical − zero_offset + add_offset − turn_offset.
  double zero_offset_ = 0;
  double turn_offset_ = 0;
  // Controller state.
  double speed_integral_ = 0;
  double velocity_ramp_ = 0;     // velocity mode: spd_ref approached at acc_rad
  double profile_position_ = 0;  // PP: the profile's position and speed
  double profile_velocity_ = 0;
  double profile_target_ = 0;
  double profile_speed_ = 0;  // vel_max / acc / dec latched when the move starts
  double profile_accel_ = 0;
  double profile_decel_ = 0;
  bool profile_active_ = false;
  double stall_seconds_ = 0;

  std::uint32_t fault_word_ = 0;
  bool silent_ = false;
  bool deaf_to_parameters_ = false;
  bool report_on_ = false;
  bool report_single_sent_ = false;
  std::int64_t next_report_ns_ = 0;
  std::int64_t calibrated_at_ns_ = 0;  // in calibration mode until then
  std::int64_t last_rx_ns_ = 0;
  std::int64_t physics_time_ns_ = 0;

  std::array<Output, 32> outbox_{};
  std::size_t outbox_count_ = 0;
};

}  // namespace robstride::sim
