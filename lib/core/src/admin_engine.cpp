// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/admin_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include "robstride/can/frame_bits.hpp"
#include "robstride/core/reply_filters.hpp"

namespace robstride::core {

namespace rp = protocol;

namespace {

AdminDetail refusal_detail(EnableRefusal refusal) noexcept {
  switch (refusal) {
    case EnableRefusal::fault:
      return AdminDetail::motor_fault;
    case EnableRefusal::estop:
      return AdminDetail::estop_active;
    case EnableRefusal::offline:
      return AdminDetail::motor_offline;
    case EnableRefusal::not_configured:
      return AdminDetail::not_configured;
    case EnableRefusal::none:
      break;
  }
  return AdminDetail::none;
}

}  // namespace

AdminEngine::AdminEngine(std::vector<MotorChannel>& channels, std::vector<std::int64_t> periods_ns, AdminBusSide queues,
                         can::Port& port, ProbeSink& probes, MotorMoveSink& moves, std::uint8_t host_id,
                         std::uint32_t bitrate, double spare_load)
    : channels_(channels),
      periods_ns_(std::move(periods_ns)),
      port_(port),
      probes_(probes),
      moves_(moves),
      queues_(queues),
      // One probe and its answer per interval fits in what the control frames leave.
      scan_(static_cast<std::int64_t>(2.0 * can::kWorstCaseExtendedFrameBits * 1e9 /
                                      (bitrate * std::max(spare_load, 0.05)))),
      host_id_(host_id) {
  for (std::size_t i = 0; i < channels_.size() && i < ids_.size(); ++i) {
    const MotorSettings& m = channels_[i].settings();
    ids_[i] = m.id;
    flash_[i] = FlashGuard(std::int64_t{m.store_min_interval_ms} * 1'000'000, m.stores_per_hour);
  }
  reply_filters_.build(std::span<const std::uint8_t>(ids_.data(), std::min(channels_.size(), ids_.size())), host_id);
}

void AdminEngine::listen_to_every_id() noexcept { listening_to_every_id_ = port_.set_filters({}); }

std::int64_t AdminEngine::reply_timeout_ns(std::size_t motor) const noexcept {
  // The reply to a frame sent in a slot is due before the next slot; allow two.
  return std::max<std::int64_t>(2 * periods_ns_[motor], 2'000'000);
}

std::int64_t AdminEngine::next_due_ns() const noexcept {
  std::int64_t due = std::numeric_limits<std::int64_t>::max();
  for (const Urgent& slot : urgent_) {
    due = slot.active ? std::min(due, slot.deadline_ns) : due;
  }
  switch (kind_) {
    case Kind::frames:
      return waiting_ ? std::min(due, deadline_ns_) : due;
    case Kind::condition:
      return std::min(due, op_deadline_ns_);
    case Kind::scan:
      return std::min(due, scan_.next_due_ns());
    case Kind::idle:
      break;
  }
  return due;
}

void AdminEngine::step(std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  serve_live();
  serve_urgent(now_ns);
  if (kind_ == Kind::idle) {
    start_next(now_ns);
  }
  switch (kind_) {
    case Kind::frames:
      if (channels_[op_.motor].status().lifecycle == Lifecycle::offline) {
        finish(AdminStatus::timeout, AdminDetail::motor_offline);
      } else if (waiting_ && now_ns >= deadline_ns_) {
        waiting_ = false;  // send the step again in the motor's next free slot
        const AdminStep& step = plan_.steps[cursor_];
        if (++attempts_ < (step.check == AdminCheck::found_late ? kFoundLateAttempts : kAttempts)) {
          break;
        }
        if (step.check == AdminCheck::found_late) {
          finish(AdminStatus::timeout, AdminDetail::id_lost);  // never followed: nothing showed it moved
        } else if (step.expect == AdminExpect::silence) {
          advance();  // nothing answered, which is what this step waits for
        } else if (step.check == AdminCheck::same_uid) {
          // No answer from the new id: whether the old one still answers says what became of the motor.
          new_id_unanswered_ = true;
          advance();
        } else {
          finish(AdminStatus::timeout, AdminDetail::no_reply);
        }
      }
      break;
    case Kind::condition:
      check_condition(now_ns);
      break;
    case Kind::scan:
      scan_step(now_ns);
      break;
    case Kind::idle:
      break;
  }
}

void AdminEngine::start_next(std::int64_t now_ns) noexcept {
  if (holding_) {
    if (setup_due(held_.motor, now_ns)) {
      start_setup(held_.motor, now_ns);
    } else {
      holding_ = false;
      start(held_, now_ns, false);
    }
    return;
  }
  AdminRequest request;
  if (queues_.next_request(request)) {
    start(request, now_ns);
    return;
  }
  // A motor seen for the first time, or back from offline, gets its configuration.
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].status().lifecycle == Lifecycle::offline) {
      setup_.forget(i);
      continue;
    }
    if (setup_due(i, now_ns)) {
      start_setup(i, now_ns);
      return;
    }
  }
}

