// SPDX-License-Identifier: Apache-2.0
#include "publisher.hpp"

#include <algorithm>
#include <ctime>

#include "bridge_qos.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/dds/wire.hpp"
#include "to_idl.hpp"

namespace robstride::dds {

namespace {

// A request whose result never came (a result queue overflowed) is forgotten after this:
// longer than the longest operation (a scan of every id, 120 s).
constexpr std::int64_t kAwaitingExpiryNs = 150'000'000'000;

std::vector<const core::BusSettings*> settings_of(const std::vector<core::BusOutbox>& outboxes) {
  std::vector<const core::BusSettings*> out;
  out.reserve(outboxes.size());
  for (const core::BusOutbox& o : outboxes) {
    out.push_back(&o.settings());
  }
  return out;
}

}  // namespace

Publisher::Publisher(const BridgeSettings& settings, Participant& participant, const PublisherTopics& topics,
                     const std::string& announcement, std::vector<core::BusOutbox> outboxes, BusObserver* observer,
                     NoteChannel& notes, FinishedTags& finished, GuardCondition& wake_intake)
    : state_writer_(participant, topics.state, state_writer_qos(settings.state_rate_hz, announcement)),
      reply_writer_(participant, topics.reply, announced(qos::reply, announcement)),
      parameters_writer_(participant, topics.parameters, announced(qos::parameters, announcement)),
      diagnostics_writer_(participant, topics.diagnostics, announced(qos::diagnostics, announcement)),
      events_writer_(participant, topics.events, announced(qos::events, announcement)),
      outboxes_(std::move(outboxes)),
      observer_(observer),
      notes_(notes),
      finished_(finished),
      wake_intake_(wake_intake),
      parameters_(settings_of(outboxes_)),
      diagnostics_period_ns_(static_cast<std::int64_t>(1e9 / settings.diagnostics_rate_hz)),
      state_quiet_ns_(qos::state_deadline(settings.state_rate_hz) / 2),
      state_sequence_(outboxes_.size(), 0),
      last_state_ns_(outboxes_.size(), 0),
      cycle_pending_(outboxes_.size(), false),
      state_cap_(outboxes_.size(), StateRateCap(static_cast<std::int64_t>(1e9 / settings.state_rate_hz))),
      state_age_(outboxes_.size()) {
  for (const core::BusOutbox& outbox : outboxes_) {
    fds_.push_back(pollfd{outbox.cycle_signal().fd(), POLLIN, 0});
  }
  fds_.push_back(pollfd{notes_.ready().fd(), POLLIN, 0});
  fds_.push_back(pollfd{stop_signal_.fd(), POLLIN, 0});
}

void Publisher::run() {
  std::int64_t next_diagnostics = MonotonicClock().now_ns() + diagnostics_period_ns_;
  while (!stopping_.load(std::memory_order_acquire)) {
    core::fault_point(kPublisherThread);
    wait(next_diagnostics);
    const std::int64_t now = MonotonicClock().now_ns();
    const bool diagnostics_due = now >= next_diagnostics;
    if (diagnostics_due) {
      next_diagnostics += diagnostics_period_ns_ * (1 + (now - next_diagnostics) / diagnostics_period_ns_);
    }
    take_notes(now);
    publish_once(diagnostics_due, now, false);
  }
  const std::int64_t now = MonotonicClock().now_ns();
  take_notes(now);
  publish_once(true, now, true);
}

void Publisher::wait(std::int64_t next_diagnostics_ns) {
  std::int64_t deadline = next_diagnostics_ns;
  for (std::size_t b = 0; b < outboxes_.size(); ++b) {
    deadline = std::min(deadline, cycle_pending_[b] ? state_cap_[b].due_ns() : last_state_ns_[b] + state_quiet_ns_);
  }
  for (pollfd& fd : fds_) {
    fd.revents = 0;
  }
  const std::int64_t left = std::max<std::int64_t>(0, deadline - MonotonicClock().now_ns());
  constexpr std::int64_t kNsPerSecond = 1'000'000'000;
  const timespec timeout{static_cast<time_t>(left / kNsPerSecond), static_cast<long>(left % kNsPerSecond)};
  if (ppoll(fds_.data(), fds_.size(), &timeout, nullptr) <= 0) {
    return;
  }
  for (std::size_t b = 0; b < outboxes_.size(); ++b) {
    if (fds_[b].revents != 0) {
      outboxes_[b].cycle_signal().lower();
      cycle_pending_[b] = true;
    }
  }
}

void Publisher::take_notes(std::int64_t now_ns) {
  notes_.ready().lower();  // before taking: a note sent from now on wakes the next wait
  IntakeNote note;
  while (notes_.take(note)) {
    on_note(note, now_ns);
  }
}

void Publisher::on_note(IntakeNote& note, std::int64_t now_ns) {
  switch (note.kind) {
    case IntakeNote::Kind::reply:
      awaiting_.erase(note.tag);
      write_reply(note.client_id, note.request_id, nullptr, note.status, note.message);
      return;
    case IntakeNote::Kind::awaiting:
      awaiting_[note.tag] = Awaiting{std::move(note.client_id), note.request_id, note.request, now_ns};
      return;
    case IntakeNote::Kind::event:
      break;
  }
  write_event(note.bus, note.motor, note.event_kind, note.message);
  if (observer_ == nullptr) {
    return;
  }
  if (note.log == IntakeNote::Log::refused) {
    observer_->on_refused(note.message);
  } else if (note.log == IntakeNote::Log::audit) {
    observer_->on_audit(note.message);
  }
}

void Publisher::write_event(const std::string& bus, const std::string& motor, EventKind kind,
                            const std::string& message) {
  msg::Event out{};
  set_text(out.bus, bus);
  set_text(out.motor, motor);
  set_text(out.kind, event_kind_name(kind));
  set_text(out.message, message);
  out.wall_ns = wall_clock_ns();
  count_write(events_writer_, out);
}

void Publisher::write_reply(const std::string& client_id, std::uint64_t request_id, const core::AdminResult* r,
                            std::uint8_t status, const std::string& message) {
  msg::Reply out{};
  set_text(out.client_id, client_id);
  out.request_id = request_id;
  out.status = status;
  set_text(out.message, message);
  std::vector<msg::FoundMotor> found;
  if (r != nullptr) {
    found.resize(r->found_count);
    for (std::size_t k = 0; k < found.size(); ++k) {
      found[k].id = r->found[k].id;
      found[k].host_id = r->found[k].host_id;
      std::copy(r->found[k].uid.begin(), r->found[k].uid.end(), std::begin(found[k].uid));
      found[k].protocol = wire::to_wire(r->found[k].protocol);
    }
    out.param = r->param;
    out.value = r->value;
    out.expected = r->expected;
    std::copy(r->version.parts.begin(), r->version.parts.end(), std::begin(out.version));
    out.probed = r->probed;
    out.to_probe = r->to_probe;
    point_at(out.found, found);
  }
  count_write(reply_writer_, out);
  ++replies_;
}

void Publisher::take_results(std::size_t b, std::int64_t now_ns) {
  core::BusOutbox& outbox = outboxes_[b];
  core::AdminResult result;
  while (outbox.take_result(result)) {
    auto it = result.tag == 0 ? awaiting_.end() : awaiting_.find(result.tag);
    if (result.tag != 0 && it == awaiting_.end()) {
      // The intake sends a request's note before it submits the request, so by now it is here.
      take_notes(now_ns);
      it = awaiting_.find(result.tag);
    }
    const bool known = it != awaiting_.end();
    if (known) {
      const std::string name = result.op == core::AdminOp::scan ? outbox.settings().name : motor_name(b, result.motor);
      write_reply(it->second.client_id, it->second.request_id, &result, wire::to_wire(result.status),
                  core::describe(result, name));
    }
    if (result.op == core::AdminOp::configure && result.status != core::AdminStatus::ok &&
        result.status != core::AdminStatus::progress) {
      write_event(outbox.settings().name, motor_name(b, result.motor), EventKind::setup_failed,
                  core::describe(result, motor_name(b, result.motor)));
    }
    if (result.detail == core::AdminDetail::config_drift) {
      write_event(outbox.settings().name, motor_name(b, result.motor), EventKind::config_drift,
                  core::describe(result, motor_name(b, result.motor)));
    }
    parameters_.learn(b, result, known ? &it->second.request : nullptr);
    if (known && result.status != core::AdminStatus::progress) {
      awaiting_.erase(it);
      if (finished_.try_push(result.tag)) {
        wake_intake_.trigger();  // it hands on the bus's next request
      }
    }
    if (observer_ != nullptr) {
      observer_->on_result(b, result);
    }
  }
  std::erase_if(awaiting_, [now_ns](const auto& entry) { return now_ns - entry.second.since_ns > kAwaitingExpiryNs; });
}

void Publisher::publish_state(std::size_t b, std::int64_t now_ns) {
  const core::BusSnapshot& snapshot = outboxes_[b].snapshot();
  msg::BusState out{};
  to_state(outboxes_[b].settings(), snapshot, ++state_sequence_[b], state_motors_, out);
  count_write(state_writer_, out);
  if (out.newest_feedback_ns > 0) {
    state_age_[b].add(MonotonicClock().now_ns() - out.newest_feedback_ns);
  }
  ++state_samples_;
  last_state_ns_[b] = now_ns;
  state_cap_[b].spend();
  cycle_pending_[b] = false;
  if (observer_ != nullptr) {
    observer_->on_snapshot(b, snapshot);
  }
}

void Publisher::publish_once(bool diagnostics_due, std::int64_t now_ns, bool flush) {
  for (std::size_t b = 0; b < outboxes_.size(); ++b) {
    core::BusOutbox& outbox = outboxes_[b];
    const std::string& bus_name = outbox.settings().name;
    core::BusMotorEvent event;
    while (outbox.take_event(event)) {
      write_event(bus_name, motor_name(b, event.motor), event_kind(event.event), core::describe(event.event));
      if (observer_ != nullptr) {
        observer_->on_event(b, event);
      }
    }
    can::BusEvent port_event;
    while (outbox.take_port_event(port_event)) {
      write_event(bus_name, "", EventKind::bus, can::describe_bus_event(port_event));
      if (observer_ != nullptr) {
        observer_->on_port_event(b, port_event);
      }
    }
    take_results(b, now_ns);
    state_cap_[b].accrue(now_ns);
    const bool state_due =
        flush || (cycle_pending_[b] && state_cap_[b].allows()) || now_ns >= last_state_ns_[b] + state_quiet_ns_;
    // Only a fresh snapshot is published: a stalled bus thread must look stalled to every client.
    // Diagnostics read the newest snapshot taken (at most the quiet interval old) and take one of
    // their own only before the first: a state sample taken for them would spend the credit of the
    // next completed cycle, which then waited for credit, up to a period, on a bus whose cycles
    // come at the cap.
    if ((state_due || (diagnostics_due && last_state_ns_[b] == 0)) && outbox.take_snapshot()) {
      publish_state(b, now_ns);
    }
    if (diagnostics_due) {
      msg::BusDiagnostics out{};
      to_diagnostics(outbox.settings(), outbox.snapshot(), diagnostics_motors_, out);
      const core::LatenessSummary age = state_age_[b].summary();
      out.state_age_p50_ns = age.p50_ns;
      out.state_age_p99_ns = age.p99_ns;
      out.state_age_max_ns = age.max_ns;
      state_age_[b].reset();
      count_write(diagnostics_writer_, out);
    }
  }
  if (parameters_.dirty() && !parameters_.publish(parameters_writer_)) {
    ++write_failures_;
  }
}

}  // namespace robstride::dds
