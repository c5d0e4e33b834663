// SPDX-License-Identifier: Apache-2.0
#include "robstride/sim/sim_bus.hpp"

#include <poll.h>
#include <sys/prctl.h>

#include <algorithm>
#include <stdexcept>

#include "host_port.hpp"
#include "robstride/can/frame_bits.hpp"
#include "robstride/rt/thread_name.hpp"

namespace robstride::sim {

namespace {

// The motors' physics and fault checks run at least this often.
constexpr std::int64_t kHousekeepingNs = 1'000'000;
constexpr std::size_t kReceiveBatch = 64;

// Arbitration order: the bits as they go on the wire after SOF, dominant (0)
// wins. Base id, then RTR (standard) or SRR (extended, recessive), IDE, the
// 18-bit extension and the extended RTR.
std::uint32_t arbitration_key(const protocol::CanFrame& f) noexcept {
  if (!f.extended) {
    return ((f.id & 0x7FFU) << 21) | ((f.remote ? 1U : 0U) << 20);
  }
  const std::uint32_t base = (f.id >> 18) & 0x7FFU;
  return (base << 21) | (1U << 20) | (1U << 19) | ((f.id & 0x3FFFFU) << 1) | (f.remote ? 1U : 0U);
}

}  // namespace

SimBus::SimBus(SimBusConfig config, const Clock& clock)
    : config_(std::move(config)), clock_(clock), now_(clock.now_ns()), rng_(config_.seed) {}

SimBus::~SimBus() { stop(); }

Motor& SimBus::add_motor(const MotorConfig& config) {
  if (running_) {
    throw std::logic_error("sim bus: add motors before start()");
  }
  motors_.push_back(std::make_unique<Motor>(config, now_));
  nodes_.push_back(Node{motors_.back().get(), nullptr, {}, {}});
  return *motors_.back();
}

std::unique_ptr<can::Port> SimBus::connect(std::string endpoint_name) {
  if (running_) {
    throw std::logic_error("sim bus: connect before start()");
  }
  // A private two-endpoint link, so that two connected clients see each
  // other's frames only through the wire, with its timing.
  links_.push_back(std::make_unique<can::MemoryBus>(config_.name, wire_clock_));
  engine_endpoints_.push_back(links_.back()->attach(config_.name + " wire"));
  attach(*engine_endpoints_.back());
  return std::make_unique<HostPort>(links_.back()->attach(std::move(endpoint_name)), host_stall_until_ns_, now_);
}

void SimBus::stall_host(std::int64_t duration_ns) noexcept {
  host_stall_until_ns_.store(now_.load(std::memory_order_acquire) + duration_ns, std::memory_order_release);
}

void SimBus::attach(can::Port& external) { nodes_.push_back(Node{nullptr, &external, {}, {}}); }

void SimBus::post(Command command, std::int64_t at_ns) {
  const std::lock_guard lock(commands_mutex_);
  commands_.push_back(Scheduled{at_ns, std::move(command)});
}

void SimBus::run_commands() {
  {
    const std::lock_guard lock(commands_mutex_);
    for (auto it = commands_.begin(); it != commands_.end();) {
      if (it->at_ns <= now_) {
        due_.push_back(std::move(*it));
        it = commands_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& scheduled : due_) {
    scheduled.command(*this, now_);
  }
  due_.clear();
}

Motor* SimBus::motor(std::uint8_t id) noexcept {
  for (auto& m : motors_) {
    if (m->id() == id) {
      return m.get();
    }
  }
  return nullptr;
}

std::vector<Motor*> SimBus::motors() {
  std::vector<Motor*> out;
  for (auto& m : motors_) {
    out.push_back(m.get());
  }
  return out;
}

SimBusStats SimBus::stats() const {
  const std::lock_guard lock(stats_mutex_);
  return published_stats_;
}

void SimBus::bus_off(std::int64_t duration_ns) noexcept {
  bus_off_until_ns_ = now_ + duration_ns;
  set_bus_off(true);
}

void SimBus::set_bus_off(bool off) {
  if (off == bus_is_off_) {
    return;
  }
  bus_is_off_ = off;
  for (auto& link : links_) {
    if (off) {
      link->inject_event(can::BusEventKind::state_changed, static_cast<std::uint32_t>(can::BusState::bus_off));
    } else {
      link->inject_event(can::BusEventKind::restarted);
      link->inject_event(can::BusEventKind::state_changed, static_cast<std::uint32_t>(can::BusState::error_active));
    }
  }
}

void SimBus::pull_external() {
  std::array<can::ReceivedFrame, kReceiveBatch> received{};
  for (Node& node : nodes_) {
    if (node.port == nullptr) {
      continue;
    }
    for (std::size_t n = node.port->receive(received); n > 0; n = node.port->receive(received)) {
      for (std::size_t k = 0; k < n; ++k) {
        if (bus_is_off_) {
          ++stats_.lost_in_bus_off;
        } else if (node.tx.size() >= config_.tx_queue_frames) {
          ++stats_.tx_overflow;
        } else {
          node.tx.push_back(received[k].frame);
        }
      }
    }
    std::array<can::BusEvent, 16> ignored{};
    while (node.port->take_events(ignored) > 0) {
    }
  }
}

void SimBus::collect_motor_output() {
  protocol::CanFrame frame;
  for (Node& node : nodes_) {
    if (node.motor == nullptr) {
      continue;
    }
    node.motor->advance(now_);
    while (node.motor->pop_output(now_, frame)) {
      if (bus_is_off_) {
        ++stats_.lost_in_bus_off;
      } else if (node.tx.size() >= config_.tx_queue_frames) {
        ++stats_.tx_overflow;
      } else {
        node.tx.push_back(frame);
      }
    }
  }
}

void SimBus::start_transmission_if_idle() {
  if (wire_busy_ || bus_is_off_) {
    return;
  }
  std::size_t winner = nodes_.size();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!nodes_[i].tx.empty() && (winner == nodes_.size() ||
                                  arbitration_key(nodes_[i].tx.front()) < arbitration_key(nodes_[winner].tx.front()))) {
      winner = i;
    }
  }
  if (winner == nodes_.size()) {
    return;
  }
  wire_frame_ = nodes_[winner].tx.front();
  nodes_[winner].tx.pop_front();
  wire_from_ = winner;
  wire_busy_ = true;
  const std::int64_t duration = can::frame_duration_ns(wire_frame_, config_.bitrate);
  wire_end_ns_ = now_ + duration;
  stats_.busy_ns += duration;
}

void SimBus::finish_transmission() {
  wire_busy_ = false;
  ++stats_.frames_on_wire;
  if (observer_) {
    observer_(wire_frame_, now_ns());
  }
  // The bus-wide faults, then those of the sending node.
  const std::array<const WireFaults*, 2> fault_sets{&faults_, &nodes_[wire_from_].faults};
  std::uniform_real_distribution<double> chance(0.0, 1.0);
  const auto happens = [&](double probability) { return probability > 0 && chance(rng_) < probability; };
  protocol::CanFrame frame = wire_frame_;
  bool duplicate = false;
  for (const WireFaults* f : fault_sets) {
    if (happens(f->drop)) {
      ++stats_.dropped;
      return;
    }
    if (happens(f->corrupt) && frame.dlc > 0) {
      std::uniform_int_distribution<unsigned> bit(0, frame.dlc * 8U - 1U);
      const unsigned b = bit(rng_);
      frame.data[b / 8] = static_cast<std::uint8_t>(frame.data[b / 8] ^ (1U << (b % 8)));
      ++stats_.corrupted;
    }
    if (happens(f->delay)) {
      delayed_.push_back(Delayed{frame, wire_from_, now_ + f->delay_ns});
      ++stats_.delayed;
      return;
    }
    duplicate = duplicate || happens(f->duplicate);
  }
  deliver(frame, wire_from_);
  if (duplicate) {
    deliver(frame, wire_from_);
    ++stats_.duplicated;
  }
}

bool SimBus::set_motor_wire_faults(std::uint8_t motor_id, const WireFaults& faults) noexcept {
  for (Node& node : nodes_) {
    if (node.motor != nullptr && node.motor->id() == motor_id) {
      node.faults = faults;
      return true;
    }
  }
  return false;
}

void SimBus::deliver(const protocol::CanFrame& frame, std::size_t from) {
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (i == from) {
      continue;
    }
    if (nodes_[i].motor != nullptr) {
      nodes_[i].motor->receive(frame, now_);
    } else {
      nodes_[i].port->send(frame);
    }
  }
}

