// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "daemon_sample.hpp"
#include "foxglove.hpp"

namespace robstride_web {

class FoxgloveSession;

// The daemon's samples for the Foxglove sessions, on the io_context thread: each goes to every
// session (which keeps to its subscriptions and rates), and what a session subscribing later
// needs first is kept: each bus's newest state and diagnostics, the newest events, the newest
// parameters. Bounded whatever the daemon sends.
class FoxgloveRelay {
 public:
  static constexpr std::size_t kMaxBuses = 64;
  static constexpr std::size_t kRecentEvents = 64;

  using Sample = std::shared_ptr<const DaemonSample>;

  void add(const std::shared_ptr<FoxgloveSession>& session);
  void deliver(const Sample& sample);
  // What a new subscriber of `topic` gets first, oldest first.
  [[nodiscard]] std::vector<Sample> history(foxglove::Topic topic) const;
  // Whether the daemon publishes state (its writer's liveliness), told to every session.
  void daemon_alive(bool alive);
  [[nodiscard]] bool daemon_alive() const noexcept { return daemon_alive_; }

 private:
  std::vector<std::weak_ptr<FoxgloveSession>> sessions_;
  std::map<std::string, Sample> states_;
  std::map<std::string, Sample> diagnostics_;
  std::deque<Sample> events_;
  Sample parameters_;
  bool daemon_alive_ = false;
};

}  // namespace robstride_web
