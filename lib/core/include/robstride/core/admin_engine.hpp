// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "robstride/can/port.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/admin_plan.hpp"
#include "robstride/core/admin_queues.hpp"
#include "robstride/core/flash_guard.hpp"
#include "robstride/core/motor_channel.hpp"
#include "robstride/core/reply_filters.hpp"
#include "robstride/core/scan_run.hpp"
#include "robstride/core/schedule.hpp"
#include "robstride/core/setup_schedule.hpp"

namespace robstride::core {

// Told when a set-id moved a motor, so the loop's id lookup follows it.
class MotorMoveSink {
 public:
  virtual void motor_moved(std::size_t motor, std::uint8_t from, std::uint8_t to) noexcept = 0;

 protected:
  MotorMoveSink() = default;
  MotorMoveSink(const MotorMoveSink&) = default;
  MotorMoveSink& operator=(const MotorMoveSink&) = default;
  virtual ~MotorMoveSink() = default;
};

// Runs admin operations on the bus thread, one at a time: the steps of their
// plan (admin_plan.hpp), each in the motor's own slot, in place of its poll or
// command, so the bus carries exactly the budgeted frames and no motor's rate
// changes; the reply in that period is then the operation's. Lifecycle
// operations (enable, disable, clear-fault, set-mode) are asked of the motor's
// channel and end when its state shows them done. Scans run as a ScanRun; each
// motor's start-up configuration when its SetupSchedule says so (an enable for a
// motor still waiting for its configuration runs the configuration first).
// A plan that stores to flash passes the motor's FlashGuard first, or is
// answered busy with when the next store may go. A set-id that succeeds moves the
// motor's channel, filters and id to the new id (and tells the MotorMoveSink).
// Fixed storage: nothing allocates after construction. The engine is the bus thread's alone: requests
// reach it and results leave it through the AdminQueues, whose other sides belong to other threads.
class AdminEngine {
 public:
  static constexpr int kAttempts = 3;
  static constexpr std::int64_t kSaveAckTimeoutNs = 500'000'000;
  // A set-id whose answer never came: the new id is asked this many times more, each waiting at
  // least kFoundLateTimeoutNs, before the motor counts as lost.
  static constexpr int kFoundLateAttempts = 5;
  static constexpr std::int64_t kFoundLateTimeoutNs = 100'000'000;
  static constexpr std::int64_t kEnableTimeoutNs = 1'000'000'000;
  static constexpr std::int64_t kDisableTimeoutNs = 500'000'000;

  // `periods_ns[i]` is motor i's slot period; `spare_load` the fraction of
  // the bus the control frames leave free.
  AdminEngine(std::vector<MotorChannel>& channels, std::vector<std::int64_t> periods_ns, AdminBusSide queues,
              can::Port& port, ProbeSink& probes, MotorMoveSink& moves, std::uint8_t host_id, std::uint32_t bitrate,
              double spare_load);

  void step(std::int64_t now_ns) noexcept;
  [[nodiscard]] bool wants_slot(std::size_t motor) const noexcept;
  protocol::Message take_slot(std::int64_t now_ns) noexcept;
  // Whether the frame take_slot() sends next is answered by the device at `id` (a set-id's probes of
  // other ids, and of the old one after the move, are not: the motor's silence there is no miss).
  [[nodiscard]] bool slot_answered_by(std::uint8_t id) const noexcept;
  // A set-id waits to hear nothing from `id`: the motor's own polls there go unanswered too.
  [[nodiscard]] bool awaits_silence_from(std::uint8_t id) const noexcept;
  // `spoken`: the protocol the frame came in (an MIT-protocol reply arrives bridged, mit_bridge.hpp).
  void on_reply(std::uint8_t can_id, const protocol::Message& reply, std::int64_t now_ns,
                protocol::Protocol spoken = protocol::Protocol::private_can) noexcept;
  [[nodiscard]] bool scanning_mit() const noexcept { return kind_ == Kind::scan && scan_.probes_mit(); }
  [[nodiscard]] std::int64_t next_due_ns() const noexcept;
  [[nodiscard]] std::uint64_t probes_sent() const noexcept { return scan_.probes_sent(); }
  [[nodiscard]] std::uint64_t results_dropped() const noexcept { return results_dropped_; }
  // The e-stop was set: every enable submitted so far is superseded.
  void on_estop() noexcept;
  // A scan asks motors to answer other host ids; their replies are this daemon's meanwhile.
  [[nodiscard]] bool listens_for_host(std::uint8_t host_id) const noexcept {
    return kind_ == Kind::scan && scan_.listens_for_host(host_id);
  }

