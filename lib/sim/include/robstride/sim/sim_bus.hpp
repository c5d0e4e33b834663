// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "robstride/can/memory_bus.hpp"
#include "robstride/can/port.hpp"
#include "robstride/clock/clock.hpp"
#include "robstride/sim/motor.hpp"

namespace robstride::sim {

// Per-frame probabilities of what the wire does to a frame, drawn from the
// bus's seeded generator. `corrupt` flips one payload bit and delivers the
// frame: it models a faulty adapter or bridge (a real CAN controller would
// catch it by CRC), so that decoders are tested against garbage.
struct WireFaults {
  double drop = 0;
  double corrupt = 0;
  double duplicate = 0;
  double delay = 0;
  std::int64_t delay_ns = 2'000'000;
};

struct SimBusConfig {
  std::string name = "sim0";
  std::uint32_t bitrate = 1'000'000;
  std::size_t tx_queue_frames = 32;  // per node, like a controller's or a socket's queue
  std::uint64_t seed = 1;
};

struct SimBusStats {
  std::uint64_t frames_on_wire = 0;
  std::int64_t busy_ns = 0;  // time the wire carried frames (bus load = busy / elapsed)
  std::uint64_t dropped = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t delayed = 0;
  std::uint64_t tx_overflow = 0;      // frames refused because a node's TX queue was full
  std::uint64_t lost_in_bus_off = 0;  // frames that could not be sent while the bus was off
};

// A CAN bus with simulated motors on it. Frames hold the wire for their real
// duration (frame_bits at `bitrate`); when several nodes have frames pending
// the lowest identifier wins arbitration. External nodes are Ports: an
// in-process endpoint from connect() (the daemon's `interface: sim`) or any
// attached port such as a SocketCanPort on vcan0 (robstride-sim).
//
// Drive it with run_until() on a ManualClock for deterministic tests, or
// start() a thread that follows the real clock.
class SimBus {
 public:
  using Command = std::function<void(SimBus&, std::int64_t now_ns)>;

  SimBus(SimBusConfig config, const Clock& clock);
  ~SimBus();
  SimBus(const SimBus&) = delete;
  SimBus& operator=(const SimBus&) = delete;
  SimBus(SimBus&&) = delete;
  SimBus& operator=(SimBus&&) = delete;

  // Set-up, before start() or the first run_until().
  Motor& add_motor(const MotorConfig& config);
  std::unique_ptr<can::Port> connect(std::string endpoint_name);
  void attach(can::Port& external);

  // Called on the bus thread for every frame that completes on the wire,
  // before wire faults act on it (for logs; set before start()).
  using FrameObserver = std::function<void(const protocol::CanFrame&, std::int64_t end_ns)>;
  void set_frame_observer(FrameObserver observer) { observer_ = std::move(observer); }

  // Processes every event up to `t_ns` (frames on the wire, replies, reports,
  // physics), taking what external nodes sent first.
  void run_until(std::int64_t t_ns);
  void start();
  void stop();

  // Runs `command` on the bus's own thread at its next step (or at `at_ns`):
  // the way to inject faults while the bus runs.
  void post(Command command, std::int64_t at_ns = 0);

  // Valid from the bus thread or a command, or when the bus is not running.
  void set_wire_faults(const WireFaults& faults) noexcept { faults_ = faults; }
  // Faults on the frames one motor sends (its replies lost, doubled, garbled,
  // late), on top of the bus-wide ones. False when no such motor.
  bool set_motor_wire_faults(std::uint8_t motor_id, const WireFaults& faults) noexcept;
  void bus_off(std::int64_t duration_ns) noexcept;
  // The ports connect() gave out block in send and receive for `duration_ns` of bus
  // time, like a hung adapter driver: the host's bus thread stalls (a started bus only).
  void stall_host(std::int64_t duration_ns) noexcept;
  Motor* motor(std::uint8_t id) noexcept;
  std::vector<Motor*> motors();
  [[nodiscard]] SimBusStats stats() const;
  [[nodiscard]] std::int64_t now_ns() const noexcept { return now_.load(std::memory_order_acquire); }
  [[nodiscard]] const SimBusConfig& config() const noexcept { return config_; }

 private:
  struct Node {
    Motor* motor = nullptr;
    can::Port* port = nullptr;
    std::deque<protocol::CanFrame> tx;
    WireFaults faults;
  };
  struct Delayed {
    protocol::CanFrame frame;
    std::size_t from;
    std::int64_t at_ns;
  };
  struct Scheduled {
    std::int64_t at_ns;
    Command command;
  };

  void pull_external();
  // run_until's events after what external nodes sent was taken.
  void process_until(std::int64_t t_ns);
  void collect_motor_output();
  void start_transmission_if_idle();
  void finish_transmission();
  void deliver(const protocol::CanFrame& frame, std::size_t from);
  void run_commands();
  [[nodiscard]] std::int64_t next_event_ns() const;
  void thread_main(const std::atomic<bool>& running);
  void set_bus_off(bool off);

  // Stamps frames with the bus's own time, which may run ahead of the clock
  // while the bus catches up; readable from any thread.
  class WireClock final : public Clock {
   public:
    explicit WireClock(const SimBus& bus) : bus_(bus) {}
    [[nodiscard]] std::int64_t now_ns() const noexcept override { return bus_.now_ns(); }

   private:
    const SimBus& bus_;
  };

  SimBusConfig config_;
  const Clock& clock_;
  std::atomic<std::int64_t> now_;
  WireClock wire_clock_{*this};
  std::vector<std::unique_ptr<Motor>> motors_;
  std::vector<Node> nodes_;
  std::vector<std::unique_ptr<can::MemoryBus>> links_;  // one in-process link per connect()
  std::vector<std::unique_ptr<can::Port>> engine_endpoints_;

  bool wire_busy_ = false;
  std::int64_t wire_end_ns_ = 0;
  std::size_t wire_from_ = 0;
  protocol::CanFrame wire_frame_;
  std::int64_t bus_off_until_ns_ = 0;
  std::atomic<std::int64_t> host_stall_until_ns_{0};
  bool bus_is_off_ = false;

  FrameObserver observer_;
  WireFaults faults_;
  std::mt19937_64 rng_;
  std::vector<Delayed> delayed_;
  SimBusStats stats_;

  std::mutex commands_mutex_;
  std::vector<Scheduled> commands_;
  std::vector<Scheduled> due_;

  std::atomic<bool> running_{false};
  std::thread thread_;
  mutable std::mutex stats_mutex_;
  SimBusStats published_stats_;
};

}  // namespace robstride::sim
