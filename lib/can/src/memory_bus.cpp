// SPDX-License-Identifier: Apache-2.0
#include "robstride/can/memory_bus.hpp"

#include <fmt/format.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <stdexcept>

#include "robstride/can/event_ring.hpp"
#include "robstride/rt/spsc_queue.hpp"

namespace robstride::can {

struct MemoryBus::Link {
  explicit Link(std::size_t capacity) : frames(capacity) {}
  rt::SpscQueue<ReceivedFrame> frames;
};

class MemoryPort final : public Port {
 public:
  MemoryPort(MemoryBus& bus, std::size_t index, std::string name)
      : bus_(bus),
        index_(index),
        name_(std::move(name)),
        wake_fd_(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
        injected_(64) {
    if (wake_fd_ < 0) {
      throw std::runtime_error(fmt::format("eventfd for sim bus endpoint '{}' failed", name_));
    }
  }
  ~MemoryPort() override { ::close(wake_fd_); }
  MemoryPort(const MemoryPort&) = delete;
  MemoryPort& operator=(const MemoryPort&) = delete;
  MemoryPort(MemoryPort&&) = delete;
  MemoryPort& operator=(MemoryPort&&) = delete;

  SendStatus send(const protocol::CanFrame& frame) noexcept override {
    std::uint64_t woken = 0;
    const SendStatus status = push(frame, woken);
    wake_peers(woken);
    return status;
  }

  void send_batch(std::span<const protocol::CanFrame> frames, std::span<SendStatus> statuses) noexcept override {
    std::uint64_t woken = 0;
    for (std::size_t i = 0; i < frames.size() && i < statuses.size(); ++i) {
      statuses[i] = push(frames[i], woken);
    }
    wake_peers(woken);  // once for the batch: each peer takes all of it in one receive
  }

  std::size_t receive(std::span<ReceivedFrame> out) noexcept override {
    eventfd_t ignored = 0;
    static_cast<void>(eventfd_read(wake_fd_, &ignored));  // EAGAIN: no wake was pending
    drain_injected();
    std::size_t n = 0;
    bool more = false;
    for (std::size_t peer = 0; peer < bus_.endpoint_count_; ++peer) {
      if (peer == index_) {
        continue;
      }
      auto& queue = bus_.link(peer, index_).frames;
      while (n < out.size() && queue.try_pop(out[n])) {
        if (filter_count_ == 0 || passes(out[n].frame)) {
          ++n;
        }
      }
      more = more || !queue.empty();
    }
    stats_.frames_received += n;
    if (more) {
      wake();  // the caller's span was full: stay readable for the rest
    }
    return n;
  }

  std::size_t take_events(std::span<BusEvent> out) noexcept override {
    drain_injected();
    return events_.take(out);
  }

  bool set_filters(std::span<const CanFilter> filters) noexcept override {
    if (filters.size() > filters_.size()) {
      return false;
    }
    std::copy(filters.begin(), filters.end(), filters_.begin());
    filter_count_ = filters.size();
    return true;
  }

  [[nodiscard]] int wait_fd() const noexcept override { return wake_fd_; }
  [[nodiscard]] BusState state() const noexcept override {
    return bus_.down_.load(std::memory_order_acquire) ? BusState::down : state_;
  }
  [[nodiscard]] PortStats stats() const noexcept override { return stats_; }
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }

  void wake() const noexcept {
    static_cast<void>(eventfd_write(wake_fd_, 1));  // only fails when the counter is full: awake anyway
  }

  bool inject(const BusEvent& event) noexcept {
    const bool queued = injected_.try_push(event);
    wake();
    return queued;
  }

