// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>

#include "robstride/can/port.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/setpoint.hpp"

namespace robstride::rt {
class WakeSignal;
}  // namespace robstride::rt

namespace robstride::core {

class BusLoop;
struct BusSnapshot;
struct BusMotorEvent;
struct BusSettings;

// What one thread may hand to a bus loop: setpoints, admin requests, the e-stop.
// A loop gives out one inbox (BusLoop::take_inbox); it is move-only, so the
// single-writer side of every hand-off below belongs to whichever thread holds it.
class BusInbox {
 public:
  BusInbox(const BusInbox&) = delete;
  BusInbox& operator=(const BusInbox&) = delete;
  BusInbox(BusInbox&& other) noexcept;
  BusInbox& operator=(BusInbox&& other) noexcept;
  ~BusInbox() = default;

  // The newest setpoint of `motor`, limited on the bus thread; a motor with trigger
  // setpoint is woken for it.
  void post(std::size_t motor, const Setpoint& setpoint) noexcept;
  // False when the request queue is full: answer the client "busy". Wakes the bus thread.
  bool submit(const AdminRequest& request) noexcept;
  // Its place in the bus's order, for a request held back before submit() (AdminSubmitter::submit).
  std::uint64_t reserve_order() noexcept;
  void request_estop(bool on) noexcept;
  [[nodiscard]] const BusSettings& settings() const noexcept;
  // The id `motor` answers at now: its configured id until a set-id moves it.
  [[nodiscard]] std::uint8_t current_id(std::size_t motor) const noexcept;

 private:
  friend class BusLoop;
  explicit BusInbox(BusLoop& loop) noexcept : loop_(&loop) {}
  BusLoop* loop_;
};

// What one thread takes from a bus loop: snapshots, motor and port events, admin results.
// One per loop (BusLoop::take_outbox), move-only like the inbox.
class BusOutbox {
 public:
  BusOutbox(const BusOutbox&) = delete;
  BusOutbox& operator=(const BusOutbox&) = delete;
  BusOutbox(BusOutbox&& other) noexcept;
  BusOutbox& operator=(BusOutbox&& other) noexcept;
  ~BusOutbox() = default;

  // True when a snapshot newer than the last one taken was published; it is then snapshot().
  bool take_snapshot() noexcept;
  // The newest snapshot taken (all zero before the first).
  [[nodiscard]] const BusSnapshot& snapshot() const noexcept;
  bool take_event(BusMotorEvent& out) noexcept;
  bool take_result(AdminResult& out) noexcept;
  // Bus-state changes, error frames, adapter loss and return, from the port.
  bool take_port_event(can::BusEvent& out) noexcept;
  // Raised once a cycle is complete and its snapshot published; the holder lowers it.
  [[nodiscard]] const rt::WakeSignal& cycle_signal() const noexcept;
  [[nodiscard]] const BusSettings& settings() const noexcept;

 private:
  friend class BusLoop;
  explicit BusOutbox(BusLoop& loop) noexcept : loop_(&loop) {}
  BusLoop* loop_;
};

}  // namespace robstride::core