void AdminEngine::start_setup(std::size_t motor, std::int64_t now_ns) noexcept {
  AdminRequest configure;
  configure.op = AdminOp::configure;
  configure.motor = static_cast<std::uint8_t>(motor);
  start(configure, now_ns);
}

bool AdminEngine::setup_due(std::size_t motor, std::int64_t now_ns) const noexcept {
  return setup_.due(motor, channels_[motor].status(), now_ns) && channels_[motor].can_lend_slot();
}

void AdminEngine::start(const AdminRequest& request, std::int64_t now_ns, bool may_hold) noexcept {
  op_ = request;
  result_ = AdminResult{};
  result_.tag = request.tag;
  result_.op = request.op;
  result_.motor = request.motor;
  result_.param = request.param;
  result_.new_id = request.new_id;
  result_.protocol = request.protocol;
  plan_.count = 0;
  cursor_ = 0;
  attempts_ = 0;
  waiting_ = false;
  kind_ = Kind::frames;  // finish() below may end it at once
  if (request.op == AdminOp::scan) {
    if (!ScanRun::valid(request)) {
      finish(AdminStatus::rejected, AdminDetail::invalid_id);
      return;
    }
    kind_ = Kind::scan;
    listen_to_every_id();
    scan_.start(request, result_, now_ns);
    return;
  }
  if (request.motor >= channels_.size()) {
    finish(AdminStatus::rejected, AdminDetail::unknown_motor);
    return;
  }
  MotorChannel& channel = channels_[request.motor];
  const MotorStatus& status = channel.status();
  switch (request.op) {
    case AdminOp::enable: {
      if (request.order <= stopped_at_[request.motor]) {
        finish(AdminStatus::rejected, AdminDetail::superseded);
        return;
      }
      if (may_hold && setup_.startable(request.motor, status)) {
        held_ = request;  // asked for now, so the configuration need not wait out its pause
        holding_ = true;
        setup_.run_now(request.motor);
        kind_ = Kind::idle;
        return;
      }
      const EnableRefusal refusal = channel.request_enable();
      if (refusal != EnableRefusal::none) {
        finish(AdminStatus::rejected, refusal_detail(refusal));
        return;
      }
      kind_ = Kind::condition;
      op_deadline_ns_ = now_ns + kEnableTimeoutNs;
      return;
    }
    case AdminOp::set_mode:
      if (channel.settings().protocol == protocol::Protocol::mit && lacks_mit_frame(request)) {
        finish(AdminStatus::rejected, AdminDetail::not_in_mit_protocol);
        return;
      }
      channel.request_mode(request.mode);
      kind_ = Kind::condition;
      op_deadline_ns_ = now_ns + kEnableTimeoutNs;
      return;
    default:
      break;
  }
  if (status.lifecycle == Lifecycle::offline) {
    finish(AdminStatus::rejected, AdminDetail::motor_offline);
    return;
  }
  start_plan(request);
}

