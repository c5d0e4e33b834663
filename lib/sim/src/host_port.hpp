// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "robstride/can/port.hpp"

namespace robstride::sim {

// The host's end of a sim bus. It blocks in send and receive while the bus says the
// host is stalled (a hung adapter driver): how a stuck bus thread is made on purpose.
class HostPort final : public can::Port {
 public:
  HostPort(std::unique_ptr<can::Port> inner, const std::atomic<std::int64_t>& stall_until_ns,
           const std::atomic<std::int64_t>& now_ns)
      : inner_(std::move(inner)), stall_until_ns_(stall_until_ns), now_ns_(now_ns) {}

  can::SendStatus send(const protocol::CanFrame& frame) noexcept override {
    wait_while_stalled();
    return inner_->send(frame);
  }
  void send_batch(std::span<const protocol::CanFrame> frames, std::span<can::SendStatus> statuses) noexcept override {
    wait_while_stalled();
    inner_->send_batch(frames, statuses);
  }
  std::size_t receive(std::span<can::ReceivedFrame> out) noexcept override {
    wait_while_stalled();
    return inner_->receive(out);
  }
  std::size_t take_events(std::span<can::BusEvent> out) noexcept override { return inner_->take_events(out); }
  bool set_filters(std::span<const can::CanFilter> filters) noexcept override { return inner_->set_filters(filters); }
  [[nodiscard]] int wait_fd() const noexcept override { return inner_->wait_fd(); }
  [[nodiscard]] can::BusState state() const noexcept override { return inner_->state(); }
  [[nodiscard]] can::PortStats stats() const noexcept override { return inner_->stats(); }
  [[nodiscard]] std::string_view name() const noexcept override { return inner_->name(); }

 private:
  void wait_while_stalled() const noexcept {
    while (now_ns_.load(std::memory_order_acquire) < stall_until_ns_.load(std::memory_order_acquire)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  std::unique_ptr<can::Port> inner_;
  const std::atomic<std::int64_t>& stall_until_ns_;
  const std::atomic<std::int64_t>& now_ns_;
};

}  // namespace robstride::sim
