// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "robstride/protocol/can_frame.hpp"

namespace robstride::can {

struct ReceivedFrame {
  protocol::CanFrame frame;
  std::int64_t kernel_time_ns = 0;  // CLOCK_REALTIME stamped by the kernel on arrival; 0 when unavailable
  std::int64_t monotonic_ns = 0;    // CLOCK_MONOTONIC (or the sim bus clock) when the port read it
};

// The controller's fault-confinement state, from CAN error frames.
enum class BusState : std::uint8_t { error_active, error_warning, error_passive, bus_off, down };

enum class BusEventKind : std::uint8_t {
  state_changed,       // detail: the new BusState
  restarted,           // the controller left bus-off
  rx_overflow,         // the controller (or the kernel queue, detail 1) dropped received frames
  tx_overflow,         // the controller's transmit buffer overflowed
  tx_timeout,          // the driver gave up on a frame
  no_ack,              // nobody acknowledged a frame: no motor powered, or a wiring fault
  protocol_violation,  // detail: the error frame's protocol-error type byte
  transceiver,         // detail: the transceiver status byte
  arbitration_lost,
  interface_down,
  interface_up,
  interface_gone,  // the adapter disappeared (unplugged)
  reopened,        // the adapter came back and the port reopened it
};

struct BusEvent {
  BusEventKind kind;
  std::uint32_t detail = 0;
  std::int64_t monotonic_ns = 0;
};

enum class SendStatus : std::uint8_t {
  sent,
  queue_full,  // transmit queue full (ENOBUFS / EAGAIN): nothing sent, nothing blocked
  bus_down,    // interface down or gone
  failed,      // any other error, counted in send_errors
};

struct PortStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t tx_queue_full = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t rx_dropped = 0;  // frames the kernel dropped because the socket buffer was full
  std::uint64_t events_dropped = 0;
  std::uint64_t reopens = 0;
};

// Accepts frames whose (id & mask) == (filter id & mask).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = true;
};

// One CAN bus as a bus thread sees it. Nothing here blocks or allocates after
// the port is open: the bus thread waits on wait_fd() itself.
class Port {
 public:
  Port() = default;
  Port(const Port&) = delete;
  Port& operator=(const Port&) = delete;
  Port(Port&&) = delete;
  Port& operator=(Port&&) = delete;
  virtual ~Port() = default;

  virtual SendStatus send(const protocol::CanFrame& frame) noexcept = 0;
  // Sends `frames` in order, each one's outcome in `statuses` (at least as many). A transport
  // that can sends them in one call (sendmmsg(2), one wake of a simulated peer): a bus thread's
  // tick pays one system call, not one a frame.
  virtual void send_batch(std::span<const protocol::CanFrame> frames, std::span<SendStatus> statuses) noexcept {
    for (std::size_t i = 0; i < frames.size() && i < statuses.size(); ++i) {
      statuses[i] = send(frames[i]);
    }
  }
  // Moves received frames into `out` (up to its size) and returns how many;
  // fewer than its size only when nothing more was pending, so a reader that
  // got a short batch need not ask again (one call less per wake-up).
  // Also processes error frames and interface changes into events.
  virtual std::size_t receive(std::span<ReceivedFrame> out) noexcept = 0;
  // Moves pending bus events into `out` and returns how many.
  virtual std::size_t take_events(std::span<BusEvent> out) noexcept = 0;
  // Replaces the receive filters; an empty list receives everything.
  virtual bool set_filters(std::span<const CanFilter> filters) noexcept = 0;
  // Readable while frames or events are pending.
  [[nodiscard]] virtual int wait_fd() const noexcept = 0;
  [[nodiscard]] virtual BusState state() const noexcept = 0;
  [[nodiscard]] virtual PortStats stats() const noexcept = 0;
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

std::string_view bus_state_name(BusState state) noexcept;
std::string_view bus_event_name(BusEventKind kind) noexcept;
// The event's name and what its detail says: "state_changed: error_passive".
std::string describe_bus_event(const BusEvent& event);

}  // namespace robstride::can
