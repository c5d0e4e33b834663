#include "direct_ops.hpp"

#include <algorithm>
#include <cmath>

namespace robstridectl {

namespace rp = robstride::protocol;
namespace core = robstride::core;
using core::AdminDetail;
using core::AdminOp;
using core::AdminResult;
using core::AdminStatus;

namespace {

bool same_value(double a, double b) noexcept { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); }

AdminResult& fail(AdminResult& r, AdminStatus status, AdminDetail detail) {
  r.status = status;
  r.detail = detail;
  return r;
}

bool status_reply(const rp::Message& m) {
  const auto* feedback = std::get_if<rp::Feedback>(&m);
  return feedback != nullptr && !feedback->active_report;
}

}  // namespace

DirectOps::DirectOps(DirectLink& link, DirectTarget target, bool any_can_timeout) : link_(link), target_(target) {
  envelope_.limits = core::limits_from_ranges(link.spec().ranges);
  envelope_.any_can_timeout = any_can_timeout;
}

rp::Message DirectOps::guarded(const rp::Message& frame) const noexcept {
  return core::guard_frame(frame, envelope_).frame;
}

AdminResult DirectOps::begin(AdminOp op, std::uint16_t param) const {
  AdminResult r;
  r.op = op;
  r.param = param;
  return r;
}

bool DirectOps::await_feedback(const rp::Message& request) {
  const auto reply = link_.exchange(guarded(request), target_.id, status_reply);
  if (reply) {
    feedback_ = std::get<rp::Feedback>(*reply);
  }
  return reply.has_value();
}

bool DirectOps::await_save_ack() {
  // The manual says type 2; motors in the field answer with a device-id frame.
  const auto reply = link_.exchange(rp::Save{target_.host_id, target_.id}, target_.id, [](const rp::Message& m) {
    return status_reply(m) || std::holds_alternative<rp::DeviceIdReply>(m);
  });
  return reply.has_value();
}

std::optional<double> DirectOps::read_value(std::uint16_t index, AdminResult& result) {
  const auto reply =
      link_.exchange(rp::ParamRead{target_.host_id, target_.id, index}, target_.id, [index](const rp::Message& m) {
        const auto* read = std::get_if<rp::ParamReadReply>(&m);
        return read != nullptr && read->index == index;
      });
  if (!reply) {
    fail(result, AdminStatus::timeout, AdminDetail::no_reply);
    return std::nullopt;
  }
  const auto& read = std::get<rp::ParamReadReply>(*reply);
  if (!read.ok()) {
    result.param = index;
    fail(result, AdminStatus::motor_error, AdminDetail::read_failed);
    return std::nullopt;
  }
  return rp::unpack_param_value(rp::find_parameter(index)->type, read.value);
}

bool DirectOps::write_value(std::uint16_t index, double value, AdminResult& result) {
  const rp::ParamInfo* info = rp::find_parameter(index);
  const auto packed = rp::pack_param_write(*info, link_.spec(), value);
  if (!packed.ok()) {
    result.param = index;
    result.param_error = packed.error_or(rp::ParamValueError::out_of_range);
    fail(result, AdminStatus::rejected, AdminDetail::invalid_value);
    return false;
  }
  if (!await_feedback(rp::ParamWrite{target_.host_id, target_.id, index, packed.value()})) {
    fail(result, AdminStatus::timeout, AdminDetail::no_reply);
    return false;
  }
  return true;
}

AdminResult DirectOps::read_param(std::uint16_t index) {
  AdminResult r = begin(AdminOp::read_param, index);
  if (rp::find_parameter(index) == nullptr) {
    return fail(r, AdminStatus::rejected, AdminDetail::unknown_parameter);
  }
  if (const auto value = read_value(index, r)) {
    r.value = *value;
  }
  return r;
}

AdminResult DirectOps::write_param(std::uint16_t index, double value, bool verify, bool store) {
  AdminResult r = begin(AdminOp::write_param, index);
  if (rp::find_parameter(index) == nullptr) {
    return fail(r, AdminStatus::rejected, AdminDetail::unknown_parameter);
  }
  r.value = value;
  if (!write_value(index, value, r)) {
    return r;
  }
  if (verify) {
    const auto back = read_value(index, r);
    if (!back) {
      return r;
    }
    r.value = *back;
    if (!same_value(*back, value)) {
      r.expected = value;
      return fail(r, AdminStatus::motor_error, AdminDetail::verify_mismatch);
    }
    r.verified = true;
  }
  if (store && !await_save_ack()) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  return r;
}

AdminResult DirectOps::zero(bool store) {
  AdminResult r = begin(AdminOp::zero);
  if (!await_feedback(rp::Stop{target_.host_id, target_.id}) ||
      !await_feedback(rp::SetZero{target_.host_id, target_.id})) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  // MotorBridge's convention: after a zero the motor reports -pi..pi, not 0..2pi.
  if (!write_value(rp::param_index::zero_sta, 1, r)) {
    return r;
  }
  const auto back = read_value(rp::param_index::zero_sta, r);
  if (!back) {
    return r;
  }
  if (!same_value(*back, 1)) {
    r.param = rp::param_index::zero_sta;
    r.value = *back;
    r.expected = 1;
    return fail(r, AdminStatus::motor_error, AdminDetail::verify_mismatch);
  }
  if (store && !await_save_ack()) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  return r;
}

