// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <limits>
#include <string_view>

#include "robstride/core/duplicate_id_watch.hpp"
#include "robstride/core/feedback_trust.hpp"
#include "robstride/core/frame_guard.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/core/motor_event.hpp"
#include "robstride/core/motor_state.hpp"
#include "robstride/core/param_audit.hpp"
#include "robstride/core/position_watch.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/protocol/messages.hpp"

namespace robstride::core {

namespace run_mode = protocol::run_mode;

// What the bus thread knows of one motor, copied into each bus snapshot.
struct MotorStatus {
  std::uint8_t can_id = 0;  // the id the motor answers at: the configured one until a set-id moves it
  Lifecycle lifecycle = Lifecycle::disabled;
  ControlMode mode = ControlMode::mit;        // the mode asked for
  std::int32_t run_mode = run_mode::unknown;  // the firmware mode last confirmed
  protocol::MotorMode motor_mode = protocol::MotorMode::reset;
  bool configured = false;         // start-up parameters applied and verified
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
  std::uint64_t rejected_setpoints = 0;  // setpoints with a non-finite field or a mode the protocol lacks, dropped
  std::uint64_t mode_switches = 0;
  LimitSide limit_side = LimitSide::inside;  // where the trusted position stands against the limits
  bool limit_action = false;                 // on_position_limit is acting
  std::uint64_t position_limit_hits = 0;
  std::uint64_t implausible_replies = 0;  // replies dropped: a jump the motor cannot make
  std::uint64_t guard_clamped = 0;        // frames the envelope changed on the way out
  std::uint64_t guard_blocked = 0;        // frames the envelope replaced
  std::uint64_t param_drifts = 0;         // guarded parameters found changed and written again
  std::uint64_t duplicate_windows = 0;    // windows with more replies than requests
  std::uint64_t stores = 0;               // stores to flash sent since start (the flash-wear guard let through)
  bool answers_other_protocol = false;    // silent in its configured protocol, it answered in the other one
  // What the newest command frame that went out asked for, after every limit and the frame guard
  // (a hold too): NaN where it asked for nothing, and for all three after a stop.
  float sent_position = kNothingSent;  // rad: MIT with kp > 0, or loc_ref
  float sent_velocity = kNothingSent;  // rad/s: MIT, or spd_ref
  float sent_current = kNothingSent;   // A: iq_ref
  static constexpr float kNothingSent = std::numeric_limits<float>::quiet_NaN();
};

// Why an enable request was not taken.
enum class EnableRefusal : std::uint8_t { none, fault, estop, offline, not_configured };

// One motor's state machine on the bus thread. Pure logic: it is told what
// arrived and asked what to send, so it runs the same on the sim and on
// hardware and in tests without threads. Nothing allocates.
//
// Every slot carries exactly one frame: the mode's command while enabled,
// the safe poll (type 4 stop) otherwise, or a step of a sequence (enable
// priming, mode switch). An admin operation may borrow a quiet slot.
//
// The lifecycle is a MotorState; around it run small monitors, in this order:
// on every slot the missed-reply count and the duplicate-id window, then the
// setpoint's limits and the command watchdog; on every reply the duplicate-id
// count, feedback trust, the lifecycle's own transitions, then the position
// envelope; on every parameter read the parameter audit.
class MotorChannel {
 public:
  // Offline after this many slots without a reply, and at least this long
  // without one: a USB adapter or a loaded host can stall for a few ms.
  static constexpr std::uint32_t kOfflineAfterMissed = 3;
  static constexpr std::int64_t kOfflineSilenceNs = 50'000'000;
  static constexpr int kModeSwitchAttempts = 3;
  // Past a position limit the guard's pull reaches the full hold kp after this long.
  static constexpr std::int64_t kPullRampNs = 500'000'000;

  MotorChannel(const MotorSettings& settings, std::uint8_t host_id) noexcept;

