// SPDX-License-Identifier: Apache-2.0
// loop_timing --answer-in-port: a bus whose simulated motors answer inside the port, on the bus
// thread's own send, with no simulator thread. Each reply becomes readable (a timerfd) when a
// real bus would deliver it: the frame's bit time, the motor's reply latency, the reply's bit
// time. The bus loop then wakes only for its slots and its replies, as on a real bus, and no
// simulator's wake-ups share its CPUs. It does not arbitrate frames against each other.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/sim/motor.hpp"

namespace robstride::bench {

class AnsweringPort final : public can::Port {
 public:
  AnsweringPort(std::vector<sim::MotorConfig> motors, const Clock& clock, std::uint32_t bitrate = 1'000'000);
  ~AnsweringPort() override;
  AnsweringPort(const AnsweringPort&) = delete;
  AnsweringPort& operator=(const AnsweringPort&) = delete;
  AnsweringPort(AnsweringPort&&) = delete;
  AnsweringPort& operator=(AnsweringPort&&) = delete;

  can::SendStatus send(const protocol::CanFrame& frame) noexcept override;
  std::size_t receive(std::span<can::ReceivedFrame> out) noexcept override;
  std::size_t take_events(std::span<can::BusEvent> /*out*/) noexcept override { return 0; }
  bool set_filters(std::span<const can::CanFilter> /*filters*/) noexcept override { return true; }
  [[nodiscard]] int wait_fd() const noexcept override { return timer_fd_; }
  [[nodiscard]] can::BusState state() const noexcept override { return can::BusState::error_active; }
  [[nodiscard]] can::PortStats stats() const noexcept override { return stats_; }
  [[nodiscard]] std::string_view name() const noexcept override { return "answering"; }

 private:
  struct Pending {
    protocol::CanFrame frame;
    std::int64_t readable_ns = 0;
  };
  static constexpr std::size_t kPendingCapacity = 256;

  Pending* earliest() noexcept;  // nullptr: none pending
  void arm() noexcept;           // the timer at the earliest pending reply

  std::vector<std::unique_ptr<sim::Motor>> motors_;
  const Clock& clock_;
  std::uint32_t bitrate_;
  int timer_fd_;
  std::array<Pending, kPendingCapacity> pending_{};
  std::size_t count_ = 0;
  can::PortStats stats_{};
};

}  // namespace robstride::bench
