// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/admin_plan.hpp"

#include <algorithm>
#include <cmath>

#include "robstride/core/motor_channel.hpp"
#include "robstride/core/param_policy.hpp"
#include "robstride/protocol/firmware.hpp"

namespace robstride::core {

namespace rp = protocol;
namespace index = rp::param_index;

namespace {

// Appends steps to a plan; a plan that would overflow is refused rather than cut short.
class Planner {
 public:
  Planner(const AdminTarget& target, AdminPlan& plan) noexcept
      : plan_(plan), host_(target.host_id), id_(target.motor->id) {}

  void frame(const rp::Message& frame, AdminExpect expect, std::uint8_t reply_from = 0,
             AdminCheck check = AdminCheck::none) noexcept {
    if (plan_.refused) {
      return;
    }
    if (plan_.count >= plan_.steps.size()) {
      refuse(AdminStatus::rejected, AdminDetail::none);
      return;
    }
    plan_.steps[plan_.count++] = AdminStep{frame, expect, check, 0, 0, reply_from == 0 ? id_ : reply_from};
  }
  void write(std::uint16_t param, double value) noexcept {
    const rp::ParamInfo* info = rp::find_parameter(param);
    const auto bytes = rp::pack_param_value(info->type, value);
    frame(rp::ParamWrite{host_, id_, param, bytes.value_or(rp::ParamBytes{})}, AdminExpect::written);
    if (!plan_.refused) {
      plan_.steps[plan_.count - 1].param = param;
    }
  }
  void read(std::uint16_t param, AdminCheck check, double expected) noexcept {
    frame(rp::ParamRead{host_, id_, param}, AdminExpect::read);
    if (!plan_.refused) {
      AdminStep& step = plan_.steps[plan_.count - 1];
      step.check = check;
      step.param = param;
      step.expected = expected;
    }
  }
  void status_frame(const rp::Message& message, AdminCheck check = AdminCheck::none) noexcept {
    frame(message, AdminExpect::status);
    if (!plan_.refused) {
      plan_.steps[plan_.count - 1].check = check;
    }
  }
  void stop() noexcept { status_frame(rp::Stop{host_, id_}); }
  void save() noexcept { frame(rp::Save{host_, id_}, AdminExpect::save_ack); }
  void refuse(AdminStatus status, AdminDetail detail) noexcept {
    plan_.refused = true;
    plan_.count = 0;
    plan_.refusal.status = status;
    plan_.refusal.detail = detail;
  }
  [[nodiscard]] std::uint8_t host() const noexcept { return host_; }
  [[nodiscard]] std::uint8_t id() const noexcept { return id_; }

