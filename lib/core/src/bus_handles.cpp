// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/bus_handles.hpp"

#include <utility>

#include "robstride/core/bus_loop.hpp"

namespace robstride::core {

BusInbox::BusInbox(BusInbox&& other) noexcept : loop_(std::exchange(other.loop_, nullptr)) {}

BusInbox& BusInbox::operator=(BusInbox&& other) noexcept {
  loop_ = std::exchange(other.loop_, nullptr);
  return *this;
}

void BusInbox::post(std::size_t motor, const Setpoint& setpoint) noexcept {
  const bool replaced_untaken = loop_->mailboxes_[motor]->write(setpoint);
  // Only a mailbox that was empty wakes the bus thread: one still holding a setpoint was already
  // announced (the thread sends it, or waits for the motor's max rate), so a client flooding
  // setpoints costs the real-time thread at most one wake-up per frame.
  if (!replaced_untaken && (loop_->setpoint_triggered_ & (std::uint64_t{1} << motor)) != 0) {
    loop_->wake_->raise();  // after write(): the woken thread finds it
  }
}

bool BusInbox::submit(const AdminRequest& request) noexcept {
  const bool queued = AdminSubmitter(*loop_->admin_queues_).submit(request);
  loop_->wake_->raise();
  return queued;
}

void BusInbox::request_estop(bool on) noexcept { loop_->request_estop(on); }

const BusSettings& BusInbox::settings() const noexcept { return loop_->settings(); }

std::uint64_t BusInbox::reserve_order() noexcept { return AdminSubmitter(*loop_->admin_queues_).reserve_order(); }

std::uint8_t BusInbox::current_id(std::size_t motor) const noexcept { return loop_->current_id(motor); }

BusOutbox::BusOutbox(BusOutbox&& other) noexcept : loop_(std::exchange(other.loop_, nullptr)) {}

BusOutbox& BusOutbox::operator=(BusOutbox&& other) noexcept {
  loop_ = std::exchange(other.loop_, nullptr);
  return *this;
}

bool BusOutbox::take_snapshot() noexcept { return loop_->snapshots_->update(); }

const BusSnapshot& BusOutbox::snapshot() const noexcept { return loop_->snapshots_->read_slot(); }

bool BusOutbox::take_event(BusMotorEvent& out) noexcept { return loop_->events_->try_pop(out); }

bool BusOutbox::take_result(AdminResult& out) noexcept { return AdminResultReader(*loop_->admin_queues_).take(out); }

bool BusOutbox::take_port_event(can::BusEvent& out) noexcept { return loop_->port_events_->try_pop(out); }

const rt::WakeSignal& BusOutbox::cycle_signal() const noexcept { return *loop_->cycle_done_; }

const BusSettings& BusOutbox::settings() const noexcept { return loop_->settings(); }

}  // namespace robstride::core
