// SPDX-License-Identifier: Apache-2.0
// Disables and clear-faults, which must never wait behind other clients'
// requests or a long operation (a scan, a save): taken at every step and acted
// on at once, up to kUrgentCapacity at a time, each ending when the motor's
// state shows it done. A reload's new limits, which must not wait either.
#include <algorithm>

#include "robstride/core/admin_engine.hpp"

namespace robstride::core {

void AdminEngine::serve_urgent(std::int64_t now_ns) noexcept {
  for (Urgent& slot : urgent_) {
    if (slot.active) {
      check_urgent(slot, now_ns);
    }
  }
  for (Urgent& slot : urgent_) {
    AdminRequest request;
    if (!slot.active && queues_.next_urgent(request)) {
      start_urgent(request, now_ns, slot);
    }
  }
}

void AdminEngine::serve_live() noexcept {
  AdminRequest request;
  while (queues_.next_live(request)) {
    AdminResult result;
    result.tag = request.tag;
    result.op = request.op;
    result.motor = request.motor;
    if (request.motor < channels_.size()) {
      channels_[request.motor].update_limits(request.limits, request.command_timeout_ms, request.on_timeout,
                                             request.damp_kd);
      result.status = AdminStatus::ok;
    } else {
      result.status = AdminStatus::rejected;
      result.detail = AdminDetail::unknown_motor;
    }
    emit(result);
  }
}

void AdminEngine::start_urgent(const AdminRequest& request, std::int64_t now_ns, Urgent& slot) noexcept {
  slot.request = request;
  slot.started_ns = now_ns;
  slot.deadline_ns = now_ns + kDisableTimeoutNs;
  slot.active = true;
  if (request.motor >= channels_.size()) {
    finish_urgent(slot, AdminStatus::rejected, AdminDetail::unknown_motor);
    return;
  }
  MotorChannel& channel = channels_[request.motor];
  if (request.op == AdminOp::disable) {
    stopped_at_[request.motor] = std::max(stopped_at_[request.motor], request.order);
    supersede_enable(request.motor);
    channel.request_disable();
    return;
  }
  setup_.run_now(request.motor);  // a failed configuration is tried again, at once
  if (channel.status().lifecycle != Lifecycle::fault) {
    finish_urgent(slot, AdminStatus::ok, AdminDetail::none);
    return;
  }
  channel.clear_fault();
}

void AdminEngine::check_urgent(Urgent& slot, std::int64_t now_ns) noexcept {
  const MotorStatus& s = channels_[slot.request.motor].status();
  const bool expired = now_ns >= slot.deadline_ns;
  if (slot.request.op == AdminOp::disable) {
    if (!is_enabled_state(s.lifecycle) && s.motor_mode == protocol::MotorMode::reset &&
        s.feedback_ns > slot.started_ns) {
      finish_urgent(slot, AdminStatus::ok, AdminDetail::none);
    } else if (expired) {
      finish_urgent(slot, AdminStatus::timeout, AdminDetail::no_reply);
    }
    return;
  }
  if (s.lifecycle != Lifecycle::fault) {
    finish_urgent(slot, AdminStatus::ok, AdminDetail::none);
  } else if (expired) {
    finish_urgent(slot, AdminStatus::motor_error, AdminDetail::fault_persists);
  }
}

void AdminEngine::on_estop() noexcept {
  const std::uint64_t submitted = queues_.orders_handed_out();
  for (std::size_t m = 0; m < channels_.size(); ++m) {
    stopped_at_[m] = std::max(stopped_at_[m], submitted);
    supersede_enable(m);
  }
}

void AdminEngine::supersede_enable(std::size_t motor) noexcept {
  if (holding_ && held_.motor == motor) {
    holding_ = false;  // the configuration it waited for still runs
    AdminResult result;
    result.tag = held_.tag;
    result.op = held_.op;
    result.motor = held_.motor;
    result.status = AdminStatus::rejected;
    result.detail = AdminDetail::superseded;
    emit(result);
  }
  if (kind_ == Kind::condition && op_.op == AdminOp::enable && op_.motor == motor) {
    finish(AdminStatus::rejected, AdminDetail::superseded);
  }
}

void AdminEngine::finish_urgent(Urgent& slot, AdminStatus status, AdminDetail detail) noexcept {
  AdminResult result;
  result.tag = slot.request.tag;
  result.op = slot.request.op;
  result.motor = slot.request.motor;
  result.status = status;
  result.detail = detail;
  emit(result);
  slot.active = false;
}

}  // namespace robstride::core