  // The frame for this motor's slot at `now_ns`. `fresh` is a setpoint that
  // arrived since the last slot, or null; it is limited here.
  protocol::Message command(std::int64_t now_ns, const Setpoint* fresh) noexcept;
  // True when no sequence of the channel's own needs this slot.
  [[nodiscard]] bool can_lend_slot() const noexcept;
  // The slot's bookkeeping (setpoint intake, watchdog, missed replies) when an
  // admin operation sends its frame in it instead; `answered` says whether this motor answers it.
  void lend_slot(std::int64_t now_ns, const Setpoint* fresh, bool answered) noexcept;
  // A reply from this motor (feedback, fault report, device id, parameter read).
  // False when it was dropped as implausible: nobody else may act on it either.
  bool on_reply(const protocol::Message& reply, std::int64_t now_ns) noexcept;
  // What this motor's frames may ask for now: the bus loop guards every frame with it.
  [[nodiscard]] FrameEnvelope envelope() const noexcept;
  void count_guarded(GuardOutcome outcome) noexcept;
  // The frame the bus loop sent this motor, as guarded: its target goes into the status.
  void note_sent(const protocol::Message& frame) noexcept;
  // An offline motor answered in `spoken`, not in its configured protocol: it cannot be driven, and
  // is reported once (until it answers properly again). Ignored while the motor answers.
  void heard_in_other_protocol(protocol::Protocol spoken, std::int64_t now_ns) noexcept;
  // The daemon moved the position frame (set zero, zero_sta, add_offset): the jump it causes is expected.
  void expect_position_jump() noexcept { trust_.expect_jump(); }
  // A set-id is moving the motor: its old id's unanswered slots do not make it offline meanwhile.
  // Bounded: the set-id ends within its attempts and turns it off again.
  void expect_silence(bool expected) noexcept { silence_expected_ = expected; }

  EnableRefusal request_enable() noexcept;
  void request_disable() noexcept;
  // Switches to `mode` now (for a motor that is enabled, through stop and
  // back); a setpoint of another firmware mode does the same.
  void request_mode(ControlMode mode) noexcept;
  void clear_fault() noexcept;
  void set_estop(bool on) noexcept;
  // Start-up configuration: set by the admin engine once applied and verified,
  // cleared when the motor may have lost it (it went offline: perhaps a reboot).
  void set_configured(bool configured) noexcept { status_.configured = configured; }
  // A setpoint was taken but the frame of its slot went to something else (a read-back, a
  // parameter write, an admin operation): a setpoint-triggered motor sends it in its next moment.
  [[nodiscard]] bool owes_command() const noexcept { return owes_command_; }
  // The frame of this slot is not expected to be answered: its silence is no missed reply.
  void forgo_reply() noexcept { awaiting_reply_ = false; }
  // A frame went out in this motor's slot and its reply has not come yet.
  [[nodiscard]] bool awaiting_reply() const noexcept { return awaiting_reply_; }
  void set_run_mode(std::int32_t mode) noexcept { status_.run_mode = mode; }
  void count_store() noexcept { ++status_.stores; }

  [[nodiscard]] const MotorStatus& status() const noexcept { return status_; }
  [[nodiscard]] const MotorState& state() const noexcept { return state_; }
  [[nodiscard]] const MotorSettings& settings() const noexcept { return settings_; }
  // A reloaded configuration's limits, command timeout and timeout action; from the next setpoint on.
  void update_limits(const MotorLimits& limits, int command_timeout_ms, TimeoutAction on_timeout,
                     float damp_kd) noexcept {
    settings_.limits = limits;
    settings_.command_timeout_ms = command_timeout_ms;
    settings_.on_timeout = on_timeout;
    settings_.damp_kd = damp_kd;
  }
  // A set-id moved the motor: every frame from now on goes to, and is expected from, `id`.
  void move_to(std::uint8_t id) noexcept {
    settings_.id = id;
    status_.can_id = id;
  }
  [[nodiscard]] MotorEventBuffer& events() noexcept { return events_; }

