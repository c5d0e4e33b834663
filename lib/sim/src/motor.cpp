// SPDX-License-Identifier: Apache-2.0
#include "robstride/sim/motor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/identifier.hpp"

namespace robstride::sim {

namespace {

namespace rp = protocol;

constexpr double kDt = static_cast<double>(Physics::kStepNs) * 1e-9;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kCanTimeoutTickNs = rp::kCanTimeoutTickNs;

// Parameter indices and run modes the firmware acts on.
constexpr std::uint16_t kRunMode = rp::param_index::run_mode;
constexpr std::uint16_t kIqRef = rp::param_index::iq_ref;
constexpr std::uint16_t kSpdRef = rp::param_index::spd_ref;
constexpr std::uint16_t kLimitTorque = rp::param_index::limit_torque;
constexpr std::uint16_t kLocRef = rp::param_index::loc_ref;
constexpr std::uint16_t kLimitSpd = rp::param_index::limit_spd;
constexpr std::uint16_t kLimitCur = rp::param_index::limit_cur;
constexpr std::uint16_t kMechPos = rp::param_index::mech_pos;
constexpr std::uint16_t kIqf = rp::param_index::iqf;
constexpr std::uint16_t kMechVel = rp::param_index::mech_vel;
constexpr std::uint16_t kVbus = rp::param_index::vbus;
constexpr std::uint16_t kRotation = rp::param_index::rotation;
constexpr std::uint16_t kLocKp = rp::param_index::loc_kp;
constexpr std::uint16_t kSpdKp = rp::param_index::spd_kp;
constexpr std::uint16_t kSpdKi = rp::param_index::spd_ki;
constexpr std::uint16_t kAccRad = rp::param_index::acc_rad;
constexpr std::uint16_t kVelMax = rp::param_index::vel_max;
constexpr std::uint16_t kAccSet = rp::param_index::acc_set;
constexpr std::uint16_t kEpScanTime = rp::param_index::epscan_time;
constexpr std::uint16_t kCanTimeout = rp::param_index::can_timeout;
constexpr std::uint16_t kZeroSta = rp::param_index::zero_sta;
constexpr std::uint16_t kAddOffset = rp::param_index::add_offset;
constexpr std::uint16_t kDccSet = rp::param_index::dcc_set;
constexpr int kOperationControl = rp::run_mode::operation_control;
constexpr int kProfilePosition = rp::run_mode::profile_position;
constexpr int kVelocity = rp::run_mode::velocity;
constexpr int kCurrent = rp::run_mode::current;
constexpr int kCsp = rp::run_mode::csp;

// Type-21 fault-word bits the simulator raises (reference §A5.8).
namespace word {
constexpr std::uint32_t over_temperature = 1U << 0;
constexpr std::uint32_t under_voltage = 1U << 2;
constexpr std::uint32_t uncalibrated = 1U << 7;
constexpr std::uint32_t encoder = 1U << 9;  // position-initialisation fault: the encoder could not be read
constexpr std::uint32_t stall = 1U << 14;
constexpr std::uint32_t over_current = 1U << 16;  // phase A
}  // namespace word

double wrap_feedback_angle(double x) noexcept {
  constexpr double kHalf = 4.0 * std::numbers::pi;
  return x - 2.0 * kHalf * std::floor((x + kHalf) / (2.0 * kHalf));
}

std::uint32_t injected_word(InjectedFault fault) noexcept {
  switch (fault) {
    case InjectedFault::over_temperature:
      return word::over_temperature;
    case InjectedFault::under_voltage:
      return word::under_voltage;
    case InjectedFault::over_current:
      return word::over_current;
    case InjectedFault::encoder:
      return word::encoder;
    case InjectedFault::uncalibrated:
      return word::uncalibrated;
    case InjectedFault::stall:
      return word::stall;
  }
  return 0;
}

}  // namespace

Motor::Motor(const MotorConfig& config, std::int64_t now_ns)
    : config_(config),
      id_(config.id),
      physics_(config.physics),
      params_(config.spec),
      protocol_(config.protocol),
      pending_protocol_(config.protocol),
      bus_voltage_(config.bus_voltage),
      last_rx_ns_(now_ns),
      physics_time_ns_(now_ns) {
  if (config_.quirks.announce_at_boot && protocol_ == rp::Protocol::private_can) {
    reply_device_id(now_ns);
  }
  if (params_.get(rp::param_index::iq_test) == 1.0) {
    mode_ = rp::MotorMode::calibration;
    calibrated_at_ns_ = now_ns + kBootCalibrationNs;
  }
}

double Motor::position() const noexcept {
  return physics_.state().position - zero_offset_ + params_.get(kAddOffset) - turn_offset_;
}

double Motor::feedback_angle() const noexcept { return wrap_feedback_angle(position()); }

void Motor::receive(const rp::CanFrame& frame, std::int64_t now_ns) {
  advance(now_ns);
  if (silent_) {
    return;
  }
  if (protocol_ == rp::Protocol::mit) {
    receive_mit(frame, now_ns);
    return;
  }
  if (!frame.extended || protocol_ != rp::Protocol::private_can) {
    return;
  }
  if (rp::motor_id_of(frame, rp::Direction::to_motor) != id_) {
    return;
  }
  const auto decoded = rp::decode_request(frame, config_.spec);
  if (!decoded.ok()) {
    return;  // the firmware stays silent on frames it does not understand
  }
  const bool parameter_frame =
      std::holds_alternative<rp::ParamRead>(decoded.value()) || std::holds_alternative<rp::ParamWrite>(decoded.value());
  if (deaf_to_parameters_ && parameter_frame) {
    return;
  }
  last_rx_ns_ = now_ns;
  handle(decoded.value(), now_ns);
}

void Motor::handle(const rp::Message& message, std::int64_t now) {
  struct Visitor {
    Motor& m;
    std::int64_t now;
    void operator()(const rp::GetDeviceId& r) const {
      m.last_host_ = r.host_id;
      m.reply_device_id(now);
    }
    void operator()(const rp::MitCommand& r) const {
      if (m.run_mode() == kOperationControl) {
        m.mit_ = r;
      }
      m.reply_feedback(now, false);
    }
    void operator()(const rp::Enable& r) const {
      m.last_host_ = r.host_id;
      m.enable();
      m.reply_feedback(now, false);
    }
    void operator()(const rp::Stop& r) const {
      m.last_host_ = r.host_id;
      m.disable();
      m.reply_feedback(now, false);
    }
    void operator()(const rp::ClearFault& r) const {
      m.last_host_ = r.host_id;
      m.clear_fault();
      m.reply_feedback(now, false);
    }
    void operator()(const rp::VersionQuery& r) const {
      m.last_host_ = r.host_id;
      m.queue(rp::VersionReply{m.id_, m.last_host_, m.config_.version, 0x07}, now);
    }
    void operator()(const rp::SetZero& r) const {
      m.last_host_ = r.host_id;
      const bool in_pp = m.run_mode() == kProfilePosition;
      if (!(in_pp && m.config_.quirks.ignore_zero_in_pp)) {
        m.zero();
      }
      m.reply_feedback(now, false);
    }
    void operator()(const rp::SetCanId& r) const {
      if (m.config_.quirks.ignore_set_id) {
        return;
      }
      m.last_host_ = r.host_id;
      m.id_ = r.new_id;
      m.reply_device_id(now);
    }
    void operator()(const rp::ParamRead& r) const {
      m.last_host_ = r.host_id;
      rp::ParamReadReply reply{m.id_, m.last_host_, r.index, 1, {}};
      if (m.params_.has(r.index)) {
        reply.status = 0;
        if (m.params_.is_stored(r.index)) {
          reply.value = m.params_.bytes(r.index);
        } else if (const rp::ParamInfo* info = rp::find_parameter(r.index)) {
          const auto packed = rp::pack_param_value(info->type, m.read_value(r.index));
          reply.value = packed.ok() ? packed.value() : rp::ParamBytes{};
        }
      }
      m.queue(reply, now);
    }
    void operator()(const rp::ParamWrite& r) const {
      m.last_host_ = r.host_id;
      m.write_parameter(r);
      m.reply_feedback(now, false);
    }
    void operator()(const rp::Save& r) const {
      m.last_host_ = r.host_id;
      m.params_.save();
      if (m.config_.quirks.save_replies_with_type0) {
        m.reply_device_id(now);
      } else {
        m.reply_feedback(now, false);
      }
    }
    void operator()(const rp::SetBaud& r) const {
      m.last_host_ = r.host_id;
      m.reply_device_id(now);
    }
    void operator()(const rp::SetActiveReport& r) const {
      m.last_host_ = r.host_id;
      m.report_on_ = r.enable;
      m.report_single_sent_ = false;
      m.next_report_ns_ = now + m.config_.quirks.reply_latency_ns;
      if (!r.enable) {
        m.reply_feedback(now, !m.config_.quirks.old_firmware_feedback);
      }
    }
    void operator()(const rp::SetProtocol& r) const {
      m.last_host_ = r.host_id;
      m.pending_protocol_ = r.protocol;
      m.reply_device_id(now);
    }
    // Motor-to-host messages never reach here: decode_request refuses them.
    void operator()(const rp::DeviceIdReply&) const {}
    void operator()(const rp::Feedback&) const {}
    void operator()(const rp::VersionReply&) const {}
    void operator()(const rp::ParamReadReply&) const {}
    void operator()(const rp::FaultReport&) const {}
    void operator()(const rp::ParamWriteEcho&) const {}
  };
  std::visit(Visitor{*this, now}, message);
}

void Motor::write_parameter(const rp::ParamWrite& write) noexcept {
  if (write.index == kRunMode && enabled() && config_.quirks.ignore_run_mode_while_enabled) {
    return;
  }
  const double before = params_.get(write.index);
  if (!params_.write(write.index, write.value)) {
    return;
  }
  if (write.index == kRunMode && params_.get(kRunMode) != before) {
    speed_integral_ = 0;
    profile_active_ = false;
    profile_position_ = position();
    profile_velocity_ = physics_.state().velocity;
  }
  if (write.index == kLocRef && run_mode() == kProfilePosition) {
    start_profile_move();
  }
}

void Motor::start_profile_move() noexcept {
  if (!profile_active_) {
    profile_position_ = position();
    profile_velocity_ = physics_.state().velocity;
  }
  profile_target_ = params_.get(kLocRef);
  profile_speed_ = params_.get(kVelMax);
  profile_accel_ = std::max(params_.get(kAccSet), 1e-3);
  profile_decel_ = config_.quirks.pp_separate_deceleration ? std::max(params_.get(kDccSet), 1e-3) : profile_accel_;
  profile_active_ = true;
}

void Motor::zero() noexcept {
  zero_offset_ = physics_.state().position;
  turn_offset_ = 0;
  // Current firmware moves the target with the zero so the motor does not jump.
  params_.set(kLocRef, position());
  profile_position_ = position();
  profile_target_ = position();
  profile_velocity_ = 0;
  profile_active_ = false;
}

void Motor::enable() noexcept {
  if (fault_word_ != 0 || mode_ == rp::MotorMode::calibration) {
    return;
  }
  mode_ = rp::MotorMode::run;
  speed_integral_ = 0;
  velocity_ramp_ = physics_.state().velocity;
  profile_position_ = position();
  profile_velocity_ = 0;
  profile_target_ = position();
  profile_active_ = false;
}

// A fault that still holds (too hot, too low a voltage) stays latched.
void Motor::clear_fault() noexcept {
  std::uint32_t still = 0;
  if (physics_.state().temperature >= config_.thresholds.warning_temperature) {
    still |= word::over_temperature;
  }
  if (bus_voltage_ < config_.thresholds.under_voltage) {
    still |= word::under_voltage;
  }
  fault_word_ &= still;
  stall_seconds_ = 0;
}

void Motor::disable() noexcept {
  if (mode_ != rp::MotorMode::calibration) {  // a stop does not end the boot calibration, it refuses enable
    mode_ = rp::MotorMode::reset;
  }
  speed_integral_ = 0;
  profile_active_ = false;
}

void Motor::advance(std::int64_t now_ns) noexcept {
  while (physics_time_ns_ + Physics::kStepNs <= now_ns) {
    physics_time_ns_ += Physics::kStepNs;
    step_control();
    check_faults(physics_time_ns_);
    if (mode_ == rp::MotorMode::calibration && physics_time_ns_ >= calibrated_at_ns_) {
      mode_ = rp::MotorMode::reset;
      if (std::fabs(physics_.params().load_torque) > kCalibrationMaxLoad) {
        latch(word::uncalibrated, physics_time_ns_);
      }
    }
    const auto timeout_ticks = static_cast<std::int64_t>(params_.get(kCanTimeout));
    if (enabled() && timeout_ticks > 0 && physics_time_ns_ - last_rx_ns_ > timeout_ticks * kCanTimeoutTickNs) {
      disable();
    }
  }
  while (report_on_ && !silent_ && next_report_ns_ <= now_ns) {
    const std::int64_t at = next_report_ns_;
    reply_feedback(at - config_.quirks.reply_latency_ns, !config_.quirks.old_firmware_feedback);
    next_report_ns_ += report_period_ns();
    if (config_.quirks.active_report_single_shot) {
      report_on_ = false;
    }
  }
}

void Motor::step_control() noexcept {
  double torque_demand = 0;
  if (enabled()) {
    const double pos = position();
    const double vel = physics_.state().velocity;
    const double kt = config_.physics.torque_constant;
    switch (run_mode()) {
      case kOperationControl:
        torque_demand = mit_.kp * (mit_.position - pos) + mit_.kd * (mit_.velocity - vel) + mit_.torque;
        break;
      case kProfilePosition: {
        if (profile_active_) {
          const double distance = profile_target_ - profile_position_;
          const double stopping = profile_velocity_ * profile_velocity_ / (2.0 * profile_decel_);
          const bool emergency_stop = params_.get(kVelMax) <= 0.0;
          if (emergency_stop || std::fabs(distance) <= stopping) {
            const double change = std::min(std::fabs(profile_velocity_), profile_decel_ * kDt);
            profile_velocity_ -= std::copysign(change, profile_velocity_);
          } else {
            profile_velocity_ += std::copysign(profile_accel_ * kDt, distance);
            profile_velocity_ = std::clamp(profile_velocity_, -profile_speed_, profile_speed_);
          }
          profile_position_ += profile_velocity_ * kDt;
          if (std::fabs(profile_target_ - profile_position_) < 1e-4 && std::fabs(profile_velocity_) < 1e-2) {
            profile_position_ = profile_target_;
            profile_velocity_ = 0;
            profile_active_ = false;
          }
        }
        const double v_target = profile_velocity_ + params_.get(kLocKp) * (profile_position_ - pos);
        torque_demand = kt * speed_loop(v_target);
        break;
      }
      case kVelocity: {
        const double target = params_.get(kSpdRef);
        const double change = std::min(std::fabs(target - velocity_ramp_), params_.get(kAccRad) * kDt);
        velocity_ramp_ += std::copysign(change, target - velocity_ramp_);
        torque_demand = kt * speed_loop(velocity_ramp_);
        break;
      }
      case kCurrent: {
        const double limit = config_.spec.ranges.current_max;
        torque_demand = kt * std::clamp(params_.get(kIqRef), -limit, limit);
        break;
      }
      case kCsp: {
        const double limit = params_.get(kLimitSpd);
        const double v_target = std::clamp(params_.get(kLocKp) * (params_.get(kLocRef) - pos), -limit, limit);
        torque_demand = kt * speed_loop(v_target);
        break;
      }
      default:
        break;
    }
    const double limit = params_.get(kLimitTorque);
    torque_demand = std::clamp(torque_demand, -limit, limit);
  }
  physics_.step(torque_demand);
}

double Motor::speed_loop(double velocity_target) noexcept {
  const double limit = params_.get(kLimitCur);
  const double error = velocity_target - physics_.state().velocity;
  speed_integral_ = std::clamp(speed_integral_ + params_.get(kSpdKi) * error, -limit, limit);
  return std::clamp(params_.get(kSpdKp) * error + speed_integral_, -limit, limit);
}

void Motor::check_faults(std::int64_t now) noexcept {
  const PhysicsState& s = physics_.state();
  const FaultThresholds& t = config_.thresholds;
  std::uint32_t raised = 0;
  if (s.temperature > t.over_temperature) {
    raised |= word::over_temperature;
  }
  if (bus_voltage_ < t.under_voltage) {
    raised |= word::under_voltage;
  }
  const bool saturated = std::fabs(s.torque) >= 0.95 * std::min(params_.get(kLimitTorque), config_.physics.torque_max);
  if (enabled() && saturated && std::fabs(s.velocity) < 0.05) {
    stall_seconds_ += kDt;
    if (stall_seconds_ > t.stall_seconds) {
      raised |= word::stall;
    }
  } else {
    stall_seconds_ = 0;
  }
  latch(raised, now);
}

void Motor::latch(std::uint32_t word_bits, std::int64_t now) noexcept {
  if ((word_bits & ~fault_word_) == 0) {
    return;
  }
  fault_word_ |= word_bits;
  disable();
  if (!silent_ && protocol_ == rp::Protocol::mit) {
    reply_status(now);  // the MIT protocol has no unsolicited fault frame: the status carries the flag
  } else if (!silent_) {
    const std::uint32_t warnings = physics_.state().temperature > config_.thresholds.warning_temperature ? 1U : 0U;
    queue(rp::FaultReport{id_, last_host_, fault_word_, warnings}, now);
  }
}

void Motor::inject_fault(InjectedFault fault, std::int64_t now_ns) noexcept {
  advance(now_ns);
  latch(injected_word(fault), now_ns);
}

void Motor::power_cycle(std::int64_t now_ns) noexcept {
  advance(now_ns);
  params_.restore_from_flash();
  disable();
  fault_word_ = 0;
  mit_ = rp::MitCommand{};
  report_on_ = false;
  outbox_count_ = 0;
  protocol_ = pending_protocol_;
  last_rx_ns_ = now_ns;
  physics_.reset_drive();
  // The multi-turn count is lost: the angle comes back inside the zero_sta window.
  const double reported = physics_.state().position - zero_offset_ + params_.get(kAddOffset);
  const double low = params_.get(kZeroSta) == 1.0 ? -std::numbers::pi : 0.0;
  const double windowed = reported - kTwoPi * std::floor((reported - low) / kTwoPi);
  turn_offset_ = reported - windowed;
  if (config_.quirks.announce_at_boot && protocol_ == rp::Protocol::private_can) {
    reply_device_id(now_ns);
  }
  if (params_.get(rp::param_index::iq_test) == 1.0) {
    mode_ = rp::MotorMode::calibration;
    calibrated_at_ns_ = now_ns + kBootCalibrationNs;
  }
}

int Motor::run_mode() const noexcept { return static_cast<int>(params_.get(kRunMode)); }

double Motor::read_value(std::uint16_t index) const noexcept {
  switch (index) {
    case kMechPos:
      return position();
    case kIqf:
      return enabled() ? physics_.state().current : 0.0;
    case kMechVel:
      return physics_.state().velocity;
    case kVbus:
      return bus_voltage_;
    case kRotation:
      return std::trunc(position() / kTwoPi);
    default:
      return params_.get(index);
  }
}

std::uint8_t Motor::feedback_fault_bits() const noexcept {
  namespace fb = rp::feedback_fault;
  std::uint8_t bits = 0;
  bits |= (fault_word_ & word::under_voltage) != 0U ? fb::under_voltage : 0;
  bits |= (fault_word_ & (word::over_current | (1U << 4) | (1U << 5))) != 0U ? fb::over_current : 0;
  bits |= (fault_word_ & word::over_temperature) != 0U ? fb::over_temperature : 0;
  bits |= (fault_word_ & word::encoder) != 0U ? fb::encoder : 0;
  bits |= (fault_word_ & word::stall) != 0U ? fb::stall : 0;
  bits |= (fault_word_ & word::uncalibrated) != 0U ? fb::uncalibrated : 0;
  return bits;
}

std::int64_t Motor::report_period_ns() const noexcept {
  const double n = std::max(params_.get(kEpScanTime), 1.0);
  return static_cast<std::int64_t>((10.0 + 5.0 * (n - 1.0)) * 1e6);
}

void Motor::reply_feedback(std::int64_t now, bool active_report) noexcept {
  if (protocol_ == rp::Protocol::mit) {
    reply_status(now);  // its active reports, too
    return;
  }
  rp::Feedback fb;
  fb.motor_id = id_;
  fb.host_id = last_host_;
  fb.mode = mode_;
  fb.faults = feedback_fault_bits();
  fb.position = static_cast<float>(feedback_angle());
  fb.velocity = static_cast<float>(physics_.state().velocity);
  fb.torque = static_cast<float>(enabled() ? physics_.state().torque : 0.0);
  fb.temperature = static_cast<float>(physics_.state().temperature);
  fb.active_report = active_report;
  queue(fb, now);
}

void Motor::reply_device_id(std::int64_t now) noexcept { queue(rp::DeviceIdReply{id_, config_.uid}, now); }

void Motor::queue(const rp::Message& message, std::int64_t now) noexcept {
  if (outbox_count_ == outbox_.size()) {
    return;  // a flooded firmware drops replies, as real ones do
  }
  const auto frame = rp::encode(message, config_.spec.ranges);
  if (frame.ok()) {
    queue_frame(frame.value(), now);
  }
}

void Motor::queue_frame(const rp::CanFrame& frame, std::int64_t now) noexcept {
  if (outbox_count_ < outbox_.size()) {
    outbox_[outbox_count_++] = Output{frame, now + config_.quirks.reply_latency_ns};
  }
}

std::int64_t Motor::next_output_ns() const noexcept {
  std::int64_t next = kNever;
  for (std::size_t i = 0; i < outbox_count_; ++i) {
    next = std::min(next, outbox_[i].ready_ns);
  }
  return next;
}

std::int64_t Motor::next_timer_ns() const noexcept {
  std::int64_t next = kNever;
  if (report_on_ && !silent_) {
    next = next_report_ns_;
  }
  const auto timeout_ticks = static_cast<std::int64_t>(params_.get(kCanTimeout));
  if (enabled() && timeout_ticks > 0) {
    next = std::min(next, last_rx_ns_ + timeout_ticks * kCanTimeoutTickNs + 2 * Physics::kStepNs);
  }
  return next;
}

bool Motor::pop_output(std::int64_t now_ns, rp::CanFrame& out) noexcept {
  std::size_t best = outbox_count_;
  for (std::size_t i = 0; i < outbox_count_; ++i) {
    if (outbox_[i].ready_ns <= now_ns && (best == outbox_count_ || outbox_[i].ready_ns < outbox_[best].ready_ns)) {
      best = i;
    }
  }
  if (best == outbox_count_) {
    return false;
  }
  out = outbox_[best].frame;
  std::copy(outbox_.begin() + static_cast<std::ptrdiff_t>(best) + 1,
            outbox_.begin() + static_cast<std::ptrdiff_t>(outbox_count_),
            outbox_.begin() + static_cast<std::ptrdiff_t>(best));
  --outbox_count_;
  return true;
}

}  // namespace robstride::sim
