// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/bus_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>
#include <utility>

#include "robstride/can/frame_bits.hpp"
#include "robstride/core/bus_budget.hpp"
#include "robstride/core/frame_guard.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/identifier.hpp"

namespace robstride::core {

namespace {

// Frames after which the motor reports positions in another frame: its trusted track starts again.
bool moves_position_frame(const protocol::Message& m) noexcept {
  if (std::holds_alternative<protocol::SetZero>(m)) {
    return true;
  }
  const auto* write = std::get_if<protocol::ParamWrite>(&m);
  return write != nullptr &&
         (write->index == protocol::param_index::zero_sta || write->index == protocol::param_index::add_offset);
}

std::vector<SlotTiming> timings_of(const BusSettings& settings) {
  std::vector<SlotTiming> timings;
  for (const auto& m : settings.motors) {
    timings.push_back(SlotTiming{clock_rate_hz(m), m.rate_hz});
  }
  return timings;
}

}  // namespace

BusLoop::BusLoop(const BusSettings& settings, can::Port& port, std::int64_t start_ns)
    : settings_(settings),
      port_(port),
      schedule_(timings_of(settings), start_ns, settings.schedule),
      snapshots_(std::make_unique<rt::TripleBuffer<BusSnapshot>>()),
      events_(std::make_unique<rt::FixedSpscQueue<BusMotorEvent, kEventCapacity>>()),
      port_events_(std::make_unique<rt::FixedSpscQueue<can::BusEvent, kEventCapacity>>()),
      window_start_ns_(start_ns) {
  if (settings.motors.size() > kMaxMotorsPerBus) {
    throw std::invalid_argument(fmt::format("bus {} has {} motors; one bus loop serves at most {}", settings.name,
                                            settings.motors.size(), kMaxMotorsPerBus));
  }
  channels_.reserve(settings.motors.size());
  std::vector<std::int64_t> periods;
  for (std::size_t i = 0; i < settings.motors.size(); ++i) {
    channels_.emplace_back(settings.motors[i], settings.host_id);
    mailboxes_.push_back(std::make_unique<rt::TripleBuffer<Setpoint>>());
    index_by_id_[settings.motors[i].id] = static_cast<std::uint8_t>(i + 1);
    current_ids_[i].store(settings.motors[i].id, std::memory_order_relaxed);
    if (settings.motors[i].trigger == Trigger::setpoint) {
      setpoint_triggered_ |= std::uint64_t{1} << i;
    }
    periods.push_back(schedule_.period_ns(i));
    if (settings.motors[i].protocol == protocol::Protocol::mit) {
      bridges_[i].speed_limit = settings.motors[i].limits.velocity;
      bridges_[i].current_limit = settings.motors[i].limits.current;
    }
  }
  double control_bits_per_second = 0;
  for (const auto& m : settings.motors) {
    const bool standard = m.protocol == protocol::Protocol::mit;
    control_bits_per_second +=
        m.rate_hz * kFramesPerPeriod * (standard ? can::kWorstCaseStandardFrameBits : can::kWorstCaseExtendedFrameBits);
  }
  const double load = control_bits_per_second / settings.bitrate;
  admin_ = std::make_unique<AdminEngine>(channels_, std::move(periods), AdminBusSide(*admin_queues_), port,
                                         static_cast<ProbeSink&>(*this), static_cast<MotorMoveSink&>(*this),
                                         settings.host_id, settings.bitrate, 1.0 - load);
}

BusInbox BusLoop::take_inbox() {
  if (std::exchange(inbox_taken_, true)) {
    throw std::logic_error(
        fmt::format("the inbox of bus {} was already taken: one intake thread owns it", settings_.name));
  }
  return BusInbox(*this);
}

BusOutbox BusLoop::take_outbox() {
  if (std::exchange(outbox_taken_, true)) {
    throw std::logic_error(
        fmt::format("the outbox of bus {} was already taken: one publishing thread owns it", settings_.name));
  }
  return BusOutbox(*this);
}

std::size_t BusLoop::motor_index(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].settings().name == name) {
      return i;
    }
  }
  return channels_.size();
}