 private:
  AdminPlan& plan_;
  std::uint8_t host_;
  std::uint8_t id_;
};

bool needs_disabled_motor(const AdminRequest& request) noexcept {
  switch (request.op) {
    case AdminOp::zero:
    case AdminOp::save:
    case AdminOp::set_id:
    case AdminOp::set_protocol:
    case AdminOp::configure:
      return true;
    default:
      return false;
  }
}

void plan_write(const AdminRequest& request, const AdminTarget& target, Planner& p, AdminPlan& plan) noexcept {
  const rp::ParamInfo* info = rp::find_parameter(request.param);
  if (info == nullptr) {
    p.refuse(AdminStatus::rejected, AdminDetail::unknown_parameter);
    return;
  }
  const ParamWriteVerdict verdict =
      check_param_write(*info, request.value, *target.motor, target.state == KnownState::enabled, target.unguarded);
  plan.refusal.value = request.value;
  if (verdict.detail != AdminDetail::none) {
    plan.refusal.param_error = verdict.value_error;
    plan.refusal.expected = verdict.bound;
    if (const auto range = rp::param_range(*info, target.motor->spec);
        range && verdict.detail == AdminDetail::invalid_value) {
      plan.refusal.has_range = true;
      plan.refusal.range_min = range->min;
      plan.refusal.range_max = range->max;
    }
    p.refuse(AdminStatus::rejected, verdict.detail);
    return;
  }
  if (info->param_class == rp::ParamClass::zero_frame && target.state == KnownState::unknown) {
    p.stop();
  }
  p.write(request.param, request.value);
  if (request.verify) {
    p.read(request.param, AdminCheck::verify, request.value);
  }
  if (request.store) {
    p.save();
  }
}

void plan_configure(const MotorSettings& motor, Planner& p) noexcept {
  const double ticks = std::round(rp::can_timeout_ticks(motor.motor_can_timeout_ms));
  p.write(index::can_timeout, ticks);
  p.read(index::can_timeout, AdminCheck::verify, ticks);
  if (motor.params.size() > kMaxParamsPerMotor) {
    p.refuse(AdminStatus::rejected, AdminDetail::none);
    return;
  }
  for (const auto& [name, value] : motor.params) {
    const rp::ParamInfo* info = rp::find_parameter(std::string_view(name));
    if (info == nullptr) {
      p.refuse(AdminStatus::rejected, AdminDetail::unknown_parameter);
      return;
    }
    p.read(info->index, AdminCheck::drift, value);
    p.write(info->index, value);
    p.read(info->index, AdminCheck::verify, value);
  }
  const auto mode = static_cast<double>(run_mode_of(motor.mode));
  p.write(index::run_mode, mode);
  p.read(index::run_mode, AdminCheck::adopt_run_mode, mode);
}

}  // namespace

bool lacks_mit_frame(const AdminRequest& request) noexcept {
  switch (request.op) {
    case AdminOp::version:
    case AdminOp::set_id:
      return true;
    case AdminOp::set_mode:
      return request.mode == ControlMode::current;
    default:
      return false;
  }
}

void plan_admin(const AdminRequest& request, const AdminTarget& target, AdminPlan& plan) noexcept {
  plan.count = 0;
  plan.refused = false;
  plan.needs_every_id = false;
  plan.refusal = AdminResult{};
  Planner p(target, plan);
  if (needs_disabled_motor(request) && target.state == KnownState::enabled) {
    p.refuse(AdminStatus::rejected, AdminDetail::motor_enabled);
    return;
  }
  const bool mit = target.motor->protocol == rp::Protocol::mit;
  if (mit && lacks_mit_frame(request)) {
    p.refuse(AdminStatus::rejected, AdminDetail::not_in_mit_protocol);
    return;
  }
  const bool may_be_running = target.state == KnownState::unknown;
  switch (request.op) {
    case AdminOp::read_param:
      if (rp::find_parameter(request.param) == nullptr) {
        p.refuse(AdminStatus::rejected, AdminDetail::unknown_parameter);
        return;
      }
      p.read(request.param, AdminCheck::none, 0);
      return;
    case AdminOp::write_param:
      plan_write(request, target, p, plan);
      return;
    case AdminOp::zero:
      if (may_be_running) {
        p.stop();
      }
      if (mit) {
        p.read(index::run_mode, AdminCheck::not_position_mode, rp::run_mode::csp);
      }
      p.status_frame(rp::SetZero{p.host(), p.id()});
      // MotorBridge's convention: after a zero the motor reports -pi..pi, not 0..2pi.
      p.write(index::zero_sta, 1);
      p.read(index::zero_sta, AdminCheck::verify, 1);
      if (request.store) {
        p.save();
      }
      return;
    case AdminOp::save:
      p.save();
      return;
    case AdminOp::set_id: {
      const bool taken = request.new_id == p.id() || std::find(target.ids_in_use.begin(), target.ids_in_use.end(),
                                                               request.new_id) != target.ids_in_use.end();
      if (request.new_id < 1 || request.new_id > 127 || taken) {
        p.refuse(AdminStatus::rejected, AdminDetail::invalid_id);
        return;
      }
      if (may_be_running) {
        p.stop();
      }
      // The motor's uid first: the answer from the new id must carry it. Two motors on one id would both
      // obey every command sent to it: a device the configuration does not list may already answer there.
      // A node that sniffed the uid can forge that answer, so the motor counts as moved only once its old
      // id is silent too.
      p.frame(rp::GetDeviceId{p.host(), p.id()}, AdminExpect::device_id, p.id(), AdminCheck::record_uid);
      p.frame(rp::GetDeviceId{p.host(), request.new_id}, AdminExpect::silence, request.new_id);
      p.frame(rp::SetCanId{p.host(), p.id(), request.new_id, rp::Uid{}}, AdminExpect::device_id, request.new_id,
              AdminCheck::same_uid);
      p.frame(rp::GetDeviceId{p.host(), p.id()}, AdminExpect::silence, p.id(), AdminCheck::moved_away);
      // Only when the set-id's own answer never came (lost on a busy bus): ask the new id again, for longer.
      p.frame(rp::GetDeviceId{p.host(), request.new_id}, AdminExpect::device_id, request.new_id,
              AdminCheck::found_late);
      plan.needs_every_id = true;
      return;
    }
    case AdminOp::version:
      p.frame(rp::VersionQuery{p.host(), p.id()}, AdminExpect::version);
      return;
    case AdminOp::set_protocol:
      if (request.protocol != rp::Protocol::private_can && request.protocol != rp::Protocol::mit) {
        p.refuse(AdminStatus::rejected, AdminDetail::invalid_value);  // CANopen: nothing here speaks it
        return;
      }
      if (may_be_running) {
        p.stop();
      }
      // Answered with the uid (type 0; MIT response 2), from the motor's id, in the protocol it speaks now.
      p.frame(rp::SetProtocol{p.host(), p.id(), request.protocol}, AdminExpect::device_id);
      return;
    case AdminOp::configure:
      plan_configure(*target.motor, p);
      return;
    case AdminOp::enable:
      p.status_frame(rp::Enable{p.host(), p.id()}, AdminCheck::no_fault);
      return;
    case AdminOp::disable:
      p.stop();
      return;
    case AdminOp::clear_fault:
      p.status_frame(rp::ClearFault{p.host(), p.id()}, AdminCheck::fault_cleared);
      return;
    case AdminOp::set_mode: {
      // The firmware ignores a run_mode write while the motor is enabled.
      const auto mode = static_cast<double>(run_mode_of(request.mode));
      p.stop();
      p.write(index::run_mode, mode);
      p.read(index::run_mode, AdminCheck::mode_switched, mode);
      return;
    }
    case AdminOp::scan:
    case AdminOp::set_limits:
      break;
  }
  p.refuse(AdminStatus::rejected, AdminDetail::none);
}

bool answers(const AdminStep& step, std::uint8_t from, const rp::Message& reply) noexcept {
  if (from != step.reply_from) {
    return false;
  }
  const auto* feedback = std::get_if<rp::Feedback>(&reply);
  const bool status_reply = feedback != nullptr && !feedback->active_report;
  switch (step.expect) {
    case AdminExpect::status:
      return status_reply;
    case AdminExpect::written: {
      const auto* echo = std::get_if<rp::ParamWriteEcho>(&reply);
      return status_reply || (echo != nullptr && echo->index == step.param);
    }
    case AdminExpect::save_ack:
      return status_reply || std::holds_alternative<rp::DeviceIdReply>(reply);
    case AdminExpect::device_id:
      return std::holds_alternative<rp::DeviceIdReply>(reply);
    case AdminExpect::version:
      return std::holds_alternative<rp::VersionReply>(reply);
    case AdminExpect::silence:
      return true;
    case AdminExpect::read: {
      const auto* read = std::get_if<rp::ParamReadReply>(&reply);
      return read != nullptr && read->index == step.param;
    }
  }
  return false;
}

namespace {

StepVerdict fail(AdminResult& result, AdminStatus status, AdminDetail detail) noexcept {
  result.status = status;
  result.detail = detail;
  return StepVerdict{StepOutcome::failed, result.value};
}

StepVerdict judge_status(const AdminStep& step, const rp::Message& reply, AdminResult& result) noexcept {
  const auto* feedback = std::get_if<rp::Feedback>(&reply);
  const bool faulted = feedback != nullptr && feedback->faults != 0;
  if (faulted && step.check == AdminCheck::no_fault) {
    return fail(result, AdminStatus::motor_error, AdminDetail::motor_fault);
  }
  if (faulted && step.check == AdminCheck::fault_cleared) {
    return fail(result, AdminStatus::motor_error, AdminDetail::fault_persists);
  }
  return {};
}

StepVerdict judge_read(const AdminStep& step, const rp::ParamReadReply& read, AdminResult& result) noexcept {
  if (!read.ok()) {
    result.param = step.param;
    return fail(result, AdminStatus::motor_error, AdminDetail::read_failed);
  }
  const double value = rp::unpack_param_value(rp::find_parameter(step.param)->type, read.value);
  switch (step.check) {
    case AdminCheck::not_position_mode:
      if (same_param_value(value, step.expected)) {
        return fail(result, AdminStatus::rejected, AdminDetail::zero_in_position_mode);
      }
      break;
    case AdminCheck::drift:
      return StepVerdict{same_param_value(value, step.expected) ? StepOutcome::done : StepOutcome::drift, value};
    case AdminCheck::verify:
    case AdminCheck::adopt_run_mode:
    case AdminCheck::mode_switched:
      result.value = value;
      if (!same_param_value(value, step.expected)) {
        result.param = step.param;
        result.expected = step.expected;
        return fail(
            result, AdminStatus::motor_error,
            step.check == AdminCheck::mode_switched ? AdminDetail::mode_switch_failed : AdminDetail::verify_mismatch);
      }
      result.verified = true;
      break;
    case AdminCheck::none:
    case AdminCheck::no_fault:
    case AdminCheck::fault_cleared:
    case AdminCheck::record_uid:
    case AdminCheck::same_uid:
    case AdminCheck::moved_away:
    case AdminCheck::found_late:
      result.value = value;
      break;
  }
  return StepVerdict{StepOutcome::done, value};
}

}  // namespace

StepVerdict judge_reply(const AdminStep& step, const rp::Message& reply, AdminResult& result) noexcept {
  switch (step.expect) {
    case AdminExpect::status:
    case AdminExpect::written:
      return judge_status(step, reply, result);
    case AdminExpect::read:
      if (const auto* read = std::get_if<rp::ParamReadReply>(&reply)) {
        return judge_read(step, *read, result);
      }
      break;
    case AdminExpect::version:
      if (const auto* version = std::get_if<rp::VersionReply>(&reply)) {
        result.version = version->version;
      }
      break;
    case AdminExpect::silence:
      if (step.check == AdminCheck::moved_away) {
        return fail(result, AdminStatus::motor_error, AdminDetail::id_not_moved);
      }
      return fail(result, AdminStatus::rejected, AdminDetail::id_answered);
    case AdminExpect::device_id:
      if (const auto* device = std::get_if<rp::DeviceIdReply>(&reply)) {
        if (step.check == AdminCheck::record_uid) {
          result.uid = device->uid;
        } else if ((step.check == AdminCheck::same_uid || step.check == AdminCheck::found_late) &&
                   device->uid != result.uid) {
          return fail(result, AdminStatus::motor_error, AdminDetail::uid_mismatch);
        }
      }
      break;
    case AdminExpect::save_ack:
      break;
  }
  return {};
}

bool ScanTally::record(AdminResult& result, const ScanFound& found) const noexcept {
  if (found.id < first_ || found.id > last_ || result.found_count >= result.found.size()) {
    return false;
  }
  const auto end = result.found.begin() + result.found_count;
  if (std::any_of(result.found.begin(), end,
                  [&found](const ScanFound& f) { return f.id == found.id && f.protocol == found.protocol; })) {
    return false;
  }
  result.found[result.found_count++] = found;
  return true;
}

void ScanTally::sort(AdminResult& result) noexcept {
  std::sort(result.found.begin(), result.found.begin() + result.found_count,
            [](const ScanFound& a, const ScanFound& b) { return a.id < b.id; });
}

bool same_param_value(double a, double b) noexcept { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); }

}  // namespace robstride::core
