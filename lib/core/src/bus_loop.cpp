#include "robstride/core/bus_loop.hpp"

#include <algorithm>
#include <utility>

#include "robstride/can/frame_bits.hpp"
#include "robstride/core/bus_budget.hpp"
#include "robstride/protocol/codec.hpp"

namespace robstride::core {

namespace {

std::vector<double> rates_of(const BusSettings& settings) {
  std::vector<double> rates;
  for (const auto& m : settings.motors) {
    rates.push_back(m.rate_hz);
  }
  return rates;
}

}  // namespace

BusLoop::BusLoop(const BusSettings& settings, can::Port& port, std::int64_t start_ns)
    : settings_(settings),
      port_(port),
      schedule_(rates_of(settings), start_ns),
      snapshots_(std::make_unique<TripleBuffer<BusSnapshot>>()),
      events_(std::make_unique<can::SpscQueue<BusEvent>>(kEventCapacity)),
      port_events_(std::make_unique<can::SpscQueue<can::BusEvent>>(kEventCapacity)),
      window_start_ns_(start_ns) {
  channels_.reserve(settings.motors.size());
  std::vector<std::int64_t> periods;
  for (std::size_t i = 0; i < settings.motors.size() && i < kMaxMotorsPerBus; ++i) {
    channels_.emplace_back(settings.motors[i], settings.host_id);
    mailboxes_.push_back(std::make_unique<TripleBuffer<Setpoint>>());
    index_by_id_[settings.motors[i].id] = static_cast<std::uint8_t>(i + 1);
    periods.push_back(schedule_.period_ns(i));
  }
  double control_bits_per_second = 0;
  for (const auto& m : settings.motors) {
    control_bits_per_second += m.rate_hz * kFramesPerPeriod * can::kWorstCaseExtendedFrameBits;
  }
  const double load = control_bits_per_second / settings.bitrate;
  admin_ = std::make_unique<AdminEngine>(channels_, std::move(periods), port, settings.host_id, settings.bitrate,
                                         1.0 - load);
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
  const bool wanted = estop_wanted_.load(std::memory_order_acquire);
  if (wanted != estop_) {
    estop_ = wanted;
    for (auto& c : channels_) {
      c.set_estop(wanted);
    }
  }
}

std::int64_t BusLoop::step(std::int64_t now_ns) noexcept {
  ++stats_.steps;
  apply_estop();
  receive(now_ns);
  take_port_events();
  admin_->step(now_ns);
  schedule_.take_due(now_ns,
                     [this, now_ns](std::size_t motor, std::int64_t lateness) { send(motor, now_ns, lateness); });
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    drain_events(i);
  }
  publish(now_ns);
  return std::min(schedule_.next_due_ns(), admin_->next_due_ns());
}

void BusLoop::receive(std::int64_t now_ns) noexcept {
  for (std::size_t n = port_.receive(received_); n > 0; n = port_.receive(received_)) {
    for (std::size_t k = 0; k < n; ++k) {
      const protocol::CanFrame& frame = received_[k].frame;
      ++stats_.frames_received;
      window_bits_ += can::frame_bits(frame);
      if (!frame.extended) {
        ++stats_.foreign_frames;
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
      } else {
        channels_[slot - 1U].on_reply(decoded.value(), now_ns);
      }
      admin_->on_reply(id, decoded.value(), now_ns);
    }
  }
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

void BusLoop::send(std::size_t motor, std::int64_t now_ns, std::int64_t lateness_ns) noexcept {
  stats_.max_lateness_ns = std::max(stats_.max_lateness_ns, lateness_ns);
  window_lateness_.add(lateness_ns);
  lifetime_lateness_.add(lateness_ns);
  TripleBuffer<Setpoint>& box = *mailboxes_[motor];
  const Setpoint* fresh = box.update() ? &box.read_slot() : nullptr;
  MotorChannel& channel = channels_[motor];
  if (admin_->wants_slot(motor)) {
    channel.lend_slot(now_ns, fresh);
    ++stats_.admin_slots;
    send_frame(admin_->take_slot(now_ns), channel.settings().spec.ranges);
  } else {
    send_frame(channel.command(now_ns, fresh), channel.settings().spec.ranges);
  }
}

void BusLoop::send_frame(const protocol::Message& message, const protocol::Ranges& ranges) noexcept {
  const auto frame = protocol::encode(message, ranges);
  if (!frame.ok()) {
    ++stats_.send_failed;
    return;
  }
  switch (port_.send(frame.value())) {
    case can::SendStatus::sent:
      ++stats_.frames_sent;
      window_bits_ += can::frame_bits(frame.value());
      break;
    case can::SendStatus::queue_full:
      ++stats_.send_queue_full;
      break;
    case can::SendStatus::bus_down:
    case can::SendStatus::failed:
      ++stats_.send_failed;
      break;
  }
}

void BusLoop::drain_events(std::size_t motor) noexcept {
  MotorEventBuffer& buffer = channels_[motor].events();
  for (std::size_t k = 0; k < buffer.size(); ++k) {
    if (!events_->try_push(BusEvent{static_cast<std::uint8_t>(motor), buffer[k]})) {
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