 private:
  // Every change of state goes through here; an event is recorded when the lifecycle clients see
  // changes. `value`, `expected` and `run_mode_read` go into that event.
  void enter(const MotorState& to, Reason reason, std::int64_t now_ns, float value = 0, float expected = 0,
             std::int32_t run_mode_read = run_mode::unknown) noexcept;
  // A fault: from any state but the e-stop (which keeps it, for after the release) and an open fault.
  void enter_fault(Reason reason, std::int64_t now_ns, float value = 0) noexcept;
  [[nodiscard]] bool estopped() const noexcept;
  [[nodiscard]] bool running() const noexcept {
    return status_.lifecycle == Lifecycle::enabled || status_.lifecycle == Lifecycle::timeout;
  }
  void begin_slot(std::int64_t now_ns, const Setpoint* fresh) noexcept;
  void take_setpoint(const Setpoint& limited, std::int64_t now_ns) noexcept;
  void time_out(std::int64_t now_ns) noexcept;
  void resume(std::int64_t now_ns) noexcept;
  void begin_switch(ControlMode mode, bool resume, std::int64_t now_ns) noexcept;
  void begin_enabling() noexcept;
  void alive(std::int64_t now_ns) noexcept;
  void on_feedback(const protocol::Feedback& fb, std::int64_t now_ns) noexcept;
  void on_param_read(const protocol::ParamReadReply& read, std::int64_t now_ns) noexcept;
  void watch_position(std::int64_t now_ns) noexcept;
  void report(Reason reason, std::int64_t now_ns, float value = 0, float expected = 0,
              std::uint16_t param = 0) noexcept;
  [[nodiscard]] float inside_limits(float position) const noexcept;
  [[nodiscard]] double can_timeout_ticks() const noexcept;
  // A timeout with on_timeout disable stopped the motor: it holds nothing and needs enabling again.
  [[nodiscard]] bool stopped_by_timeout() const noexcept {
    return status_.lifecycle == Lifecycle::timeout && settings_.on_timeout == TimeoutAction::disable;
  }

  // The frames (motor_frames.cpp).
  protocol::Message running_frame(std::int64_t now_ns) noexcept;
  protocol::Message switch_frame(motor_state::Switching& s, std::int64_t now_ns) noexcept;
  protocol::Message enabling_frame(motor_state::Enabling& e) noexcept;
  protocol::Message streaming_frame() noexcept;
  protocol::Message timeout_frame() noexcept;
  // The current firmware mode's "stay": CSP at `position`, velocity and current at 0, MIT hold or damp.
  [[nodiscard]] protocol::Message stay_frame(float position, bool hold) const noexcept;
  [[nodiscard]] protocol::Message mit_hold(float position) const noexcept;
  [[nodiscard]] protocol::Message write(std::uint16_t param, float value) const noexcept;
  [[nodiscard]] protocol::Message stop() const noexcept { return protocol::Stop{host_id_, settings_.id}; }
  [[nodiscard]] protocol::Message damp() const noexcept;
  [[nodiscard]] float velocity_limit() const noexcept;
  [[nodiscard]] float current_limit() const noexcept;

  MotorSettings settings_;
  std::uint8_t host_id_;
  MotorStatus status_;
  MotorEventBuffer events_;
  MotorState state_;
  Setpoint setpoint_;
  bool have_setpoint_ = false;
  bool owes_command_ = false;
  std::int64_t setpoint_ns_ = 0;
  float hold_position_ = 0;  // where a hold setpoint or the timeout holds
  bool awaiting_reply_ = false;
  bool silence_expected_ = false;
  // Streaming writes of limits go out only when they change.
  float written_limit_ = -1;
  float written_acceleration_ = -1;
  std::uint16_t rewrite_param_ = 0;  // a guarded parameter the audit found changed: written in the next slot
  FeedbackTrust trust_;
  ParamAudit audit_;
  PositionWatch position_watch_;
  DuplicateIdWatch duplicate_watch_;
};

}  // namespace robstride::core
