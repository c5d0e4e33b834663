// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/core/admin_engine.hpp"
#include "robstride/core/bus_handles.hpp"
#include "robstride/core/estop_ledger.hpp"
#include "robstride/core/lateness_stats.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/core/reply_gather.hpp"
#include "robstride/core/schedule.hpp"
#include "robstride/core/settings.hpp"
#include "robstride/protocol/mit_bridge.hpp"
#include "robstride/rt/spsc_queue.hpp"
#include "robstride/rt/triple_buffer.hpp"
#include "robstride/rt/wake_signal.hpp"

namespace robstride::core {

struct BusLoopStats {
  std::uint64_t steps = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_queue_full = 0;
  std::uint64_t send_failed = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t foreign_frames = 0;    // frames from ids not configured on this bus
  std::uint64_t untrusted_frames = 0;  // replies addressed to another host id: not this daemon's
  std::uint64_t decode_errors = 0;
  std::uint64_t not_bridged = 0;  // frames for MIT-protocol motors that protocol has no equivalent of: not sent
  std::uint64_t overruns = 0;     // schedule slots missed by a late thread
  std::uint64_t admin_slots = 0;  // slots lent to admin operations
  std::uint64_t scan_probes = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t results_dropped = 0;
  can::BusState bus_state = can::BusState::error_active;
  std::uint64_t error_frames = 0;  // CAN error frames the controller reported
  std::uint64_t rx_dropped = 0;    // frames the kernel dropped (socket buffer full)
  std::uint64_t reopens = 0;       // times the adapter came back and was reopened
  std::uint64_t port_events_dropped = 0;
  std::int64_t max_lateness_ns = 0;  // worst slot lateness since start
  LatenessSummary lateness;          // over the last complete window
  double bus_load = 0;               // wire bits sent and received over the last window ÷ bitrate
};

struct BusSnapshot {
  std::array<MotorStatus, kMaxMotorsPerBus> motors{};
  std::array<std::int64_t, kMaxMotorsPerBus> next_slot_ns{};  // when each motor's next frame is due
  std::size_t count = 0;
  std::int64_t time_ns = 0;
  BusLoopStats stats;
};

// A state change of motor `motor`, for the event log and the DDS events topic.
struct BusMotorEvent {
  std::uint8_t motor = 0;
  MotorEvent event;
};

// One bus's control loop, driven by step(now): read what arrived, run the
// admin engine, send each motor's frame when its slot comes (or, with trigger
// setpoint, when a fresh setpoint may go), publish a snapshot and the motors' events. The real-time thread calls it
// whenever it wakes (a deadline, a frame on the port, the wake signal); tests call it on simulated time. After
// construction it allocates nothing and takes no lock.
class BusLoop : private ProbeSink, private MotorMoveSink {
 public:
  static constexpr std::size_t kEventCapacity = 256;
  static constexpr std::int64_t kStatsWindowNs = 1'000'000'000;
  static constexpr std::int64_t kOtherProtocolProbeNs = 200'000'000;

  BusLoop(const BusSettings& settings, can::Port& port, std::int64_t start_ns);

  // Starts the schedule at the first point of its grid at or after `now_ns`, at the bus's phase:
  // called by the thread that runs the loop, so the first slots are not late by the time it took
  // to start.
  void begin(std::int64_t now_ns) noexcept { schedule_.start_on_grid(now_ns, settings_.phase); }
  // Does what is due at `now_ns`; returns when it is next due.
  std::int64_t step(std::int64_t now_ns) noexcept;

  [[nodiscard]] const BusSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] std::size_t motor_count() const noexcept { return channels_.size(); }
  // The index of the motor called `name`, or motor_count() when none.
  [[nodiscard]] std::size_t motor_index(std::string_view name) const noexcept;
  // Any thread: the id motor `motor` answers at now (a set-id moves it away from its configured id).
  [[nodiscard]] std::uint8_t current_id(std::size_t motor) const noexcept {
    return current_ids_[motor].load(std::memory_order_acquire);
  }