 private:
  enum class Kind : std::uint8_t { idle, frames, condition, scan };

  struct Urgent {
    AdminRequest request;
    std::int64_t started_ns = 0;
    std::int64_t deadline_ns = 0;
    bool active = false;
  };
  // admin_urgent.cpp: applies every reload's limits waiting; takes new disables and clear-faults,
  // and ends those whose state shows them done.
  void serve_live() noexcept;
  void serve_urgent(std::int64_t now_ns) noexcept;
  void start_urgent(const AdminRequest& request, std::int64_t now_ns, Urgent& slot) noexcept;
  void check_urgent(Urgent& slot, std::int64_t now_ns) noexcept;
  void finish_urgent(Urgent& slot, AdminStatus status, AdminDetail detail) noexcept;
  // Ends the enable of `motor` that runs or waits for its configuration, if one does.
  void supersede_enable(std::size_t motor) noexcept;

  void start(const AdminRequest& request, std::int64_t now_ns, bool may_hold = true) noexcept;
  void start_next(std::int64_t now_ns) noexcept;
  void start_setup(std::size_t motor, std::int64_t now_ns) noexcept;
  [[nodiscard]] bool setup_due(std::size_t motor, std::int64_t now_ns) const noexcept;
  void setup_finished(AdminStatus status) noexcept;
  void start_plan(const AdminRequest& request) noexcept;
  void check_condition(std::int64_t now_ns) noexcept;
  void scan_step(std::int64_t now_ns) noexcept;
  void advance() noexcept;
  void finish(AdminStatus status, AdminDetail detail) noexcept;
  void follow_moved_motor() noexcept;
  void emit(const AdminResult& result) noexcept;
  [[nodiscard]] std::int64_t reply_timeout_ns(std::size_t motor) const noexcept;
  // Scan and set-id listen to ids the port's filters would drop.
  void listen_to_every_id() noexcept;

  std::vector<MotorChannel>& channels_;
  std::vector<std::int64_t> periods_ns_;
  can::Port& port_;
  ProbeSink& probes_;
  MotorMoveSink& moves_;
  AdminBusSide queues_;
  std::array<Urgent, AdminQueues::kUrgentCapacity> urgent_{};

  AdminRequest op_;
  AdminRequest held_;  // an enable waiting for its motor's configuration, while holding_
  AdminResult result_;
  AdminPlan plan_;
  ScanRun scan_;
  SetupSchedule setup_;
  ReplyFilters reply_filters_;
  std::array<FlashGuard, kMaxMotorsPerBus> flash_{};
  std::array<std::uint64_t, kMaxMotorsPerBus> stopped_at_{};  // the order of each motor's last disable or e-stop
  std::size_t cursor_ = 0;
  std::int64_t deadline_ns_ = 0;
  std::int64_t op_deadline_ns_ = 0;
  std::int64_t now_ns_ = 0;  // of the current step() or on_reply()
  std::uint64_t results_dropped_ = 0;
  int attempts_ = 0;
  std::array<std::uint8_t, kMaxMotorsPerBus> ids_{};
  std::uint8_t host_id_;
  Kind kind_ = Kind::idle;
  bool waiting_ = false;
  bool holding_ = false;
  bool listening_to_every_id_ = false;
  bool new_id_unanswered_ = false;  // a set-id got no answer from the new id: it ends in id_ignored or id_lost
};

}  // namespace robstride::core