 private:
  // Queues `frame` to every peer; `woken` gets a bit per peer that has it to take.
  SendStatus push(const protocol::CanFrame& frame, std::uint64_t& woken) noexcept {
    bus_.started_.store(true, std::memory_order_release);
    if (bus_.down_.load(std::memory_order_acquire)) {
      ++stats_.send_errors;
      return SendStatus::bus_down;
    }
    if (frame.dlc > 8) {
      ++stats_.send_errors;
      return SendStatus::failed;
    }
    const std::int64_t now = bus_.clock_.now_ns();
    const ReceivedFrame stamped{frame, now, now};
    bool any_full = false;
    for (std::size_t peer = 0; peer < bus_.endpoint_count_; ++peer) {
      if (peer == index_) {
        continue;
      }
      if (bus_.link(index_, peer).frames.try_push(stamped)) {
        woken |= std::uint64_t{1} << peer;
      } else {
        any_full = true;
      }
    }
    if (any_full) {
      // A peer that stopped reading is like a controller whose buffer is full.
      ++stats_.tx_queue_full;
      return SendStatus::queue_full;
    }
    ++stats_.frames_sent;
    return SendStatus::sent;
  }

  void wake_peers(std::uint64_t woken) const noexcept {
    for (std::size_t peer = 0; peer < bus_.endpoint_count_; ++peer) {
      if ((woken & (std::uint64_t{1} << peer)) != 0) {
        bus_.endpoints_[peer]->wake();
      }
    }
  }

  [[nodiscard]] bool passes(const protocol::CanFrame& frame) const noexcept {
    for (std::size_t i = 0; i < filter_count_; ++i) {
      const CanFilter& f = filters_[i];
      if (f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask)) {
        return true;
      }
    }
    return false;
  }

  void drain_injected() noexcept {
    BusEvent event{};
    while (injected_.try_pop(event)) {
      if (event.kind == BusEventKind::state_changed) {
        state_ = static_cast<BusState>(event.detail);
      }
      events_.push(event, stats_.events_dropped);
    }
  }

  MemoryBus& bus_;
  std::size_t index_;
  std::string name_;
  int wake_fd_;
  BusState state_ = BusState::error_active;
  PortStats stats_;
  EventRing events_;
  rt::SpscQueue<BusEvent> injected_;
  std::array<CanFilter, 256> filters_{};
  std::size_t filter_count_ = 0;
};

MemoryBus::MemoryBus(std::string name, const Clock& clock, std::size_t queue_capacity)
    : name_(std::move(name)), clock_(clock), capacity_(queue_capacity) {}

MemoryBus::~MemoryBus() = default;

MemoryBus::Link& MemoryBus::link(std::size_t from, std::size_t to) noexcept {
  return *links_[from * kMaxEndpoints + to];
}

std::unique_ptr<Port> MemoryBus::attach(std::string endpoint_name) {
  if (started_.load(std::memory_order_acquire)) {
    throw std::logic_error(
        fmt::format("sim bus '{}': endpoint '{}' attached after traffic started", name_, endpoint_name));
  }
  if (endpoint_count_ == kMaxEndpoints) {
    throw std::logic_error(fmt::format("sim bus '{}': more than {} endpoints", name_, kMaxEndpoints));
  }
  const std::size_t index = endpoint_count_;
  for (std::size_t peer = 0; peer < index; ++peer) {
    links_[peer * kMaxEndpoints + index] = std::make_unique<Link>(capacity_);
    links_[index * kMaxEndpoints + peer] = std::make_unique<Link>(capacity_);
  }
  auto port = std::make_unique<MemoryPort>(*this, index, std::move(endpoint_name));
  endpoints_[index] = port.get();
  ++endpoint_count_;
  return port;
}

void MemoryBus::set_down(bool down) noexcept {
  const bool was = down_.exchange(down, std::memory_order_acq_rel);
  if (was != down) {
    inject_event(down ? BusEventKind::interface_down : BusEventKind::interface_up);
  }
}

void MemoryBus::inject_event(BusEventKind kind, std::uint32_t detail) noexcept {
  const BusEvent event{kind, detail, clock_.now_ns()};
  for (std::size_t i = 0; i < endpoint_count_; ++i) {
    endpoints_[i]->inject(event);
  }
}

}  // namespace robstride::can