std::int64_t SimBus::next_event_ns() const {
  std::int64_t next = now_ + kHousekeepingNs;
  if (wire_busy_) {
    next = std::min(next, wire_end_ns_);
  }
  for (const auto& m : motors_) {
    // A timer the firmware has already looked at fires on a later physics step.
    const std::int64_t timer = m->next_timer_ns();
    next = std::min({next, m->next_output_ns(), timer <= now_ ? now_ + Physics::kStepNs : timer});
  }
  for (const auto& d : delayed_) {
    next = std::min(next, d.at_ns);
  }
  if (bus_is_off_) {
    next = std::min(next, bus_off_until_ns_);
  }
  return std::max(next, now_ns());
}

void SimBus::run_until(std::int64_t t_ns) {
  pull_external();
  process_until(t_ns);
}

void SimBus::process_until(std::int64_t t_ns) {
  run_commands();
  collect_motor_output();
  start_transmission_if_idle();
  while (true) {
    std::int64_t next = next_event_ns();
    {
      const std::lock_guard lock(commands_mutex_);
      for (const auto& c : commands_) {
        next = std::min(next, std::max(c.at_ns, now_ns()));
      }
    }
    if (next > t_ns) {
      break;
    }
    now_.store(std::max(next, now_ns()), std::memory_order_release);
    if (bus_is_off_ && now_ >= bus_off_until_ns_) {
      set_bus_off(false);
    }
    if (wire_busy_ && wire_end_ns_ <= now_) {
      finish_transmission();
    }
    for (auto it = delayed_.begin(); it != delayed_.end();) {
      if (it->at_ns <= now_) {
        deliver(it->frame, it->from);
        it = delayed_.erase(it);
      } else {
        ++it;
      }
    }
    run_commands();
    collect_motor_output();
    start_transmission_if_idle();
  }
  now_.store(std::max(now_ns(), t_ns), std::memory_order_release);
  for (auto& m : motors_) {
    m->advance(now_);
  }
  const std::lock_guard lock(stats_mutex_);
  published_stats_ = stats_;
}

