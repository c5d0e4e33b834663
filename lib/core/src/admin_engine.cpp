#include "robstride/core/admin_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include "robstride/can/frame_bits.hpp"
#include "robstride/core/param_policy.hpp"
#include "robstride/core/reply_filters.hpp"
#include "robstride/protocol/codec.hpp"

namespace robstride::core {

namespace rp = protocol;

namespace {

constexpr std::uint16_t kRunModeIndex = rp::param_index::run_mode;
constexpr std::uint16_t kCanTimeoutIndex = rp::param_index::can_timeout;
constexpr std::uint16_t kZeroStaIndex = rp::param_index::zero_sta;

bool same_value(double a, double b) noexcept { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); }

bool is_enabled_state(Lifecycle l) noexcept {
  return l == Lifecycle::enabling || l == Lifecycle::enabled || l == Lifecycle::switching || l == Lifecycle::timeout;
}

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

AdminEngine::AdminEngine(std::vector<MotorChannel>& channels, std::vector<std::int64_t> periods_ns, can::Port& port,
                         ProbeSink& probes, std::uint8_t host_id, std::uint32_t bitrate, double spare_load)
    : channels_(channels),
      periods_ns_(std::move(periods_ns)),
      port_(port),
      probes_(probes),
      host_id_(host_id),
      // One probe and its answer per interval fits in what the control frames leave.
      probe_interval_ns_(static_cast<std::int64_t>(2.0 * can::kWorstCaseExtendedFrameBits * 1e9 /
                                                   (bitrate * std::max(spare_load, 0.05)))),
      requests_(kRequestCapacity),
      results_(kResultCapacity) {
  for (std::size_t i = 0; i < channels_.size() && i < reply_filters_.size(); ++i) {
    reply_filters_[i] = reply_filter(channels_[i].settings().id);
  }
}

bool AdminEngine::listens_for_host(std::uint8_t host_id) const noexcept {
  if (kind_ != Kind::scan) {
    return false;
  }
  const std::span<const std::uint8_t> asked(op_.host_ids.data(),
                                            std::min<std::size_t>(op_.host_id_count, op_.host_ids.size()));
  return std::find(asked.begin(), asked.end(), host_id) != asked.end();
}

void AdminEngine::listen_to_every_id() noexcept { listening_to_every_id_ = port_.set_filters({}); }

std::int64_t AdminEngine::reply_timeout_ns(std::size_t motor) const noexcept {
  // The reply to a frame sent in a slot is due before the next slot; allow two.
  return std::max<std::int64_t>(2 * periods_ns_[motor], 2'000'000);
}

std::int64_t AdminEngine::next_due_ns() const noexcept {
  switch (kind_) {
    case Kind::frames:
      return waiting_ ? deadline_ns_ : std::numeric_limits<std::int64_t>::max();
    case Kind::condition:
      return op_deadline_ns_;
    case Kind::scan:
      return waiting_ ? deadline_ns_ : next_probe_ns_;
    case Kind::idle:
      break;
  }
  return std::numeric_limits<std::int64_t>::max();
}

void AdminEngine::step(std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  if (kind_ == Kind::idle) {
    start_next(now_ns);
  }
  switch (kind_) {
    case Kind::frames:
      if (channels_[op_.motor].status().lifecycle == Lifecycle::offline) {
        finish(AdminStatus::timeout, AdminDetail::motor_offline);
      } else if (waiting_ && now_ns >= deadline_ns_) {
        waiting_ = false;  // send the step again in the motor's next free slot
        if (++attempts_ >= kAttempts) {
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
  if (requests_.try_pop(request)) {
    start(request, now_ns);
    return;
  }
  // A motor seen for the first time, or back from offline, gets its configuration.
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].status().lifecycle == Lifecycle::offline) {
      setup_blocked_[i] = false;
      setup_retry_at_ns_[i] = 0;
      setup_backoff_ns_[i] = 0;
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

bool AdminEngine::setup_startable(std::size_t motor) const noexcept {
  const MotorStatus& s = channels_[motor].status();
  return !s.configured && !setup_blocked_[motor] && s.lifecycle == Lifecycle::disabled && s.replies > 0;
}

bool AdminEngine::setup_due(std::size_t motor, std::int64_t now_ns) const noexcept {
  return setup_startable(motor) && now_ns >= setup_retry_at_ns_[motor] && channels_[motor].can_lend_slot();
}

void AdminEngine::start(const AdminRequest& request, std::int64_t now_ns, bool may_hold) noexcept {
  op_ = request;
  result_ = AdminResult{};
  result_.tag = request.tag;
  result_.op = request.op;
  result_.motor = request.motor;
  result_.param = request.param;
  result_.new_id = request.new_id;
  started_ns_ = now_ns;
  step_count_ = 0;
  cursor_ = 0;
  attempts_ = 0;
  waiting_ = false;
  kind_ = Kind::frames;  // finish() below may end it at once
  if (request.op == AdminOp::scan) {
    const bool ids_ok = request.scan_first >= 1 && request.scan_first <= request.scan_last && request.scan_last <= 127;
    if (!ids_ok || request.host_id_count == 0 || request.host_id_count > request.host_ids.size()) {
      finish(AdminStatus::rejected, AdminDetail::invalid_id);
      return;
    }
    kind_ = Kind::scan;
    listen_to_every_id();
    scan_id_ = request.scan_first;
    scan_host_ = 0;
    next_probe_ns_ = now_ns;
    result_.to_probe = static_cast<std::uint16_t>(request.scan_last - request.scan_first + 1);
    return;
  }
  if (request.motor >= channels_.size()) {
    finish(AdminStatus::rejected, AdminDetail::unknown_motor);
    return;
  }
  MotorChannel& channel = channels_[request.motor];
  if (request.op == AdminOp::set_limits) {
    channel.update_limits(request.limits, request.command_timeout_ms, request.on_timeout, request.damp_kd);
    finish(AdminStatus::ok, AdminDetail::none);
    return;
  }
  const MotorStatus& status = channel.status();
  const bool needs_disabled = request.op == AdminOp::zero || request.op == AdminOp::save ||
                              request.op == AdminOp::set_id || request.op == AdminOp::configure;
  if (needs_disabled && is_enabled_state(status.lifecycle)) {
    finish(AdminStatus::rejected, AdminDetail::motor_enabled);
    return;
  }
  switch (request.op) {
    case AdminOp::enable: {
      if (may_hold && setup_startable(request.motor)) {
        held_ = request;  // asked for now, so the configuration need not wait out its pause
        holding_ = true;
        setup_retry_at_ns_[request.motor] = 0;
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
    case AdminOp::disable:
      channel.request_disable();
      kind_ = Kind::condition;
      op_deadline_ns_ = now_ns + kDisableTimeoutNs;
      return;
    case AdminOp::clear_fault:
      setup_blocked_[request.motor] = false;  // a failed configuration is tried again, at once
      setup_retry_at_ns_[request.motor] = 0;
      if (status.lifecycle != Lifecycle::fault) {
        finish(AdminStatus::ok, AdminDetail::none);
        return;
      }
      channel.clear_fault();
      kind_ = Kind::condition;
      op_deadline_ns_ = now_ns + kDisableTimeoutNs;
      return;
    case AdminOp::set_mode:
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
  plan(request);
}

void AdminEngine::plan(const AdminRequest& request) noexcept {
  const MotorChannel& channel = channels_[request.motor];
  const MotorSettings& settings = channel.settings();
  const std::uint8_t host = host_id_;
  const std::uint8_t id = settings.id;
  const std::int64_t timeout = reply_timeout_ns(request.motor);
  switch (request.op) {
    case AdminOp::read_param:
      if (rp::find_parameter(request.param) == nullptr) {
        finish(AdminStatus::rejected, AdminDetail::unknown_parameter);
        return;
      }
      add_read(request.param, Check::none, 0);
      return;
    case AdminOp::write_param: {
      const rp::ParamInfo* info = rp::find_parameter(request.param);
      if (info == nullptr) {
        finish(AdminStatus::rejected, AdminDetail::unknown_parameter);
        return;
      }
      const ParamWriteVerdict verdict =
          check_param_write(*info, request.value, settings, is_enabled_state(channel.status().lifecycle));
      if (verdict.detail != AdminDetail::none) {
        result_.param_error = verdict.value_error;
        result_.value = request.value;
        result_.expected = verdict.bound;
        finish(AdminStatus::rejected, verdict.detail);
        return;
      }
      add_write(request.param, request.value);
      result_.value = request.value;
      if (request.verify) {
        add_read(request.param, Check::verify, request.value);
      }
      if (request.store) {
        add_frame(rp::Save{host, id}, Expect::save_ack, kSaveAckTimeoutNs);
      }
      return;
    }
    case AdminOp::zero:
      add_frame(rp::SetZero{host, id}, Expect::feedback, timeout);
      add_write(kZeroStaIndex, 1);
      add_read(kZeroStaIndex, Check::verify, 1);
      if (request.store) {
        add_frame(rp::Save{host, id}, Expect::save_ack, kSaveAckTimeoutNs);
      }
      return;
    case AdminOp::save:
      add_frame(rp::Save{host, id}, Expect::save_ack, kSaveAckTimeoutNs);
      return;
    case AdminOp::set_id: {
      bool taken = false;
      for (const MotorChannel& other : channels_) {
        taken = taken || other.settings().id == request.new_id;
      }
      if (request.new_id < 1 || request.new_id > 127 || taken) {
        finish(AdminStatus::rejected, AdminDetail::invalid_id);
        return;
      }
      listen_to_every_id();  // the answer comes from the new id
      add_frame(rp::SetCanId{host, id, request.new_id, rp::Uid{}}, Expect::device_id, timeout);
      return;
    }
    case AdminOp::version:
      add_frame(rp::VersionQuery{host, id}, Expect::version, timeout);
      return;
    case AdminOp::configure: {
      const double ticks = std::round(rp::can_timeout_ticks(settings.motor_can_timeout_ms));
      add_write(kCanTimeoutIndex, ticks);
      add_read(kCanTimeoutIndex, Check::verify, ticks);
      for (std::size_t k = 0; k < settings.params.size() && k < kMaxParamsPerMotor; ++k) {
        const rp::ParamInfo* info = rp::find_parameter(std::string_view(settings.params[k].first));
        if (info == nullptr) {
          finish(AdminStatus::rejected, AdminDetail::unknown_parameter);
          return;
        }
        add_read(info->index, Check::drift, settings.params[k].second);
        add_write(info->index, settings.params[k].second);
        add_read(info->index, Check::verify, settings.params[k].second);
      }
      const auto mode = static_cast<double>(run_mode_of(settings.mode));
      add_write(kRunModeIndex, mode);
      add_read(kRunModeIndex, Check::adopt_run_mode, mode);
      return;
    }
    default:
      finish(AdminStatus::rejected, AdminDetail::none);
      return;
  }
}

void AdminEngine::add_frame(const rp::Message& frame, Expect expect, std::int64_t timeout_ns) noexcept {
  if (step_count_ < kMaxSteps) {
    steps_[step_count_++] = Step{frame, expect, Check::none, 0, 0, timeout_ns};
  }
}

void AdminEngine::add_write(std::uint16_t param, double value) noexcept {
  const rp::ParamInfo* info = rp::find_parameter(param);
  const auto bytes = rp::pack_param_value(info->type, value);
  const MotorChannel& channel = channels_[op_.motor];
  add_frame(rp::ParamWrite{host_id_, channel.settings().id, param, bytes.value_or(rp::ParamBytes{})}, Expect::feedback,
            reply_timeout_ns(op_.motor));
}

void AdminEngine::add_read(std::uint16_t param, Check check, double expected) noexcept {
  const MotorChannel& channel = channels_[op_.motor];
  add_frame(rp::ParamRead{host_id_, channel.settings().id, param}, Expect::read, reply_timeout_ns(op_.motor));
  if (step_count_ > 0) {
    Step& s = steps_[step_count_ - 1];
    s.check = check;
    s.param = param;
    s.expected = expected;
  }
}

bool AdminEngine::wants_slot(std::size_t motor) const noexcept {
  return kind_ == Kind::frames && !waiting_ && motor == op_.motor && channels_[motor].can_lend_slot();
}

rp::Message AdminEngine::take_slot(std::int64_t now_ns) noexcept {
  waiting_ = true;
  deadline_ns_ = now_ns + steps_[cursor_].timeout_ns;
  return steps_[cursor_].frame;
}

void AdminEngine::on_reply(std::uint8_t can_id, const rp::Message& reply, std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  if (kind_ == Kind::scan) {
    if (const auto* found = std::get_if<rp::DeviceIdReply>(&reply)) {
      record_found(can_id, found->uid, now_ns);
    }
    return;
  }
  if (kind_ != Kind::frames || !waiting_) {
    return;
  }
  const Step& step = steps_[cursor_];
  const std::uint8_t expected_id = step.expect == Expect::device_id ? op_.new_id : channels_[op_.motor].settings().id;
  if (can_id != expected_id) {
    return;
  }
  const auto* feedback = std::get_if<rp::Feedback>(&reply);
  const bool status_reply = feedback != nullptr && !feedback->active_report;
  switch (step.expect) {
    case Expect::feedback:
      if (status_reply) {
        advance();
      }
      return;
    case Expect::save_ack:
      // The manual says type 2; motors in the field answer with a device-id frame.
      if (status_reply || std::holds_alternative<rp::DeviceIdReply>(reply)) {
        advance();
      }
      return;
    case Expect::device_id:
      if (std::holds_alternative<rp::DeviceIdReply>(reply)) {
        advance();
      }
      return;
    case Expect::version:
      if (const auto* version = std::get_if<rp::VersionReply>(&reply)) {
        result_.version = version->version;
        advance();
      }
      return;
    case Expect::read:
      if (const auto* read = std::get_if<rp::ParamReadReply>(&reply); read != nullptr && read->index == step.param) {
        on_read(*read);
      }
      return;
  }
}

void AdminEngine::record_found(std::uint8_t can_id, const rp::Uid& uid, std::int64_t now_ns) noexcept {
  // A late answer (after its probe timed out) still counts: the host waited too little, not the motor.
  if (can_id < op_.scan_first || can_id > op_.scan_last || can_id > scan_id_) {
    return;
  }
  for (std::size_t k = 0; k < result_.found_count; ++k) {
    if (result_.found[k].id == can_id) {
      return;
    }
  }
  if (result_.found_count < result_.found.size()) {
    const std::uint8_t host = can_id == scan_id_ ? op_.host_ids[scan_host_] : op_.host_ids[0];
    result_.found[result_.found_count++] = ScanFound{can_id, host, uid};
  }
  if (can_id == scan_id_ && waiting_) {
    waiting_ = false;
    scan_host_ = 0;
    ++scan_id_;
    next_probe_ns_ = std::max(next_probe_ns_, now_ns);
  }
}

void AdminEngine::on_read(const rp::ParamReadReply& reply) noexcept {
  const Step& step = steps_[cursor_];
  if (!reply.ok()) {
    result_.param = step.param;
    finish(AdminStatus::motor_error, AdminDetail::read_failed);
    return;
  }
  const double value = rp::unpack_param_value(rp::find_parameter(step.param)->type, reply.value);
  switch (step.check) {
    case Check::none:
      result_.value = value;
      break;
    case Check::verify:
    case Check::adopt_run_mode:
      result_.value = value;
      if (!same_value(value, step.expected)) {
        result_.param = step.param;
        result_.expected = step.expected;
        finish(AdminStatus::motor_error, AdminDetail::verify_mismatch);
        return;
      }
      result_.verified = true;
      if (step.check == Check::adopt_run_mode) {
        channels_[op_.motor].set_run_mode(static_cast<std::int32_t>(value));
      }
      break;
    case Check::drift:
      if (!same_value(value, step.expected)) {
        AdminResult drift;
        drift.tag = op_.tag;
        drift.op = op_.op;
        drift.status = AdminStatus::progress;
        drift.detail = AdminDetail::config_drift;
        drift.motor = op_.motor;
        drift.param = step.param;
        drift.value = value;
        drift.expected = step.expected;
        emit(drift);
      }
      break;
  }
  advance();
}

void AdminEngine::advance() noexcept {
  ++cursor_;
  attempts_ = 0;
  waiting_ = false;
  if (cursor_ >= step_count_) {
    finish(AdminStatus::ok, AdminDetail::none);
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
    case AdminOp::disable:
      if (!is_enabled_state(s.lifecycle) && s.motor_mode == rp::MotorMode::reset && s.feedback_ns > started_ns_) {
        finish(AdminStatus::ok, AdminDetail::none);
      } else if (expired) {
        finish(AdminStatus::timeout, AdminDetail::no_reply);
      }
      return;
    case AdminOp::clear_fault:
      if (s.lifecycle != Lifecycle::fault) {
        finish(AdminStatus::ok, AdminDetail::none);
      } else if (expired) {
        finish(AdminStatus::motor_error, AdminDetail::fault_persists);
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
  if (waiting_ && now_ns >= deadline_ns_) {
    waiting_ = false;
    if (++scan_host_ >= op_.host_id_count) {
      scan_host_ = 0;
      ++scan_id_;
    }
  }
  if (waiting_ || now_ns < next_probe_ns_) {
    return;
  }
  if (scan_id_ > op_.scan_last) {
    std::sort(result_.found.begin(), result_.found.begin() + result_.found_count,
              [](const ScanFound& a, const ScanFound& b) { return a.id < b.id; });
    finish(AdminStatus::ok, AdminDetail::none);
    return;
  }
  if (probes_.send_probe(rp::GetDeviceId{op_.host_ids[scan_host_], scan_id_})) {
    ++probes_sent_;
  }
  ++result_.probed;
  waiting_ = true;
  deadline_ns_ = now_ns + kProbeTimeoutNs;
  next_probe_ns_ = now_ns + probe_interval_ns_;
  if (result_.probed % 16 == 0) {
    AdminResult progress = result_;
    progress.status = AdminStatus::progress;
    emit(progress);
  }
}

void AdminEngine::finish(AdminStatus status, AdminDetail detail) noexcept {
  result_.status = status;
  result_.detail = detail;
  if (op_.op == AdminOp::configure && op_.motor < channels_.size()) {
    setup_finished(status);
  }
  if (listening_to_every_id_) {
    port_.set_filters(
        std::span<const can::CanFilter>(reply_filters_.data(), std::min(channels_.size(), reply_filters_.size())));
    listening_to_every_id_ = false;
  }
  emit(result_);
  kind_ = Kind::idle;
  waiting_ = false;
}

void AdminEngine::setup_finished(AdminStatus status) noexcept {
  const std::size_t m = op_.motor;
  MotorChannel& channel = channels_[m];
  if (status == AdminStatus::ok) {
    channel.set_configured(true);
    if (channel.settings().enable_on_start && !started_once_[m]) {
      channel.request_enable();
    }
    started_once_[m] = true;
    setup_backoff_ns_[m] = 0;
  } else if (status == AdminStatus::timeout) {
    setup_backoff_ns_[m] = std::clamp(2 * setup_backoff_ns_[m], kSetupRetryFirstNs, kSetupRetryMaxNs);
    setup_retry_at_ns_[m] = now_ns_ + setup_backoff_ns_[m];
    result_.retry_in_ms = static_cast<std::uint32_t>(setup_backoff_ns_[m] / 1'000'000);
  } else {
    setup_blocked_[m] = true;  // until it goes offline, or a clear-fault asks again
  }
}

void AdminEngine::emit(const AdminResult& result) noexcept {
  if (!results_.try_push(result)) {
    ++results_dropped_;
  }
}

}  // namespace robstride::core
