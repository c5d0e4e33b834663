// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "robstride/can/forwarding_port.hpp"

namespace robstride::sim {

// The host's end of a sim bus. It blocks in send and receive while the bus says the
// host is stalled (a hung adapter driver): how a stuck bus thread is made on purpose.
class HostPort final : public can::ForwardingPort {
 public:
  HostPort(std::unique_ptr<can::Port> inner, const std::atomic<std::int64_t>& stall_until_ns,
           const std::atomic<std::int64_t>& now_ns)
      : ForwardingPort(std::move(inner)), stall_until_ns_(stall_until_ns), now_ns_(now_ns) {}

  can::SendStatus send(const protocol::CanFrame& frame) noexcept override {
    wait_while_stalled();
    return inner().send(frame);
  }
  void send_batch(std::span<const protocol::CanFrame> frames, std::span<can::SendStatus> statuses) noexcept override {
    wait_while_stalled();
    inner().send_batch(frames, statuses);
  }
  std::size_t receive(std::span<can::ReceivedFrame> out) noexcept override {
    wait_while_stalled();
    return inner().receive(out);
  }

 private:
  void wait_while_stalled() const noexcept {
    while (now_ns_.load(std::memory_order_acquire) < stall_until_ns_.load(std::memory_order_acquire)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  const std::atomic<std::int64_t>& stall_until_ns_;
  const std::atomic<std::int64_t>& now_ns_;
};

}  // namespace robstride::sim