void SimBus::start() {
  if (running_.exchange(true)) {
    return;
  }
  thread_ = std::thread([this] { thread_main(running_); });
  rt::name_thread(thread_, "sim:" + config_.name);
}

void SimBus::stop() {
  if (!running_.exchange(false)) {
    return;
  }
  if (thread_.joinable()) {
    thread_.join();
  }
}

void SimBus::thread_main(const std::atomic<bool>& running) {
  // Without it every wait may end 50 µs late, and the simulated motors would answer late by as much.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  std::vector<pollfd> fds;
  for (const Node& node : nodes_) {
    if (node.port != nullptr) {
      fds.push_back(pollfd{node.port->wait_fd(), POLLIN, 0});
    }
  }
  while (running.load(std::memory_order_acquire)) {
    // The bus time catches up with the clock, and only then is what the ports sent taken, with the
    // clock read again after it: every frame taken was sent before that time, and starts on the wire
    // then. Taken at the bus's last step instead, a frame after a quiet spell would have ended before
    // it was sent.
    process_until(clock_.now_ns());
    pull_external();
    now_.store(std::max(clock_.now_ns(), now_ns()), std::memory_order_release);
    process_until(now_ns());
    const std::int64_t wait_ns = std::clamp<std::int64_t>(next_event_ns() - clock_.now_ns(), 0, kHousekeepingNs);
    timespec timeout{0, static_cast<long>(wait_ns)};
    ppoll(fds.data(), fds.size(), &timeout, nullptr);
  }
}

}  // namespace robstride::sim