void AdminEngine::start_plan(const AdminRequest& request) noexcept {
  const MotorChannel& channel = channels_[request.motor];
  AdminTarget target;
  target.host_id = host_id_;
  target.motor = &channel.settings();
  target.state = is_enabled_state(channel.status().lifecycle) ? KnownState::enabled : KnownState::disabled;
  target.ids_in_use = std::span<const std::uint8_t>(ids_.data(), std::min(channels_.size(), ids_.size()));
  plan_admin(request, target, plan_);
  new_id_unanswered_ = false;
  if (request.op == AdminOp::write_param) {
    result_.value = request.value;
  }
  if (plan_.refused) {
    result_.param_error = plan_.refusal.param_error;
    result_.expected = plan_.refusal.expected;
    result_.has_range = plan_.refusal.has_range;
    result_.range_min = plan_.refusal.range_min;
    result_.range_max = plan_.refusal.range_max;
    finish(plan_.refusal.status, plan_.refusal.detail);
    return;
  }
  const auto steps_end = plan_.steps.begin() + static_cast<std::ptrdiff_t>(plan_.count);
  const bool stores = std::any_of(plan_.steps.begin(), steps_end,
                                  [](const AdminStep& step) { return step.expect == AdminExpect::save_ack; });
  if (stores) {
    const std::int64_t wait_ns = flash_[request.motor].take(now_ns_);
    if (wait_ns > 0) {
      result_.retry_in_ms = static_cast<std::uint32_t>((wait_ns + 999'999) / 1'000'000);
      finish(AdminStatus::busy, AdminDetail::flash_wear_guard);
      return;
    }
    channels_[request.motor].count_store();
    result_.stored = true;  // reported only with an ok status: the store's own acknowledgement came
  }
  if (plan_.needs_every_id) {
    listen_to_every_id();  // the answer comes from the new id
  }
}

bool AdminEngine::wants_slot(std::size_t motor) const noexcept {
  return kind_ == Kind::frames && !waiting_ && motor == op_.motor && channels_[motor].can_lend_slot();
}

bool AdminEngine::slot_answered_by(std::uint8_t id) const noexcept {
  const AdminStep& step = plan_.steps[cursor_];
  return step.expect != AdminExpect::silence && step.reply_from == id;
}

bool AdminEngine::awaits_silence_from(std::uint8_t id) const noexcept {
  const AdminStep& step = plan_.steps[cursor_];
  return kind_ == Kind::frames && step.expect == AdminExpect::silence && step.reply_from == id;
}

rp::Message AdminEngine::take_slot(std::int64_t now_ns) noexcept {
  const AdminStep& step = plan_.steps[cursor_];
  waiting_ = true;
  std::int64_t timeout_ns = reply_timeout_ns(op_.motor);
  if (step.expect == AdminExpect::save_ack) {
    timeout_ns = kSaveAckTimeoutNs;
  } else if (step.check == AdminCheck::found_late) {
    timeout_ns = std::max(timeout_ns, kFoundLateTimeoutNs);
  } else if (step.check == AdminCheck::same_uid) {
    // From the set-id on the motor may answer at the new id only: its old id's silence is expected
    // until the set-id ends, and must not make it offline (which would end the set-id unfollowed).
    channels_[op_.motor].expect_silence(true);
  }
  deadline_ns_ = now_ns + timeout_ns;
  return step.frame;
}

void AdminEngine::on_reply(std::uint8_t can_id, const rp::Message& reply, std::int64_t now_ns,
                           rp::Protocol spoken) noexcept {
  now_ns_ = now_ns;
  if (kind_ == Kind::scan) {
    if (spoken == rp::Protocol::mit) {
      scan_.on_mit_reply(can_id, reply, now_ns, result_);
    } else {
      scan_.on_reply(can_id, reply, now_ns, result_);
    }
    return;
  }
  if (kind_ != Kind::frames || !waiting_) {
    return;
  }
  if (op_.motor >= channels_.size() || spoken != channels_[op_.motor].settings().protocol) {
    return;  // a motor answers in its own protocol: a look-alike in the other is another node's
  }
  const AdminStep& step = plan_.steps[cursor_];
  if (!answers(step, can_id, reply)) {
    return;
  }
  const StepVerdict verdict = judge_reply(step, reply, result_);
  switch (verdict.outcome) {
    case StepOutcome::failed:
      if (new_id_unanswered_ && step.check == AdminCheck::moved_away) {
        finish(AdminStatus::motor_error, AdminDetail::id_ignored);
        return;
      }
      finish(result_.status, result_.detail);
      return;
    case StepOutcome::drift: {
      AdminResult drift;
      drift.tag = op_.tag;
      drift.op = op_.op;
      drift.status = AdminStatus::progress;
      drift.detail = AdminDetail::config_drift;
      drift.motor = op_.motor;
      drift.param = step.param;
      drift.value = verdict.value;
      drift.expected = step.expected;
      emit(drift);
      break;
    }
    case StepOutcome::done:
      if (step.check == AdminCheck::adopt_run_mode) {
        channels_[op_.motor].set_run_mode(static_cast<std::int32_t>(verdict.value));
      }
      if (step.check == AdminCheck::found_late) {
        new_id_unanswered_ = false;
        result_.detail = AdminDetail::id_found_late;
      }
      break;
  }
  advance();
}

void AdminEngine::advance() noexcept {
  ++cursor_;
  attempts_ = 0;
  waiting_ = false;
  if (cursor_ < plan_.count && plan_.steps[cursor_].check == AdminCheck::found_late && !new_id_unanswered_) {
    ++cursor_;  // the set-id was answered: nothing to look for
  }
  if (cursor_ >= plan_.count) {
    finish(AdminStatus::ok, result_.detail == AdminDetail::id_found_late ? result_.detail : AdminDetail::none);
  }
}

void AdminEngine::check_condition(std::int64_t now_ns) noexcept {
  const MotorStatus& s = channels_[op_.motor].status();
  const bool expired = now_ns >= op_deadline_ns_;
  switch (op_.op) {
    case AdminOp::enable:
      if (s.lifecycle == Lifecycle::enabled) {
        finish(AdminStatus::ok, AdminDetail::none);
      } else if (s.lifecycle == Lifecycle::fault) {
        finish(AdminStatus::motor_error, AdminDetail::motor_fault);
      } else if (s.lifecycle == Lifecycle::disabled && s.run_mode != run_mode_of(s.mode)) {
        finish(AdminStatus::motor_error, AdminDetail::mode_switch_failed);
      } else if (s.lifecycle == Lifecycle::estop || s.lifecycle == Lifecycle::offline || expired) {
        finish(AdminStatus::timeout,
               expired
                   ? AdminDetail::no_reply
                   : refusal_detail(s.lifecycle == Lifecycle::estop ? EnableRefusal::estop : EnableRefusal::offline));
      }
      return;
    case AdminOp::set_mode:
      if (s.lifecycle == Lifecycle::switching) {
        if (expired) {
          finish(AdminStatus::timeout, AdminDetail::no_reply);
        }
      } else if (s.run_mode == run_mode_of(op_.mode) || !s.configured || s.lifecycle == Lifecycle::fault ||
                 s.lifecycle == Lifecycle::estop || s.lifecycle == Lifecycle::offline) {
        finish(AdminStatus::ok, AdminDetail::none);  // switched, or recorded for the next enable
      } else {
        finish(AdminStatus::motor_error, AdminDetail::mode_switch_failed);
      }
      return;
    default:
      finish(AdminStatus::rejected, AdminDetail::none);
      return;
  }
}

void AdminEngine::scan_step(std::int64_t now_ns) noexcept {
  switch (scan_.step(now_ns, probes_, result_)) {
    case ScanRun::Tick::progress: {
      AdminResult progress = result_;
      progress.status = AdminStatus::progress;
      emit(progress);
      return;
    }
    case ScanRun::Tick::done:
      finish(AdminStatus::ok, AdminDetail::none);
      return;
    case ScanRun::Tick::waiting:
      return;
  }
}

void AdminEngine::finish(AdminStatus status, AdminDetail detail) noexcept {
  result_.status = status;
  result_.detail = detail;
  if (op_.op == AdminOp::set_id && op_.motor < channels_.size()) {
    channels_[op_.motor].expect_silence(false);
  }
  if (op_.op == AdminOp::configure && op_.motor < channels_.size()) {
    setup_finished(status);
  }
  if (op_.op == AdminOp::set_id && status == AdminStatus::ok) {
    follow_moved_motor();
  }
  if (listening_to_every_id_) {
    port_.set_filters(reply_filters_.view());
    listening_to_every_id_ = false;
  }
  emit(result_);
  kind_ = Kind::idle;
  waiting_ = false;
}

void AdminEngine::follow_moved_motor() noexcept {
  const std::size_t motor = op_.motor;
  const std::uint8_t from = ids_[motor];
  ids_[motor] = op_.new_id;
  reply_filters_.build(std::span<const std::uint8_t>(ids_.data(), std::min(channels_.size(), ids_.size())), host_id_);
  channels_[motor].move_to(op_.new_id);
  moves_.motor_moved(motor, from, op_.new_id);
}

void AdminEngine::setup_finished(AdminStatus status) noexcept {
  MotorChannel& channel = channels_[op_.motor];
  const SetupSchedule::Outcome outcome =
      setup_.finished(op_.motor, status, channel.settings().enable_on_start, now_ns_);
  if (status == AdminStatus::ok) {
    channel.set_configured(true);
    if (outcome.enable) {
      channel.request_enable();
    }
  }
  result_.retry_in_ms = outcome.retry_in_ms;
}

void AdminEngine::emit(const AdminResult& result) noexcept {
  if (!queues_.emit(result)) {
    ++results_dropped_;
  }
}

}  // namespace robstride::core