void BusLoop::apply_estop() noexcept {
  const EstopLedger::Pending pending = estop_ledger_.take(estop_applied_);
  if (pending.estop) {
    set_estop(true);  // even when already stopped: enables submitted since are superseded too
  }
  if (pending.released && estop_ && !estop_latched_) {
    set_estop(false);
  }
}

void BusLoop::estop_for_shutdown() noexcept {
  estop_latched_ = true;
  set_estop(true);
}

void BusLoop::set_estop(bool on) noexcept {
  estop_ = on;
  for (auto& c : channels_) {
    c.set_estop(on);
  }
  if (on) {
    admin_->on_estop();
  }
}

std::int64_t BusLoop::step(std::int64_t now_ns) noexcept {
  ++stats_.steps;
  apply_estop();
  receive(now_ns);
  take_port_events();
  admin_->step(now_ns);
  bool cycle_done = close_cycles([this](std::uint64_t members) { return !awaited(members); }, true, now_ns);
  for (std::size_t c = 0; c < open_cycle_count_; ++c) {
    OpenCycle& cycle = open_cycles_[c];
    cycle.late = cycle.late || now_ns >= cycle.gather_ns;  // its replies are taken as they come from now
  }
  std::uint64_t due = 0;
  batching_ = true;
  schedule_.take_due(now_ns, [this, now_ns, &due](std::size_t motor, std::int64_t lateness) {
    count_lateness(lateness);
    send(motor, now_ns);
    due |= std::uint64_t{1} << motor;
  });
  const std::int64_t next_triggered = send_triggered(now_ns, due);
  flush_outgoing();
  batching_ = false;
  // A member's own next slot came first: its missing reply counts as missed.
  cycle_done = close_cycles([due](std::uint64_t members) { return (members & due) != 0; }, false, now_ns) || cycle_done;
  if (due != 0) {
    open_cycle(due, now_ns);
  }
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    drain_events(i);
  }
  publish(now_ns);
  if (cycle_done) {
    cycle_done_->raise();  // after publish(): the snapshot it announces is already there
  }
  return std::min({schedule_.next_due_ns(), admin_->next_due_ns(), next_triggered});
}

std::int64_t BusLoop::send_triggered(std::int64_t now_ns, std::uint64_t& sent) noexcept {
  std::int64_t next = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if ((setpoint_triggered_ & (std::uint64_t{1} << i)) == 0 ||
        !(mailboxes_[i]->has_fresh() || channels_[i].owes_command())) {
      continue;
    }
    const std::int64_t earliest = schedule_.earliest_ns(i);
    if (now_ns < earliest) {
      next = std::min(next, earliest);  // its max rate holds it back until then
      continue;
    }
    schedule_.sent_out_of_turn(i, now_ns);
    send(i, now_ns);
    sent |= std::uint64_t{1} << i;
  }
  return next;
}

void BusLoop::open_cycle(std::uint64_t members, std::int64_t now_ns) noexcept {
  // The slots of one step make one cycle, published once. A later slot opens a cycle of its
  // own even while an earlier one still waits: merged, the earlier cycle would wait for the
  // later slot's reply, and a spread bus whose round trip outlasts its slot spacing would
  // publish each reply only at the next slot.
  const std::int64_t gather_ns = gather_.deadline_ns(member_count(members), now_ns);
  if (open_cycle_count_ < open_cycles_.size()) {
    open_cycles_[open_cycle_count_++] = OpenCycle{members, now_ns, gather_ns, gather_ns == 0};
  } else {
    open_cycles_.back().members |= members;  // cannot happen (cycles are disjoint); bounded all the same
    open_cycles_.back().late = true;
  }
}

std::size_t BusLoop::member_count(std::uint64_t members) noexcept {
  return static_cast<std::size_t>(std::popcount(members));
}

std::int64_t BusLoop::gather_until_ns() const noexcept {
  std::int64_t until = 0;
  for (std::size_t c = 0; c < open_cycle_count_; ++c) {
    const OpenCycle& cycle = open_cycles_[c];
    if (cycle.late) {
      return 0;
    }
    until = until == 0 ? cycle.gather_ns : std::min(until, cycle.gather_ns);
  }
  return until;
}

bool BusLoop::awaited(std::uint64_t members) const noexcept {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if ((members & (std::uint64_t{1} << i)) != 0 && channels_[i].awaiting_reply()) {
      return true;
    }
  }
  return false;
}

