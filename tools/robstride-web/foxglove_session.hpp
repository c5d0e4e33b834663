// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "foxglove.hpp"
#include "foxglove_relay.hpp"
#include "ws_peer.hpp"

namespace robstride_web {

// One client of the Foxglove WebSocket protocol (foxglove.websocket.v1): the channels advertised
// at once, then each sample of a subscribed channel as a binary Message Data. Events, diagnostics
// and parameters are sent as they come (a client that does not take them is closed, as on the
// JSON API); state is sent at most kMaxStateHz per bus and only while nothing else waits to go
// out, the newest of each bus replacing an older one not yet sent, so a slow client gets fewer
// states, never a growing queue. Nothing it sends can write: it has no capability to.
class FoxgloveSession final : public WsPeer {
 public:
  // Without a subscription by then, the session is closed: idle sessions cannot hold places.
  static constexpr auto kIdleLimit = std::chrono::seconds(60);

  FoxgloveSession(boost::asio::ip::tcp::socket socket, Server& server, const std::string& address,
                  FoxgloveRelay& relay);
  FoxgloveSession(const FoxgloveSession&) = delete;
  FoxgloveSession& operator=(const FoxgloveSession&) = delete;
  FoxgloveSession(FoxgloveSession&&) = delete;
  FoxgloveSession& operator=(FoxgloveSession&&) = delete;
  ~FoxgloveSession() override;

  void deliver(const FoxgloveRelay::Sample& sample);
  // A warning status (id "robstrided") while the daemon does not publish, removed when it does again.
  void daemon_alive(bool alive);

 private:
  void on_open() override;
  void on_message(const std::string& message, bool text) override;
  void on_drained() override { send_states(); }

  void on(const foxglove::Subscribe& subscribe);
  void on(const foxglove::Unsubscribe& unsubscribe);
  void on(const foxglove::Refused& refused);
  void send_sample(std::uint32_t subscription, const DaemonSample& sample);
  void hold_state(const FoxgloveRelay::Sample& sample);
  // Each bus's held state whose turn has come, while the queue is empty.
  void send_states();

  FoxgloveRelay& relay_;
  std::shared_ptr<std::atomic<std::size_t>> open_count_;    // the server's, which it may outlive
  std::map<std::uint32_t, foxglove::Topic> subscriptions_;  // by subscription id
  std::map<foxglove::Topic, std::uint32_t> subscribed_to_;  // a channel's subscription id
  std::map<std::string, FoxgloveRelay::Sample> held_states_;
  std::map<std::string, std::chrono::steady_clock::time_point> state_sent_;
  bool subscribed_ = false;  // to anything, at least once
  bool warned_ = false;      // the daemon's warning is shown
};

}  // namespace robstride_web
