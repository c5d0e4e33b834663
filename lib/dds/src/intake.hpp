// SPDX-License-Identifier: Apache-2.0
// The bridge's intake thread: it owns the command and request readers and the buses' inboxes.
// It checks every setpoint and request, posts setpoints to the mailboxes, queues requests fairly
// per writer, and hands everything a client or the log must hear to the publisher (hand_off.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "hand_off.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/dds/access_policy.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/dds/entity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/own_requests.hpp"
#include "robstride/dds/request_scheduler.hpp"
#include "robstride/dds/writer_sequences.hpp"
#include "robstride/rt/rate_limiter.hpp"

namespace robstride::dds {

// The intake thread's name (top -H, the log of its death).
inline constexpr std::string_view kIntakeThread = "dds-intake";

class Intake {
 public:
  Intake(const BridgeSettings& settings, Participant& participant, const Topic& command_topic,
         const Topic& request_topic, std::vector<core::BusInbox> inboxes, NoteChannel& notes, FinishedTags& finished);

  // The thread's body: until stop().
  void run();
  // Any thread.
  void stop() noexcept {
    stopping_.store(true, std::memory_order_release);
    wake_.trigger();  // should it fail, run() still sees stopping_ after its wait's 100 ms
  }
  // Any thread: the daemon's own request (a reload's set_limits), submitted by the intake thread.
  void submit_own(std::size_t bus, const core::AdminRequest& request);
  // Triggered by the publisher when a request finished (its room is free again).
  GuardCondition& wake() noexcept { return wake_; }

  [[nodiscard]] std::uint64_t commands() const noexcept { return commands_.load(); }
  [[nodiscard]] std::uint64_t setpoints() const noexcept { return setpoints_.load(); }
  [[nodiscard]] std::uint64_t refused_setpoints() const noexcept { return refused_setpoints_.load(); }
  [[nodiscard]] std::uint64_t requests() const noexcept { return requests_.load(); }
  [[nodiscard]] std::uint64_t refused_requests() const noexcept { return refused_requests_.load(); }

 private:
  struct MotorRef {
    std::size_t bus = 0;
    std::size_t motor = 0;
  };
  struct Pending {
    core::AdminRequest request;
    std::string client_id;
    std::uint64_t request_id = 0;
    dds_instance_handle_t writer = 0;
    std::int64_t asked_ns = 0;
    std::size_t bus = 0;
    bool scheduled = false;  // went through the scheduler (not a stop), so its end makes room
  };

  void handle_command(const msg::Command& command, dds_instance_handle_t writer);
  void handle_request(const msg::Request& request, dds_instance_handle_t writer);
  // Fills `request` from the sample for its op; the refusal's text, or empty.
  std::string build_request(const msg::Request& r, core::AdminOp op, core::AdminRequest& request,
                            std::size_t& bus) const;
  void queue_request(const msg::Request& r, core::AdminRequest request, std::size_t bus, dds_instance_handle_t writer);
  void audit(const msg::Request& request, const std::optional<PublicationInfo>& info,
             const std::optional<RequestSender>& sender);
  // With DDS Security on: the request's sender as its writer's partition names it, or why it is refused.
  std::optional<RequestSender> sender_of(const std::optional<PublicationInfo>& info, std::string& refusal) const;
  // The reason a request from `writer` cannot be queued now, or empty.
  std::string pending_limit(dds_instance_handle_t writer, std::int64_t now_ns);
  void dispatch();
  void take_finished();
  void submit_own_requests();
  void prune_writers();
  // `tag`: the request's, when the publisher was told to await its result (it forgets it now).
  void reply(const std::string& client_id, std::uint64_t request_id, std::uint8_t status, std::string message,
             std::uint64_t tag = 0);
  void event(std::string bus, std::string motor, EventKind kind, std::string message, IntakeNote::Log log);
  // An event and a log line at most 20 a second (burst 50) across its kinds.
  void limited_event(EventKind kind, const std::string& bus, const std::string& motor, const std::string& what);
  [[nodiscard]] std::optional<MotorRef> find_motor(const std::string& name) const;
  [[nodiscard]] std::string known_motors() const;
  [[nodiscard]] const core::BusSettings& bus_settings(std::size_t bus) const noexcept {
    return inboxes_[bus].settings();
  }

  bool secured_;
  Reader<msg::Command> command_reader_;
  Reader<msg::Request> request_reader_;
  GuardCondition wake_;
  ReadCondition commands_ready_;
  ReadCondition requests_ready_;
  WaitSet waitset_;
  std::vector<core::BusInbox> inboxes_;
  NoteChannel& notes_;
  FinishedTags& finished_;

  WriterSequences command_sequences_;
  std::int64_t next_writer_prune_ns_ = 0;
  rt::RateLimiter refusal_limiter_{20.0, 50.0};
  std::unordered_map<std::uint64_t, Pending> pending_;  // by tag
  RequestScheduler scheduler_;
  std::uint64_t next_tag_ = 1;

  OwnRequests own_requests_;

  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> commands_{0}, setpoints_{0}, refused_setpoints_{0}, requests_{0}, refused_requests_{0};
};

}  // namespace robstride::dds
