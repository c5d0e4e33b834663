// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/client/requester.hpp"
#include "robstride/client/views.hpp"
#include "robstride/client/warning_log.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/security/identity.hpp"

namespace robstride::client {

// A program's side of the daemon's topics: its state, events, diagnostics and parameters as
// views, admin requests and their replies, and setpoints. Samples and replies count only from the
// daemon's own writers (docs/dds-interface.md, "Who is who"); who else writes on those topics is
// said in take_warnings(). Not thread-safe: one thread uses one client.
class DaemonClient final : public Requester {
 public:
  // With `identity`, the client joins a secured domain as that identity and writes its requests in
  // its role's partition (dds/access_policy.hpp); without, it joins in the clear.
  // `program` starts the client id the daemon logs in its audit trail. `timeout_s` bounds every
  // wait for the daemon (buses(), ask(), post()).
  DaemonClient(int domain, const std::string& prefix, double timeout_s, const security::Identity* identity = nullptr,
               std::string_view program = "robstride-client");

  // One state sample of every bus the daemon runs; empty when none came in time.
  std::vector<BusView> buses();
  // Every state sample that has arrived since the last call, without waiting.
  std::size_t take_state(const std::function<void(const BusView&)>& visit);
  std::optional<DiagnosticsView> diagnostics(const std::string& bus);
  // The name of the daemon's bus on CAN `interface`, waiting up to the timeout for its diagnostics.
  std::optional<std::string> bus_on_interface(const std::string& interface);
  // Sends `request` and waits for its final reply; `progress` sees the others.
  std::optional<ReplyView> ask(dds::msg::Request request,
                               const std::function<void(const ReplyView&)>& progress) override;
  using Requester::ask;
  // The asynchronous pair, for a client with several requests open at once: post() sends
  // `request` (in the order of the calls) and returns its id; take_replies() hands over every
  // reply since the last call, progress ones too, with the id they answer.
  std::optional<std::uint64_t> post(dds::msg::Request request);
  std::size_t take_replies(const std::function<void(std::uint64_t request_id, const ReplyView&)>& visit);
  // When another process also writes replies as the daemon: the refusal to report instead of trusting them.
  [[nodiscard]] std::optional<ReplyView> contest_refusal() const;
  // False when DDS refused it, or this client's identity may not publish commands.
  bool send(dds::msg::MotorSetpoint setpoint);
  [[nodiscard]] bool can_command() const noexcept { return commands_.has_value(); }
  // Why not, when !can_command().
  [[nodiscard]] std::string command_refusal() const { return "this client" + identity_ + " may not publish commands"; }
  // A state writer's liveliness is seen (automatic, dds::qos::kStateLease): false once a daemon
  // that was there stopped (SIGSTOP, hung) or went away.
  [[nodiscard]] bool daemon_alive() const noexcept { return state_.alive_writers() > 0 && state_writers_.one_daemon(); }
  // The daemon's refusal of one of this client's setpoints since the last call, if any.
  std::optional<std::string> take_own_refusal();
  // The daemon's events since the last call (the newest 64 it kept, at first), without waiting;
  // another writer's are dropped.
  std::size_t take_events(const std::function<void(const EventView&)>& visit);
  // The daemon's diagnostics samples since the last call, without waiting.
  std::size_t take_diagnostics(const std::function<void(const dds::msg::BusDiagnostics&)>& visit);
  // The topics a recording keeps, and their samples from the daemon since the last call as they
  // came over the wire (CDR, encapsulation header first), with the time the daemon wrote each (ns
  // since the Unix epoch). A client that takes them so takes them from take_state() and the like.
  enum class Recorded : std::uint8_t { state, events, diagnostics, parameters };
  std::size_t take_serialized(
      Recorded topic, const std::function<void(std::span<const std::byte> cdr, std::int64_t written_ns)>& visit);
  // The daemon's known parameter values (one sample with every motor's), when it published anew.
  std::size_t take_parameters(const std::function<void(const dds::msg::Parameters&)>& visit);

  [[nodiscard]] std::string unreachable_message() const override;
  // From the daemon's state samples (waits for them like buses()).
  std::optional<MotorIdentity> identify(const std::string& motor) override;
  [[nodiscard]] const std::string& prefix() const { return prefix_; }
  // What this client saw that its user should hear: each process that writes on the daemon's
  // topics without being the daemon, or that claims to be it beside another, once. Since the last
  // call; at most kMaxWarnings are kept, and a last one says how many more were dropped.
  std::vector<std::string> take_warnings();
  static constexpr std::size_t kMaxWarnings = 32;

 private:
  bool wait_matched();
  // Every topic's view of who the daemon is, brought up to date (a restarted daemon, a claimant gone).
  void refresh_writers();
  // Keeps, once each, who else writes on the daemon's topics (for take_warnings()).
  void collect_warnings();

  int domain_;
  std::string prefix_;
  std::string identity_;  // "as identity NAME (ROLE)", or empty
  double timeout_s_;
  std::string client_id_;
  std::uint64_t request_id_ = 0;
  std::uint64_t sequence_ = 0;
  dds::TopicNames names_;
  dds::Participant participant_;
  dds::Topic state_topic_, request_topic_, reply_topic_, diagnostics_topic_, events_topic_, parameters_topic_;
  dds::Reader<dds::msg::BusState> state_;
  struct CommandSide {
    dds::Topic topic;
    dds::Writer<dds::msg::Command> writer;
  };
  // None for an identity whose role may not publish commands (access control refuses even the topic).
  std::optional<CommandSide> commands_;
  dds::Writer<dds::msg::Request> requests_;
  dds::Reader<dds::msg::Reply> replies_;
  dds::Reader<dds::msg::BusDiagnostics> diagnostics_;
  dds::Reader<dds::msg::Event> events_;
  dds::Reader<dds::msg::Parameters> parameters_;
  std::map<std::string, DiagnosticsView> latest_diagnostics_;
  std::vector<BusView> identified_buses_;  // identify()'s one look at the daemon's motors
  WarningLog warnings_{kMaxWarnings};
  // Replies and state count only from the daemon's own writers.
  dds::DaemonWriters reply_writers_;
  dds::DaemonWriters state_writers_;
  dds::DaemonWriters event_writers_;
  dds::DaemonWriters diagnostics_writers_;
  dds::DaemonWriters parameter_writers_;
};

}  // namespace robstride::client
