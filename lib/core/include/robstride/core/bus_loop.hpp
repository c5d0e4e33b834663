#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/core/config.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/core/schedule.hpp"
#include "robstride/core/triple_buffer.hpp"

namespace robstride::core {

struct BusLoopStats {
  std::uint64_t steps = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_queue_full = 0;
  std::uint64_t send_failed = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t foreign_frames = 0;  // frames from ids not configured on this bus
  std::uint64_t decode_errors = 0;
  std::uint64_t overruns = 0;        // schedule slots missed by a late thread
  std::int64_t max_lateness_ns = 0;  // worst slot lateness seen
};

struct BusSnapshot {
  std::array<MotorStatus, kMaxMotorsPerBus> motors{};
  std::size_t count = 0;
  std::int64_t time_ns = 0;
  BusLoopStats stats;
};

// One bus's control loop, driven by step(now): read what arrived, send each
// motor's frame when its slot comes, publish a snapshot. The real-time thread
// calls it between absolute sleeps; tests call it on simulated time. After
// construction it allocates nothing and takes no lock.
class BusLoop {
 public:
  BusLoop(const BusSettings& settings, can::Port& port, std::int64_t start_ns);

  // Does what is due at `now_ns`; returns when it is next due.
  std::int64_t step(std::int64_t now_ns) noexcept;

  [[nodiscard]] std::size_t motor_count() const noexcept { return channels_.size(); }
  // The index of the motor called `name`, or motor_count() when none.
  [[nodiscard]] std::size_t motor_index(std::string_view name) const noexcept;
  // The setpoint mailbox of a motor: one writer (the command side), read here.
  TripleBuffer<Setpoint>& mailbox(std::size_t motor) noexcept { return *mailboxes_[motor]; }
  // The snapshot of the bus after each step: read by one publisher.
  TripleBuffer<BusSnapshot>& snapshots() noexcept { return *snapshots_; }
  // Direct access for the bus thread's own requests (and tests).
  MotorChannel& channel(std::size_t motor) noexcept { return channels_[motor]; }
  void set_estop(bool on) noexcept;

 private:
  void receive(std::int64_t now_ns) noexcept;
  void send(std::size_t motor, std::int64_t now_ns, std::int64_t lateness_ns) noexcept;
  void publish(std::int64_t now_ns) noexcept;

  BusSettings settings_;
  can::Port& port_;
  Schedule schedule_;
  std::vector<MotorChannel> channels_;
  std::vector<std::unique_ptr<TripleBuffer<Setpoint>>> mailboxes_;
  std::unique_ptr<TripleBuffer<BusSnapshot>> snapshots_;
  std::array<std::uint8_t, 256> index_by_id_{};  // motor index + 1; 0: not on this bus
  std::array<can::ReceivedFrame, 64> received_{};
  BusLoopStats stats_;
};

}  // namespace robstride::core
