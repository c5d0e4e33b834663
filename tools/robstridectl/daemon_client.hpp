// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "requester.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/security/identity.hpp"

namespace robstridectl {

struct MotorView {
  std::string bus;
  std::string name;
  int id = 0;
  int mode = 0;
  int lifecycle = 0;
  int run_mode = -1;
  bool configured = false;
  unsigned fault_bits = 0;
  std::uint32_t fault_word = 0;
  std::uint32_t warning_word = 0;
  double position = 0, velocity = 0, torque = 0, temperature = 0;
  std::int64_t feedback_age_ns = -1;
  std::uint64_t applied_sequence = 0;
  std::string model;  // rs-00 …
  std::uint64_t clamped_setpoints = 0;
};

struct BusView {
  std::string bus;
  std::uint64_t sequence = 0;
  std::int64_t wall_ns = 0;
  std::vector<MotorView> motors;
};

struct DiagnosticsView {
  std::string bus, interface, bus_state;
  double bus_load = 0;
  std::int64_t error_p99_ns = 0, error_max_ns = 0;
  std::uint64_t overruns = 0, error_frames = 0, frames_dropped = 0, send_failed = 0;
};

struct EventView {
  std::string bus, motor, kind, message;
  std::int64_t wall_ns = 0;
};

std::string_view mode_name(int mode);
std::string_view lifecycle_name(int lifecycle);

// robstridectl's side of the daemon's topics.
class DaemonClient final : public Requester {
 public:
  // With `identity`, the client joins a secured domain as that identity and writes its requests in
  // its role's partition (dds/access_policy.hpp); without, it joins in the clear.
  // `program` starts the client id the daemon logs in its audit trail.
  DaemonClient(int domain, const std::string& prefix, double timeout_s,
               const robstride::security::Identity* identity = nullptr, std::string_view program = "robstridectl");

  // One state sample of every bus the daemon runs; empty when none came in time.
  std::vector<BusView> buses();
  // Every state sample that has arrived since the last call, without waiting.
  std::size_t take_state(const std::function<void(const BusView&)>& visit);
  std::optional<DiagnosticsView> diagnostics(const std::string& bus);
  // The name of the daemon's bus on CAN `interface`, waiting up to the timeout for its diagnostics.
  std::optional<std::string> bus_on_interface(const std::string& interface);
  // Sends `request` and waits for its final reply; `progress` sees the others.
  std::optional<ReplyView> ask(robstride::dds::msg::Request request,
                               const std::function<void(const ReplyView&)>& progress) override;
  using Requester::ask;
  // The asynchronous pair, for a client with several requests open at once: post() sends
  // `request` (in the order of the calls) and returns its id; take_replies() hands over every
  // reply since the last call, progress ones too, with the id they answer.
  std::optional<std::uint64_t> post(robstride::dds::msg::Request request);
  std::size_t take_replies(const std::function<void(std::uint64_t request_id, const ReplyView&)>& visit);
  // When another process also writes replies as the daemon: the refusal to report instead of trusting them.
  [[nodiscard]] std::optional<ReplyView> contest_refusal() const;
  // False when DDS refused it, or this client's identity may not publish commands.
  bool send(robstride::dds::msg::MotorSetpoint setpoint);
  [[nodiscard]] bool can_command() const noexcept { return commands_.has_value(); }
  // Why not, when !can_command().
  [[nodiscard]] std::string command_refusal() const { return "this client" + identity_ + " may not publish commands"; }
  // A state writer's liveliness is seen (automatic, dds::qos::kStateLease): false once a daemon
  // that was there stopped (SIGSTOP, hung) or went away.
  [[nodiscard]] bool daemon_alive() const noexcept { return state_.alive_writers() > 0; }
  // The daemon's refusal of one of this client's setpoints since the last call, if any.
  std::optional<std::string> take_own_refusal();
  // The daemon's events since the last call (the newest 64 it kept, at first), without waiting;
  // another writer's are dropped and named on stderr.
  std::size_t take_events(const std::function<void(const EventView&)>& visit);
  // The daemon's diagnostics samples since the last call, without waiting.
  std::size_t take_diagnostics(const std::function<void(const robstride::dds::msg::BusDiagnostics&)>& visit);
  // The daemon's known parameter values (one sample with every motor's), when it published anew.
  std::size_t take_parameters(const std::function<void(const robstride::dds::msg::Parameters&)>& visit);

  [[nodiscard]] std::string unreachable_message() const override;
  // From the daemon's state samples (waits for them like buses()).
  std::optional<MotorIdentity> identify(const std::string& motor) override;
  [[nodiscard]] const std::string& prefix() const { return prefix_; }

 private:
  bool wait_matched();
  // Says on stderr, once each, who else writes on the daemon's topics.
  void warn_strangers();

  int domain_;
  std::string prefix_;
  std::string identity_;  // "as identity NAME (ROLE)", or empty
  double timeout_s_;
  std::string client_id_;
  std::uint64_t request_id_ = 0;
  std::uint64_t sequence_ = 0;
  robstride::dds::TopicNames names_;
  robstride::dds::Participant participant_;
  robstride::dds::Topic state_topic_, request_topic_, reply_topic_, diagnostics_topic_, events_topic_,
      parameters_topic_;
  robstride::dds::Reader<robstride::dds::msg::BusState> state_;
  struct CommandSide {
    robstride::dds::Topic topic;
    robstride::dds::Writer<robstride::dds::msg::Command> writer;
  };
  // None for an identity whose role may not publish commands (access control refuses even the topic).
  std::optional<CommandSide> commands_;
  robstride::dds::Writer<robstride::dds::msg::Request> requests_;
  robstride::dds::Reader<robstride::dds::msg::Reply> replies_;
  robstride::dds::Reader<robstride::dds::msg::BusDiagnostics> diagnostics_;
  robstride::dds::Reader<robstride::dds::msg::Event> events_;
  robstride::dds::Reader<robstride::dds::msg::Parameters> parameters_;
  std::map<std::string, DiagnosticsView> latest_diagnostics_;
  std::vector<BusView> identified_buses_;  // identify()'s one look at the daemon's motors
  // Replies and state count only from the daemon's own writers.
  robstride::dds::DaemonWriters reply_writers_;
  robstride::dds::DaemonWriters state_writers_;
  robstride::dds::DaemonWriters event_writers_;
  robstride::dds::DaemonWriters diagnostics_writers_;
  robstride::dds::DaemonWriters parameter_writers_;
};

}  // namespace robstridectl
