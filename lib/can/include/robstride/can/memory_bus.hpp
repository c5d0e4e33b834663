// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>

#include "robstride/can/port.hpp"
#include "robstride/clock/clock.hpp"

namespace robstride::can {

class MemoryPort;

// An in-process CAN bus: every frame one endpoint sends reaches every other
// endpoint, stamped with the bus clock. It is the `sim` backend: the daemon's
// bus thread holds one endpoint, the simulated motors another.
//
// Each ordered pair of endpoints has its own bounded single-producer /
// single-consumer queue, so sending and receiving take no locks and allocate
// nothing. Attach every endpoint before the first frame is sent.
class MemoryBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 8;

  explicit MemoryBus(std::string name, const Clock& clock, std::size_t queue_capacity = 1024);
  ~MemoryBus();
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;
  MemoryBus(MemoryBus&&) = delete;
  MemoryBus& operator=(MemoryBus&&) = delete;

  // A new endpoint; throws std::logic_error after traffic has started or when
  // kMaxEndpoints are attached. The port must not outlive the bus.
  std::unique_ptr<Port> attach(std::string endpoint_name);

  // Fault injection, from one thread: take the bus down (sends fail with
  // bus_down, state() reports down) or bring it back.
  void set_down(bool down) noexcept;
  // Delivers an event (for example a bus-off state change) to every endpoint.
  void inject_event(BusEventKind kind, std::uint32_t detail = 0) noexcept;

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const Clock& clock() const noexcept { return clock_; }

 private:
  friend class MemoryPort;
  struct Link;
  Link& link(std::size_t from, std::size_t to) noexcept;

  std::string name_;
  const Clock& clock_;
  std::size_t capacity_;
  std::array<MemoryPort*, kMaxEndpoints> endpoints_{};
  std::size_t endpoint_count_ = 0;
  std::atomic<bool> started_{false};
  std::atomic<bool> down_{false};
  std::array<std::unique_ptr<Link>, kMaxEndpoints * kMaxEndpoints> links_;
};

}  // namespace robstride::can