  // ---- other threads ----
  // The intake side (setpoints, requests, e-stop) and the publishing side (snapshots,
  // events, results), each handed out once: a second call throws std::logic_error.
  BusInbox take_inbox();
  BusOutbox take_outbox();
  // Any thread: takes effect at the next step, ahead of everything queued, and wakes the bus thread.
  // Every e-stop is applied, however soon its release follows (EstopLedger).
  void request_estop(bool on) noexcept {
    estop_ledger_.record(on);
    wake_->raise();
  }
  // The stepping thread: an e-stop no release undoes, for the stop at shutdown.
  void estop_for_shutdown() noexcept;
  // Readable while the port holds frames or events: the bus thread waits on it.
  [[nodiscard]] int port_wait_fd() const noexcept { return port_.wait_fd(); }
  // Raised by the inbox's submit(), e-stop, and setpoints of trigger-setpoint motors;
  // the bus thread waits on it beside the port, and lowers it when its wait saw it
  // raised, before the step looks for the work: a raise after that wakes the next wait.
  [[nodiscard]] const rt::WakeSignal& wake_signal() const noexcept { return *wake_; }

  // ---- the stepping thread only (or any thread once it has been joined) ----
  // Until when the bus thread may leave the port out of its wait, the open cycles' replies to
  // be taken together then (ReplyGather); 0: watch the port.
  [[nodiscard]] std::int64_t gather_until_ns() const noexcept;
  MotorChannel& channel(std::size_t motor) noexcept { return channels_[motor]; }
  // Every slot's lateness since construction: for benchmarks, read after the run.
  [[nodiscard]] LatenessSummary lifetime_lateness() const noexcept { return lifetime_lateness_.summary(); }
  [[nodiscard]] const BusLoopStats& stats() const noexcept { return stats_; }

 private:
  void apply_estop() noexcept;
  void set_estop(bool on) noexcept;
  void receive(std::int64_t now_ns) noexcept;
  void take_port_events() noexcept;
  friend class BusInbox;
  friend class BusOutbox;

  void send(std::size_t motor, std::int64_t now_ns) noexcept;
  void count_lateness(std::int64_t lateness_ns) noexcept;
  // Sends the frames of trigger-setpoint motors whose fresh (or owed) setpoint may go now; returns
  // when the next one that waits for its max rate may go.
  std::int64_t send_triggered(std::int64_t now_ns, std::uint64_t& sent) noexcept;
  // Every frame for a configured motor goes through its envelope (frame_guard.hpp) here.
  void send_guarded(std::size_t motor, const protocol::Message& message) noexcept;
  bool send_probe(const protocol::Message& message) noexcept override;
  bool send_mit_probe(const protocol::Message& message) noexcept override;
  // Every kOtherProtocolProbeNs an offline motor's slot asks in the other protocol instead (a motor
  // switched, or configured with the wrong one, is named rather than left offline); the MIT probe only
  // while no other node has sent an 11-bit frame on the bus.
  bool probe_other_protocol(std::size_t motor, std::int64_t now_ns) noexcept;
  void motor_moved(std::size_t motor, std::uint8_t from, std::uint8_t to) noexcept override;
  bool send_frame(const protocol::Message& message, const protocol::Ranges& ranges) noexcept;
  void send_mit(std::size_t motor, const protocol::Message& message) noexcept;
  bool send_bridged(const protocol::Message& message, protocol::mit::BridgeState& bridge,
                    const protocol::Ranges& ranges) noexcept;
  // Sends `frame`, or while a step sends its slots, adds it to the step's batch (then true).
  bool send_encoded(const protocol::CanFrame& frame) noexcept;
  // Sends the step's batch in one port call.
  void flush_outgoing() noexcept;
  bool count_sent(const protocol::CanFrame& frame, can::SendStatus status) noexcept;
  // An 11-bit frame: true when it was a reply from one of this bus's MIT-protocol motors.
  bool receive_mit(const protocol::CanFrame& frame, std::int64_t now_ns) noexcept;
  // An answer to an MIT-protocol probe (a scan's, or probe_other_protocol's) from an id without an MIT channel.
  bool receive_mit_probe_answer(const protocol::CanFrame& frame, std::uint8_t id, std::int64_t now_ns) noexcept;
  void deliver(std::size_t motor, std::uint8_t id, const protocol::Message& reply, std::int64_t now_ns,
               protocol::Protocol spoken) noexcept;
  [[nodiscard]] bool addressed_to_us(const protocol::CanFrame& frame) const noexcept;
  void drain_events(std::size_t motor) noexcept;
  // Whether any of `members` still awaits its reply.
  [[nodiscard]] bool awaited(std::uint64_t members) const noexcept;
  // Closes every open cycle whose members `done` says are through; whether one was. `answered`:
  // they all replied (the gather learns its round trip), not missed at a member's next slot.
  template <typename Done>
  bool close_cycles(Done done, bool answered, std::int64_t now_ns) noexcept {
    bool closed = false;
    for (std::size_t c = 0; c < open_cycle_count_;) {
      const OpenCycle& cycle = open_cycles_[c];
      if (done(cycle.members)) {
        if (answered) {
          gather_.completed(member_count(cycle.members), now_ns - cycle.opened_ns, cycle.late);
        }
        open_cycles_[c] = open_cycles_[--open_cycle_count_];
        closed = true;
      } else {
        ++c;
      }
    }
    return closed;
  }
  void open_cycle(std::uint64_t members, std::int64_t now_ns) noexcept;
  static std::size_t member_count(std::uint64_t members) noexcept;
  void publish(std::int64_t now_ns) noexcept;