void BusLoop::receive(std::int64_t now_ns) noexcept {
  std::size_t n = 0;
  do {
    n = port_.receive(received_);
    for (std::size_t k = 0; k < n; ++k) {
      const protocol::CanFrame& frame = received_[k].frame;
      ++stats_.frames_received;
      window_bits_ += can::frame_bits(frame);
      if (!frame.extended) {
        if (!receive_mit(frame, now_ns)) {
          ++stats_.foreign_frames;
          other_standard_node_ = true;
        }
        continue;
      }
      if (!addressed_to_us(frame)) {
        ++stats_.untrusted_frames;
        continue;
      }
      const std::uint8_t id = protocol::motor_id_of(frame, protocol::Direction::to_host);
      const std::uint8_t slot = index_by_id_[id];
      // Replies from ids without a channel matter only to a scan or a set-id.
      const protocol::ModelSpec spec = slot == 0 ? protocol::ModelSpec{} : channels_[slot - 1U].settings().spec;
      const auto decoded = protocol::decode_reply(frame, spec);
      if (!decoded.ok()) {
        ++stats_.decode_errors;
        continue;
      }
      if (slot == 0) {
        ++stats_.foreign_frames;
        admin_->on_reply(id, decoded.value(), now_ns);
      } else if (channels_[slot - 1U].settings().protocol == protocol::Protocol::mit) {
        // A motor configured for the MIT protocol answering in the private one: named, never driven.
        channels_[slot - 1U].heard_in_other_protocol(protocol::Protocol::private_can, now_ns);
        admin_->on_reply(id, decoded.value(), now_ns);
      } else {
        deliver(slot - 1U, id, decoded.value(), now_ns, protocol::Protocol::private_can);
      }
    }
  } while (n == received_.size());  // a short batch: the port had no more
}

void BusLoop::deliver(std::size_t motor, std::uint8_t id, const protocol::Message& reply, std::int64_t now_ns,
                      protocol::Protocol spoken) noexcept {
  if (channels_[motor].on_reply(reply, now_ns)) {
    admin_->on_reply(id, reply, now_ns, spoken);
  }  // else implausible: not an answer to anything either
}

bool BusLoop::receive_mit(const protocol::CanFrame& frame, std::int64_t now_ns) noexcept {
  const std::array<std::uint8_t, 1> hosts{settings_.host_id};
  const std::uint8_t id = protocol::mit::reply_motor_id(frame, hosts);
  const std::uint8_t slot = index_by_id_[id];
  const bool ours = slot != 0 && channels_[slot - 1U].settings().protocol == protocol::Protocol::mit;
  if (!ours) {
    return receive_mit_probe_answer(frame, id, now_ns);
  }
  const std::size_t motor = slot - 1U;
  const auto decoded = protocol::mit::decode_reply(frame, channels_[motor].settings().spec.ranges, hosts);
  if (!decoded.ok()) {
    ++stats_.decode_errors;
    return true;
  }
  const auto reply = protocol::mit::from_mit(decoded.value(), bridges_[motor]);
  if (!reply) {
    return false;
  }
  // On the MIT protocol a uid reply and another host's command to the motor share one identifier: only an
  // operation that asked for a uid takes it, and it proves nothing about the motor's state.
  if (std::holds_alternative<protocol::DeviceIdReply>(*reply)) {
    admin_->on_reply(id, *reply, now_ns, protocol::Protocol::mit);
  } else {
    deliver(motor, id, *reply, now_ns, protocol::Protocol::mit);
  }
  return true;
}

bool BusLoop::receive_mit_probe_answer(const protocol::CanFrame& frame, std::uint8_t id, std::int64_t now_ns) noexcept {
  const std::uint8_t slot = index_by_id_[id];
  if (!admin_->scanning_mit() && slot == 0) {
    return false;
  }
  const auto decoded = protocol::mit::decode_reply(frame, protocol::Ranges{}, {});
  if (!decoded.ok()) {
    return false;
  }
  const auto reply = protocol::mit::from_mit(decoded.value(), probe_bridge_);
  if (!reply || !is_mit_scan_answer(*reply)) {
    return false;
  }
  if (slot != 0) {
    channels_[slot - 1U].heard_in_other_protocol(protocol::Protocol::mit, now_ns);
  }
  admin_->on_reply(id, *reply, now_ns, protocol::Protocol::mit);
  return true;
}

