// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "robstride/core/admin.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/protocol/messages.hpp"

namespace robstride::core {

// The frames of one admin operation and what answers each: planned once here,
// executed by the daemon's bus thread (AdminEngine, one step per lent slot) and by
// robstridectl --direct (one exchange per step), so both send the same frames and
// apply the same checks.

// What answers a step.
enum class AdminExpect : std::uint8_t {
  status,     // a type-2 status reply (not an active report)
  written,    // a parameter write's answer: a status reply, or on the MIT protocol the write's echo
  read,       // the type-17 reply for the step's parameter
  save_ack,   // the manual says type 2; motors in the field answer with a device-id frame: either
  device_id,  // a type-0 reply (set-id: from the new id)
  version,    // the type-4 reply carrying the firmware version
  silence,    // nothing, 3 times: any answer from `reply_from` fails the operation (id_answered)
};

// What is checked in the answer.
enum class AdminCheck : std::uint8_t {
  none,
  verify,             // the value read equals `expected`: else verify_mismatch
  drift,              // a value other than `expected` is reported as config_drift, then overwritten
  adopt_run_mode,     // verify, and the executor records the run mode the motor is now in
  mode_switched,      // verify, but a mismatch is mode_switch_failed
  no_fault,           // the status reply shows no fault: else motor_fault
  fault_cleared,      // the status reply shows no fault: else fault_persists
  record_uid,         // device_id: the executor keeps the uid (AdminResult::uid)
  same_uid,           // device_id: the uid equals the one recorded: else uid_mismatch
  moved_away,         // silence: an answer means the motor did not move (id_not_moved), not id_answered
  found_late,         // device_id, asked only when the set-id went unanswered: same_uid, and the motor moved
  not_position_mode,  // read run_mode: csp fails the operation (zero_in_position_mode)
};

struct AdminStep {
  protocol::Message frame;
  AdminExpect expect = AdminExpect::status;
  AdminCheck check = AdminCheck::none;
  std::uint16_t param = 0;
  double expected = 0;
  std::uint8_t reply_from = 0;  // the CAN id the answer comes from
};

// What the planner knows of the motor's state: the daemon knows it; direct mode does not.
enum class KnownState : std::uint8_t { disabled, enabled, unknown };

struct AdminTarget {
  std::uint8_t host_id = 0xFD;
  const MotorSettings* motor = nullptr;  // id, model, limits, params, watchdog
  KnownState state = KnownState::unknown;
  std::span<const std::uint8_t> ids_in_use;  // set-id refuses these
  bool unguarded = false;                    // robstridectl --direct --disable-owned-param-guard
};

inline constexpr std::size_t kMaxAdminSteps = 128;
// canTimeout (write, read), run_mode (write, read), and three steps per configured parameter.
inline constexpr std::size_t kMaxParamsPerMotor = (kMaxAdminSteps - 4) / 3;

struct AdminPlan {
  std::array<AdminStep, kMaxAdminSteps> steps{};
  std::size_t count = 0;
  // Not planned, with the reason in status/detail (and param_error, value, expected); nothing to send.
  bool refused = false;
  AdminResult refusal;
  // The answer comes from an id the port's per-motor filters drop (set-id).
  bool needs_every_id = false;
};

// Plans `request` for `target`. Parameter writes pass check_param_write; zero,
// save, set-id and zero-frame writes are refused on an enabled motor and begin
// with a stop where the state is unknown (a running motor whose zero moves under
// it jumps). enable, disable, clear_fault and set_mode are lifecycle changes the
// daemon's MotorChannel makes; planned here as the frames an executor without a
// lifecycle sends. Scans are not planned: see ScanTally.
void plan_admin(const AdminRequest& request, const AdminTarget& target, AdminPlan& plan) noexcept;

// What the MIT protocol has no frame for (mit_bridge.hpp): the version query, set-id, current mode.
// Refused for an MIT-protocol motor before anything is sent.
[[nodiscard]] bool lacks_mit_frame(const AdminRequest& request) noexcept;

// The reply predicate: `reply`, from CAN id `from`, is the answer `step` waits for.
[[nodiscard]] bool answers(const AdminStep& step, std::uint8_t from, const protocol::Message& reply) noexcept;

enum class StepOutcome : std::uint8_t {
  done,    // go on with the next step
  drift,   // go on; the motor's value (`value`) differed from the configuration's
  failed,  // the operation ends: `result` says why
};

struct StepVerdict {
  StepOutcome outcome = StepOutcome::done;
  double value = 0;  // a read's value
};

// Applies the step's check to a reply that answers() it, recording in `result`
// what the operation reports (value, verified, version, the failure).
StepVerdict judge_reply(const AdminStep& step, const protocol::Message& reply, AdminResult& result) noexcept;

// A scan's answers: each id once, inside the asked range; in id order once sorted.
class ScanTally {
 public:
  ScanTally(std::uint8_t first, std::uint8_t last) noexcept : first_(first), last_(last) {}
  // False when the id is outside the range, already found, or no room is left.
  bool record(AdminResult& result, const ScanFound& found) const noexcept;
  static void sort(AdminResult& result) noexcept;

 private:
  std::uint8_t first_;
  std::uint8_t last_;
};

// Both values equal within float rounding: what a parameter read back is compared with.
[[nodiscard]] bool same_param_value(double a, double b) noexcept;

}  // namespace robstride::core