  BusSettings settings_;
  can::Port& port_;
  Schedule schedule_;
  std::vector<MotorChannel> channels_;
  std::vector<std::unique_ptr<rt::TripleBuffer<Setpoint>>> mailboxes_;
  std::unique_ptr<rt::TripleBuffer<BusSnapshot>> snapshots_;
  std::unique_ptr<rt::FixedSpscQueue<BusMotorEvent, kEventCapacity>> events_;
  std::unique_ptr<rt::FixedSpscQueue<can::BusEvent, kEventCapacity>> port_events_;
  std::array<can::BusEvent, 16> port_event_buffer_{};
  std::unique_ptr<AdminQueues> admin_queues_ = std::make_unique<AdminQueues>();
  std::unique_ptr<AdminEngine> admin_;
  EstopLedger estop_ledger_;
  EstopLedger::Applied estop_applied_;
  bool estop_latched_ = false;
  std::unique_ptr<rt::WakeSignal> wake_ = std::make_unique<rt::WakeSignal>();
  std::unique_ptr<rt::WakeSignal> cycle_done_ = std::make_unique<rt::WakeSignal>();
  bool inbox_taken_ = false;
  bool outbox_taken_ = false;
  std::uint64_t setpoint_triggered_ = 0;  // bit per motor with trigger setpoint
  // A cycle: the motors whose slot frames went out in one step (bit per motor), and when its
  // replies are to be taken together (ReplyGather; 0: as they come). `late`: a step at or after
  // that deadline found it still waiting, and the port is watched for the rest.
  struct OpenCycle {
    std::uint64_t members = 0;
    std::int64_t opened_ns = 0;
    std::int64_t gather_ns = 0;
    bool late = false;
  };
  // A motor is in one open cycle at most (its next slot closes the one it is in), so there are
  // never more than motors.
  std::array<OpenCycle, kMaxMotorsPerBus> open_cycles_{};
  std::size_t open_cycle_count_ = 0;
  ReplyGather gather_;
  bool estop_ = false;
  std::array<std::uint8_t, 256> index_by_id_{};  // motor index + 1; 0: not on this bus
  std::array<protocol::mit::BridgeState, kMaxMotorsPerBus> bridges_{};
  protocol::mit::BridgeState probe_bridge_;  // for answers to MIT probes of ids with no MIT-protocol channel
  std::array<std::int64_t, kMaxMotorsPerBus> next_other_probe_ns_{};
  // An 11-bit frame came that none of this bus's motors sent (the port's filters pass those at a
  // configured motor's id, where another node would also hear the MIT probe).
  bool other_standard_node_ = false;
  std::array<std::atomic<std::uint8_t>, kMaxMotorsPerBus> current_ids_{};
  std::array<can::ReceivedFrame, 64> received_{};
  // The frames a step's slots send, handed to the port together (at most one a motor).
  std::array<protocol::CanFrame, kMaxMotorsPerBus> outgoing_{};
  std::array<can::SendStatus, kMaxMotorsPerBus> outgoing_status_{};
  std::size_t outgoing_count_ = 0;
  bool batching_ = false;
  BusLoopStats stats_;
  LatenessStats window_lateness_;
  LatenessStats lifetime_lateness_;
  std::uint64_t window_bits_ = 0;
  std::int64_t window_start_ns_ = 0;
};

}  // namespace robstride::core