void BusLoop::motor_moved(std::size_t motor, std::uint8_t from, std::uint8_t to) noexcept {
  index_by_id_[from] = 0;
  index_by_id_[to] = static_cast<std::uint8_t>(motor + 1);
  current_ids_[motor].store(to, std::memory_order_release);
}

bool BusLoop::addressed_to_us(const protocol::CanFrame& frame) const noexcept {
  const protocol::FrameId id = protocol::unpack_id(frame.id);
  if (id.low8 == settings_.host_id) {
    return true;
  }
  // Device-id answers (and the save acknowledgement of some firmware) go to 0xFE, not to a host id.
  if (id.type == static_cast<std::uint8_t>(protocol::CommType::get_device_id) &&
      id.low8 == protocol::kDeviceIdReplyMarker) {
    return true;
  }
  return admin_->listens_for_host(id.low8);
}

void BusLoop::take_port_events() noexcept {
  for (std::size_t n = port_.take_events(port_event_buffer_); n > 0; n = port_.take_events(port_event_buffer_)) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!port_events_->try_push(port_event_buffer_[k])) {
        ++stats_.port_events_dropped;
      }
    }
  }
}

void BusLoop::count_lateness(std::int64_t lateness_ns) noexcept {
  stats_.max_lateness_ns = std::max(stats_.max_lateness_ns, lateness_ns);
  window_lateness_.add(lateness_ns);
  lifetime_lateness_.add(lateness_ns);
}

void BusLoop::send(std::size_t motor, std::int64_t now_ns) noexcept {
  rt::TripleBuffer<Setpoint>& box = *mailboxes_[motor];
  const Setpoint* fresh = box.update() ? &box.read_slot() : nullptr;
  MotorChannel& channel = channels_[motor];
  if (admin_->wants_slot(motor)) {
    channel.lend_slot(now_ns, fresh, admin_->slot_answered_by(channel.status().can_id));
    ++stats_.admin_slots;
    send_guarded(motor, admin_->take_slot(now_ns));
  } else {
    const protocol::Message own = channel.command(now_ns, fresh);
    if (admin_->awaits_silence_from(channel.status().can_id)) {
      channel.forgo_reply();  // a set-id's motor that moved no longer answers here
    }
    if (!probe_other_protocol(motor, now_ns)) {
      send_guarded(motor, own);
    }
  }
}

bool BusLoop::probe_other_protocol(std::size_t motor, std::int64_t now_ns) noexcept {
  const MotorChannel& channel = channels_[motor];
  if (channel.status().lifecycle != Lifecycle::offline) {
    next_other_probe_ns_[motor] = now_ns + kOtherProtocolProbeNs;
    return false;
  }
  if (now_ns < next_other_probe_ns_[motor]) {
    return false;
  }
  next_other_probe_ns_[motor] = now_ns + kOtherProtocolProbeNs;
  const std::uint8_t id = channel.status().can_id;
  if (channel.settings().protocol == protocol::Protocol::mit) {
    return send_probe(protocol::GetDeviceId{settings_.host_id, id});
  }
  // Another node speaks 11-bit frames here (Damiao, Mini-Cheetah firmware): it may read the MIT probe
  // (0x300 | id) as a command, so the daemon never sends it unasked. An operator's scan still may.
  return !other_standard_node_ && send_mit_probe(mit_scan_probe(settings_.host_id, id));
}

void BusLoop::send_guarded(std::size_t motor, const protocol::Message& message) noexcept {
  MotorChannel& channel = channels_[motor];
  const GuardedFrame guarded = guard_frame(message, channel.envelope());
  channel.count_guarded(guarded.outcome);
  channel.note_sent(guarded.frame);
  if (moves_position_frame(guarded.frame)) {
    channel.expect_position_jump();
  }
  if (channel.settings().protocol == protocol::Protocol::mit) {
    send_mit(motor, guarded.frame);
  } else {
    send_frame(guarded.frame, channel.settings().spec.ranges);
  }
}

void BusLoop::send_mit(std::size_t motor, const protocol::Message& message) noexcept {
  send_bridged(message, bridges_[motor], channels_[motor].settings().spec.ranges);
}

