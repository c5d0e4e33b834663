#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/can/spsc_queue.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/core/schedule.hpp"

namespace robstride::core {

// Where the admin engine sends scan probes: frames to ids without a slot,
// counted and timed like every other frame of the bus.
class ProbeSink {
 public:
  virtual bool send_probe(const protocol::Message& message) noexcept = 0;

 protected:
  ProbeSink() = default;
  ProbeSink(const ProbeSink&) = default;
  ProbeSink& operator=(const ProbeSink&) = default;
  virtual ~ProbeSink() = default;
};

// Runs admin operations on the bus thread, one at a time. A frame for a
// configured motor goes out in that motor's own slot, in place of its poll or
// command, so the bus carries exactly the budgeted frames and no motor's rate
// changes; the reply in that period is then the operation's. Scan probes go
// to ids without slots, paced to the bus's spare room. Also runs each motor's
// start-up configuration (canTimeout, params with drift report, run_mode)
// when it is first seen, and again when it returns from offline. A
// configuration that got no answer is tried again after a pause that doubles
// (a motor that answers its polls but missed a few frames must not stay
// unusable); an enable for a motor still waiting for its configuration runs
// the configuration first.
// Fixed storage: nothing allocates after construction.
class AdminEngine {
 public:
  static constexpr std::size_t kRequestCapacity = 32;
  static constexpr std::size_t kResultCapacity = 64;
  static constexpr std::size_t kMaxSteps = 128;
  static constexpr std::size_t kMaxParamsPerMotor = (kMaxSteps - 4) / 3;
  static constexpr int kAttempts = 3;
  static constexpr std::int64_t kSaveAckTimeoutNs = 500'000'000;
  static constexpr std::int64_t kProbeTimeoutNs = 5'000'000;
  static constexpr std::int64_t kEnableTimeoutNs = 1'000'000'000;
  static constexpr std::int64_t kDisableTimeoutNs = 500'000'000;
  static constexpr std::int64_t kSetupRetryFirstNs = 100'000'000;
  static constexpr std::int64_t kSetupRetryMaxNs = 5'000'000'000;

  // `periods_ns[i]` is motor i's slot period; `spare_load` the fraction of
  // the bus the control frames leave free.
  AdminEngine(std::vector<MotorChannel>& channels, std::vector<std::int64_t> periods_ns, can::Port& port,
              ProbeSink& probes, std::uint8_t host_id, std::uint32_t bitrate, double spare_load);

  // Producer side (one non-real-time thread): false when the queue is full.
  bool submit(const AdminRequest& request) noexcept { return requests_.try_push(request); }
  // Consumer side (one non-real-time thread).
  bool take_result(AdminResult& out) noexcept { return results_.try_pop(out); }

  // The bus thread's side.
  void step(std::int64_t now_ns) noexcept;
  [[nodiscard]] bool wants_slot(std::size_t motor) const noexcept;
  protocol::Message take_slot(std::int64_t now_ns) noexcept;
  void on_reply(std::uint8_t can_id, const protocol::Message& reply, std::int64_t now_ns) noexcept;
  [[nodiscard]] std::int64_t next_due_ns() const noexcept;
  [[nodiscard]] std::uint64_t probes_sent() const noexcept { return probes_sent_; }
  [[nodiscard]] std::uint64_t results_dropped() const noexcept { return results_dropped_; }
  [[nodiscard]] bool busy() const noexcept { return kind_ != Kind::idle; }
  // A scan asks motors to answer other host ids; their replies are this daemon's meanwhile.
  [[nodiscard]] bool listens_for_host(std::uint8_t host_id) const noexcept;

 private:
  enum class Kind : std::uint8_t { idle, frames, condition, scan };
  enum class Expect : std::uint8_t { feedback, read, save_ack, device_id, version };
  enum class Check : std::uint8_t { none, verify, drift, adopt_run_mode };
  struct Step {
    protocol::Message frame;
    Expect expect = Expect::feedback;
    Check check = Check::none;
    std::uint16_t param = 0;
    double expected = 0;
    std::int64_t timeout_ns = 0;
  };

  void start(const AdminRequest& request, std::int64_t now_ns, bool may_hold = true) noexcept;
  void start_next(std::int64_t now_ns) noexcept;
  void start_setup(std::size_t motor, std::int64_t now_ns) noexcept;
  // The motor is online and waits for a start-up configuration that may run.
  [[nodiscard]] bool setup_startable(std::size_t motor) const noexcept;
  [[nodiscard]] bool setup_due(std::size_t motor, std::int64_t now_ns) const noexcept;
  void setup_finished(AdminStatus status) noexcept;
  void plan(const AdminRequest& request) noexcept;
  void add_write(std::uint16_t param, double value) noexcept;
  void add_read(std::uint16_t param, Check check, double expected) noexcept;
  void add_frame(const protocol::Message& frame, Expect expect, std::int64_t timeout_ns) noexcept;
  void check_condition(std::int64_t now_ns) noexcept;
  void scan_step(std::int64_t now_ns) noexcept;
  void on_read(const protocol::ParamReadReply& reply) noexcept;
  void record_found(std::uint8_t can_id, const protocol::Uid& uid, std::int64_t now_ns) noexcept;
  void advance() noexcept;
  void finish(AdminStatus status, AdminDetail detail) noexcept;
  void emit(const AdminResult& result) noexcept;
  [[nodiscard]] std::int64_t reply_timeout_ns(std::size_t motor) const noexcept;
  // Scan and set-id listen to ids the port's filters would drop.
  void listen_to_every_id() noexcept;

  std::vector<MotorChannel>& channels_;
  std::vector<std::int64_t> periods_ns_;
  can::Port& port_;
  ProbeSink& probes_;
  std::uint8_t host_id_;
  std::int64_t probe_interval_ns_;
  can::SpscQueue<AdminRequest> requests_;
  can::SpscQueue<AdminResult> results_;

  Kind kind_ = Kind::idle;
  AdminRequest op_;
  AdminRequest held_;  // an enable waiting for its motor's configuration, while holding_
  AdminResult result_;
  std::array<Step, kMaxSteps> steps_{};
  std::size_t step_count_ = 0;
  std::size_t cursor_ = 0;
  int attempts_ = 0;
  bool waiting_ = false;
  bool holding_ = false;
  std::int64_t deadline_ns_ = 0;
  std::int64_t started_ns_ = 0;
  std::int64_t op_deadline_ns_ = 0;
  std::uint8_t scan_id_ = 0;
  std::size_t scan_host_ = 0;
  std::int64_t next_probe_ns_ = 0;
  std::int64_t now_ns_ = 0;  // of the current step() or on_reply()
  std::array<std::int64_t, kMaxMotorsPerBus> setup_retry_at_ns_{};
  std::array<std::int64_t, kMaxMotorsPerBus> setup_backoff_ns_{};
  std::array<bool, kMaxMotorsPerBus> setup_blocked_{};
  std::array<bool, kMaxMotorsPerBus> started_once_{};
  std::array<can::CanFilter, kMaxMotorsPerBus> reply_filters_{};
  bool listening_to_every_id_ = false;
  std::uint64_t probes_sent_ = 0;
  std::uint64_t results_dropped_ = 0;
};

}  // namespace robstride::core