AdminResult DirectOps::save() {
  AdminResult r = begin(AdminOp::save);
  if (!await_save_ack()) {
    fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  return r;
}

AdminResult DirectOps::enable() {
  AdminResult r = begin(AdminOp::enable);
  if (!await_feedback(rp::Enable{target_.host_id, target_.id})) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  if (feedback_->faults != 0) {
    return fail(r, AdminStatus::motor_error, AdminDetail::motor_fault);
  }
  return r;
}

AdminResult DirectOps::stop() {
  AdminResult r = begin(AdminOp::disable);
  if (!await_feedback(rp::Stop{target_.host_id, target_.id})) {
    fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  return r;
}

AdminResult DirectOps::clear_fault() {
  AdminResult r = begin(AdminOp::clear_fault);
  if (!await_feedback(rp::ClearFault{target_.host_id, target_.id})) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  if (feedback_->faults != 0) {
    return fail(r, AdminStatus::motor_error, AdminDetail::fault_persists);
  }
  return r;
}

AdminResult DirectOps::version() {
  AdminResult r = begin(AdminOp::version);
  const auto reply = link_.exchange(rp::VersionQuery{target_.host_id, target_.id}, target_.id,
                                    [](const rp::Message& m) { return std::holds_alternative<rp::VersionReply>(m); });
  if (!reply) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  r.version = std::get<rp::VersionReply>(*reply).version;
  return r;
}

AdminResult DirectOps::set_id(std::uint8_t new_id) {
  AdminResult r = begin(AdminOp::set_id);
  r.new_id = new_id;
  if (new_id < 1 || new_id > 127 || new_id == target_.id) {
    return fail(r, AdminStatus::rejected, AdminDetail::invalid_id);
  }
  if (!await_feedback(rp::Stop{target_.host_id, target_.id})) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  const auto reply = link_.exchange(
      rp::SetCanId{target_.host_id, target_.id, new_id, rp::Uid{}}, new_id,
      [](const rp::Message& m) { return std::holds_alternative<rp::DeviceIdReply>(m); }, 1);
  if (!reply) {
    return fail(r, AdminStatus::timeout, AdminDetail::no_reply);
  }
  target_.id = new_id;
  return r;
}

AdminResult DirectOps::set_run_mode(std::int32_t run_mode) {
  AdminResult r = begin(AdminOp::set_mode, rp::param_index::run_mode);
  for (int attempt = 0; attempt < 3; ++attempt) {
    r = begin(AdminOp::set_mode, rp::param_index::run_mode);
    if (!await_feedback(rp::Stop{target_.host_id, target_.id}) ||
        !write_value(rp::param_index::run_mode, run_mode, r)) {
      return r.status == AdminStatus::ok ? fail(r, AdminStatus::timeout, AdminDetail::no_reply) : r;
    }
    const auto back = read_value(rp::param_index::run_mode, r);
    if (!back) {
      return r;
    }
    if (same_value(*back, run_mode)) {
      r.value = *back;
      return r;
    }
  }
  return fail(r, AdminStatus::motor_error, AdminDetail::mode_switch_failed);
}

AdminResult DirectOps::scan(std::uint8_t first, std::uint8_t last, std::span<const std::uint8_t> host_ids,
                            std::chrono::milliseconds probe_timeout,
                            const std::function<void(const AdminResult&)>& progress) {
  AdminResult r = begin(AdminOp::scan);
  r.to_probe = static_cast<std::uint16_t>(static_cast<std::size_t>(last - first + 1) * host_ids.size());
  const auto record = [&](std::uint8_t id, std::uint8_t host, const rp::Uid& uid) {
    const bool known = std::any_of(r.found.begin(), r.found.begin() + r.found_count,
                                   [id](const core::ScanFound& f) { return f.id == id; });
    if (!known && id >= first && id <= last && r.found_count < r.found.size()) {
      r.found[r.found_count++] = core::ScanFound{id, host, uid};
    }
  };
  // An answer after its probe timed out still counts: the host waited too little, not the motor.
  link_.set_listener([&](std::uint8_t from, const rp::Message& m) {
    if (const auto* found = std::get_if<rp::DeviceIdReply>(&m)) {
      record(from, host_ids.front(), found->uid);
    }
  });
  for (int id = first; id <= last; ++id) {
    for (const std::uint8_t host : host_ids) {
      ++r.probed;
      const auto reply = link_.exchange(
          rp::GetDeviceId{host, static_cast<std::uint8_t>(id)}, static_cast<std::uint8_t>(id),
          [](const rp::Message& m) { return std::holds_alternative<rp::DeviceIdReply>(m); }, 1, probe_timeout);
      if (reply) {
        record(static_cast<std::uint8_t>(id), host, std::get<rp::DeviceIdReply>(*reply).uid);
        break;
      }
    }
    if (progress) {
      AdminResult step = r;
      step.status = AdminStatus::progress;
      progress(step);
    }
  }
  link_.listen(probe_timeout, [&](std::uint8_t from, const rp::Message& m) {
    if (const auto* found = std::get_if<rp::DeviceIdReply>(&m)) {
      record(from, host_ids.front(), found->uid);
    }
  });
  link_.set_listener({});
  std::sort(r.found.begin(), r.found.begin() + r.found_count,
            [](const core::ScanFound& a, const core::ScanFound& b) { return a.id < b.id; });
  return r;
}

bool DirectOps::write_now(std::uint16_t index, double value) {
  const rp::ParamInfo* info = rp::find_parameter(index);
  const auto packed = rp::pack_param_write(*info, link_.spec(), value);
  return packed.ok() && link_.send(guarded(rp::ParamWrite{target_.host_id, target_.id, index, packed.value()}));
}

bool DirectOps::mit(float position, float velocity, float kp, float kd, float torque) {
  return await_feedback(rp::MitCommand{target_.id, position, velocity, kp, kd, torque});
}

}  // namespace robstridectl
