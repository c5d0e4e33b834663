#include "robstride/core/bus_loop.hpp"

#include <algorithm>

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
      snapshots_(std::make_unique<TripleBuffer<BusSnapshot>>()) {
  channels_.reserve(settings.motors.size());
  for (std::size_t i = 0; i < settings.motors.size() && i < kMaxMotorsPerBus; ++i) {
    channels_.emplace_back(settings.motors[i], settings.host_id);
    mailboxes_.push_back(std::make_unique<TripleBuffer<Setpoint>>());
    index_by_id_[settings.motors[i].id] = static_cast<std::uint8_t>(i + 1);
  }
}

std::size_t BusLoop::motor_index(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].settings().name == name) {
      return i;
    }
  }
  return channels_.size();
}

void BusLoop::set_estop(bool on) noexcept {
  for (auto& c : channels_) {
    c.set_estop(on);
  }
}

std::int64_t BusLoop::step(std::int64_t now_ns) noexcept {
  ++stats_.steps;
  receive(now_ns);
  schedule_.take_due(now_ns,
                     [this, now_ns](std::size_t motor, std::int64_t lateness) { send(motor, now_ns, lateness); });
  publish(now_ns);
  return schedule_.next_due_ns();
}

void BusLoop::receive(std::int64_t now_ns) noexcept {
  for (std::size_t n = port_.receive(received_); n > 0; n = port_.receive(received_)) {
    for (std::size_t k = 0; k < n; ++k) {
      const protocol::CanFrame& frame = received_[k].frame;
      ++stats_.frames_received;
      const std::uint8_t slot =
          frame.extended ? index_by_id_[protocol::motor_id_of(frame, protocol::Direction::to_host)] : std::uint8_t{0};
      if (slot == 0) {
        ++stats_.foreign_frames;
        continue;
      }
      MotorChannel& channel = channels_[slot - 1U];
      const auto decoded = protocol::decode_reply(frame, channel.settings().spec);
      if (!decoded.ok()) {
        ++stats_.decode_errors;
        continue;
      }
      channel.on_reply(decoded.value(), now_ns);
    }
  }
}

void BusLoop::send(std::size_t motor, std::int64_t now_ns, std::int64_t lateness_ns) noexcept {
  stats_.max_lateness_ns = std::max(stats_.max_lateness_ns, lateness_ns);
  TripleBuffer<Setpoint>& box = *mailboxes_[motor];
  const Setpoint* fresh = box.update() ? &box.read_slot() : nullptr;
  MotorChannel& channel = channels_[motor];
  const auto frame = protocol::encode(channel.command(now_ns, fresh), channel.settings().spec.ranges);
  if (!frame.ok()) {
    ++stats_.send_failed;
    return;
  }
  switch (port_.send(frame.value())) {
    case can::SendStatus::sent:
      ++stats_.frames_sent;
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

void BusLoop::publish(std::int64_t now_ns) noexcept {
  BusSnapshot& s = snapshots_->write_slot();
  s.count = channels_.size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    s.motors[i] = channels_[i].status();
  }
  s.time_ns = now_ns;
  std::uint64_t overruns = 0;
  for (std::size_t i = 0; i < schedule_.size(); ++i) {
    overruns += schedule_.overruns(i);
  }
  stats_.overruns = overruns;
  s.stats = stats_;
  snapshots_->publish();
}

}  // namespace robstride::core
