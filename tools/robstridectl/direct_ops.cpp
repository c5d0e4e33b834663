// SPDX-License-Identifier: Apache-2.0
#include "direct_ops.hpp"

#include <memory>

#include "robstride/core/admin_engine.hpp"
#include "robstride/core/admin_plan.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/core/scan_run.hpp"

namespace robstridectl {

namespace rp = robstride::protocol;
namespace core = robstride::core;
using core::AdminDetail;
using core::AdminOp;
using core::AdminRequest;
using core::AdminResult;
using core::AdminStatus;

namespace {

AdminRequest request_of(AdminOp op, std::uint16_t param = 0, double value = 0) {
  AdminRequest r;
  r.op = op;
  r.param = param;
  r.value = value;
  return r;
}

bool status_reply(const rp::Message& m) {
  const auto* feedback = std::get_if<rp::Feedback>(&m);
  return feedback != nullptr && !feedback->active_report;
}

}  // namespace

DirectOps::DirectOps(DirectLink& link, DirectTarget target, bool unguarded)
    : link_(link), target_(target), unguarded_(unguarded) {
  motor_.id = target.id;
  motor_.spec = link.spec();
  motor_.protocol = link.protocol();
  motor_.limits = core::limits_from_ranges(motor_.spec.ranges);
  envelope_.limits = motor_.limits;
  envelope_.any_can_timeout = unguarded;
}

std::optional<rp::Message> DirectOps::exchange(const rp::Message& frame, std::uint8_t from,
                                               const DirectLink::Accept& accept, int attempts) {
  auto reply = link_.exchange(core::guard_frame(frame, envelope_).frame, from, accept, attempts);
  if (reply && status_reply(*reply)) {
    feedback_ = std::get<rp::Feedback>(*reply);
  }
  return reply;
}

AdminResult DirectOps::run(const AdminRequest& request) {
  AdminResult r;
  r.op = request.op;
  r.param = request.param;
  r.new_id = request.new_id;
  r.protocol = request.protocol;
  if (request.op == AdminOp::write_param) {
    r.value = request.value;
  }
  core::AdminTarget target;
  target.host_id = target_.host_id;
  target.motor = &motor_;
  target.state = core::KnownState::unknown;
  target.unguarded = unguarded_;
  const auto plan = std::make_unique<core::AdminPlan>();
  core::plan_admin(request, target, *plan);
  if (plan->refused) {
    r.status = plan->refusal.status;
    r.detail = plan->refusal.detail;
    r.param_error = plan->refusal.param_error;
    r.expected = plan->refusal.expected;
    r.has_range = plan->refusal.has_range;
    r.range_min = plan->refusal.range_min;
    r.range_max = plan->refusal.range_max;
    return r;
  }
  bool new_id_unanswered = false;  // the set-id's own answer never came: its old id and a later probe say more
  for (std::size_t k = 0; k < plan->count; ++k) {
    const core::AdminStep& step = plan->steps[k];
    if (step.check == core::AdminCheck::found_late && !new_id_unanswered) {
      continue;  // the set-id was answered
    }
    // A set-id that took answers from the new id only: a second send would go to nobody.
    const int attempts = step.expect == core::AdminExpect::device_id ? 1 : 3;
    const auto reply = exchange(
        step.frame, step.reply_from, [&step](const rp::Message& m) { return core::answers(step, step.reply_from, m); },
        step.check == core::AdminCheck::found_late ? core::AdminEngine::kFoundLateAttempts : attempts);
    if (!reply && step.expect == core::AdminExpect::silence) {
      continue;  // nothing answered at the probed id: it is free
    }
    if (!reply && step.check == core::AdminCheck::same_uid) {
      new_id_unanswered = true;
      continue;
    }
    if (reply && new_id_unanswered && step.check == core::AdminCheck::moved_away) {
      r.status = AdminStatus::motor_error;
      r.detail = AdminDetail::id_ignored;
      return r;
    }
    if (!reply) {
      r.status = AdminStatus::timeout;
      r.detail = step.check == core::AdminCheck::found_late ? AdminDetail::id_lost : AdminDetail::no_reply;
      return r;
    }
    if (core::judge_reply(step, *reply, r).outcome == core::StepOutcome::failed) {
      return r;
    }
    if (step.check == core::AdminCheck::found_late) {
      r.detail = AdminDetail::id_found_late;
    }
    r.stored = r.stored || step.expect == core::AdminExpect::save_ack;  // its acknowledgement came
    r.stopped_first = r.stopped_first || (request.op != AdminOp::disable && request.op != AdminOp::set_mode &&
                                          std::holds_alternative<rp::Stop>(step.frame));
  }
  if (request.op == AdminOp::set_id) {
    target_.id = request.new_id;
    motor_.id = request.new_id;
  }
  return r;
}

AdminResult DirectOps::read_param(std::uint16_t index) { return run(request_of(AdminOp::read_param, index)); }

AdminResult DirectOps::write_param(std::uint16_t index, double value, bool verify, bool store) {
  AdminRequest r = request_of(AdminOp::write_param, index, value);
  r.verify = verify;
  r.store = store;
  return run(r);
}

AdminResult DirectOps::zero(bool store) {
  AdminRequest r = request_of(AdminOp::zero);
  r.store = store;
  return run(r);
}

AdminResult DirectOps::save() { return run(request_of(AdminOp::save)); }

AdminResult DirectOps::enable() { return run(request_of(AdminOp::enable)); }

AdminResult DirectOps::stop() { return run(request_of(AdminOp::disable)); }

AdminResult DirectOps::set_mode(core::ControlMode mode) {
  AdminRequest request = request_of(AdminOp::set_mode, rp::param_index::run_mode);
  request.mode = mode;
  AdminResult r;
  for (int attempt = 0; attempt < 3; ++attempt) {
    r = run(request);
    if (r.detail != AdminDetail::mode_switch_failed) {
      break;
    }
  }
  return r;
}

AdminResult DirectOps::scan(std::uint8_t first, std::uint8_t last, std::span<const std::uint8_t> host_ids,
                            core::ScanProtocols protocols, std::chrono::milliseconds probe_timeout,
                            const std::function<void(const AdminResult&)>& progress) {
  AdminResult r;
  r.op = AdminOp::scan;
  const bool private_probes = protocols != core::ScanProtocols::mit_only;
  const bool mit_probes = protocols != core::ScanProtocols::private_only;
  const std::size_t per_id = (private_probes ? host_ids.size() : 0) + (mit_probes ? 1 : 0);
  r.to_probe = static_cast<std::uint16_t>(static_cast<std::size_t>(last - first + 1) * per_id);
  const core::ScanTally tally(first, last);
  const auto late_answer = [&](std::uint8_t from, const rp::Message& m, rp::Protocol spoken) {
    if (const auto* found = std::get_if<rp::DeviceIdReply>(&m);
        found != nullptr && spoken == rp::Protocol::private_can) {
      tally.record(r, core::ScanFound{from, host_ids.front(), found->uid, spoken});
    } else if (core::is_mit_scan_answer(m) && spoken == rp::Protocol::mit) {
      tally.record(r, core::ScanFound{from, 0, {}, spoken});
    }
  };
  link_.set_listener(late_answer);
  for (int id = first; id <= last; ++id) {
    const auto motor = static_cast<std::uint8_t>(id);
    bool found = false;
    for (const std::uint8_t host : private_probes ? host_ids : std::span<const std::uint8_t>{}) {
      ++r.probed;
      const auto reply = link_.exchange(
          rp::GetDeviceId{host, motor}, motor,
          [](const rp::Message& m) { return std::holds_alternative<rp::DeviceIdReply>(m); }, 1, probe_timeout,
          rp::Protocol::private_can);
      if (reply) {
        tally.record(r, core::ScanFound{motor, host, std::get<rp::DeviceIdReply>(*reply).uid});
        found = true;
        break;
      }
    }
    if (mit_probes && !found) {
      ++r.probed;
      const auto host = host_ids.empty() ? target_.host_id : host_ids.front();
      if (link_.exchange(core::mit_scan_probe(host, motor), motor, core::is_mit_scan_answer, 1, probe_timeout,
                         rp::Protocol::mit)) {
        tally.record(r, core::ScanFound{motor, 0, {}, rp::Protocol::mit});
      }
    }
    if (progress) {
      AdminResult step = r;
      step.status = AdminStatus::progress;
      progress(step);
    }
  }
  link_.listen(probe_timeout, late_answer);
  link_.set_listener({});
  core::ScanTally::sort(r);
  return r;
}

bool DirectOps::set_reference(std::uint16_t index, double value) {
  const auto packed = rp::pack_param_value(rp::find_parameter(index)->type, value);
  return packed.ok() &&
         exchange(rp::ParamWrite{target_.host_id, target_.id, index, packed.value()}, target_.id, status_reply)
             .has_value();
}

bool DirectOps::mit(float position, float velocity, float kp, float kd, float torque) {
  return exchange(rp::MitCommand{target_.id, position, velocity, kp, kd, torque}, target_.id, status_reply).has_value();
}

}  // namespace robstridectl