bool BusLoop::send_bridged(const protocol::Message& message, protocol::mit::BridgeState& bridge,
                           const protocol::Ranges& ranges) noexcept {
  const auto bridged = protocol::mit::to_mit(message, bridge);
  if (!bridged.ok()) {
    ++stats_.not_bridged;
    return false;
  }
  const auto frame = protocol::mit::encode(bridged.value(), ranges);
  if (!frame.ok()) {
    ++stats_.send_failed;
    return false;
  }
  return send_encoded(frame.value());
}

bool BusLoop::send_probe(const protocol::Message& message) noexcept { return send_frame(message, protocol::Ranges{}); }

bool BusLoop::send_mit_probe(const protocol::Message& message) noexcept {
  return send_bridged(message, probe_bridge_, protocol::Ranges{});
}

bool BusLoop::send_frame(const protocol::Message& message, const protocol::Ranges& ranges) noexcept {
  const auto frame = protocol::encode(message, ranges);
  if (!frame.ok()) {
    ++stats_.send_failed;
    return false;
  }
  return send_encoded(frame.value());
}

bool BusLoop::send_encoded(const protocol::CanFrame& frame) noexcept {
  if (!batching_) {
    return count_sent(frame, port_.send(frame));
  }
  if (outgoing_count_ == outgoing_.size()) {
    flush_outgoing();
  }
  outgoing_[outgoing_count_++] = frame;
  return true;
}

void BusLoop::flush_outgoing() noexcept {
  if (outgoing_count_ == 0) {
    return;
  }
  const std::span<const protocol::CanFrame> frames(outgoing_.data(), outgoing_count_);
  port_.send_batch(frames, outgoing_status_);
  for (std::size_t i = 0; i < outgoing_count_; ++i) {
    count_sent(outgoing_[i], outgoing_status_[i]);
  }
  outgoing_count_ = 0;
}

bool BusLoop::count_sent(const protocol::CanFrame& frame, can::SendStatus status) noexcept {
  switch (status) {
    case can::SendStatus::sent:
      ++stats_.frames_sent;
      window_bits_ += can::frame_bits(frame);
      return true;
    case can::SendStatus::queue_full:
      ++stats_.send_queue_full;
      break;
    case can::SendStatus::bus_down:
    case can::SendStatus::failed:
      ++stats_.send_failed;
      break;
  }
  return false;
}

void BusLoop::drain_events(std::size_t motor) noexcept {
  MotorEventBuffer& buffer = channels_[motor].events();
  for (std::size_t k = 0; k < buffer.size(); ++k) {
    if (!events_->try_push(BusMotorEvent{static_cast<std::uint8_t>(motor), buffer[k]})) {
      ++stats_.events_dropped;
    }
  }
  buffer.clear();
}

void BusLoop::publish(std::int64_t now_ns) noexcept {
  if (now_ns - window_start_ns_ >= kStatsWindowNs) {
    const double seconds = static_cast<double>(now_ns - window_start_ns_) * 1e-9;
    stats_.bus_load = static_cast<double>(window_bits_) / (seconds * settings_.bitrate);
    stats_.lateness = window_lateness_.summary();
    window_lateness_.reset();
    window_bits_ = 0;
    window_start_ns_ = now_ns;
  }
  BusSnapshot& s = snapshots_->write_slot();
  s.count = channels_.size();
  std::uint64_t dropped_events = 0;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    s.motors[i] = channels_[i].status();
    s.next_slot_ns[i] = schedule_.due_ns(i);
    dropped_events += channels_[i].events().dropped();
  }
  s.time_ns = now_ns;
  std::uint64_t overruns = 0;
  for (std::size_t i = 0; i < schedule_.size(); ++i) {
    overruns += schedule_.overruns(i);
  }
  stats_.overruns = overruns;
  stats_.scan_probes = admin_->probes_sent();
  stats_.results_dropped = admin_->results_dropped();
  const can::PortStats port = port_.stats();
  stats_.bus_state = port_.state();
  stats_.error_frames = port.error_frames;
  stats_.rx_dropped = port.rx_dropped;
  stats_.reopens = port.reopens;
  s.stats = stats_;
  s.stats.events_dropped += dropped_events;
  snapshots_->publish();
}

}  // namespace robstride::core
