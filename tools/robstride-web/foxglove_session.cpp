// SPDX-License-Identifier: Apache-2.0
#include "foxglove_session.hpp"

#include <fmt/format.h>

#include <set>
#include <variant>

#include "api.hpp"
#include "robstride/version.hpp"
#include "server.hpp"

namespace robstride_web {

namespace {

constexpr auto kStateInterval = std::chrono::microseconds(1'000'000 / kMaxStateHz);
constexpr std::string_view kDaemonStatusId = "robstrided";

std::shared_ptr<const std::string> text(std::string message) {
  return std::make_shared<const std::string>(std::move(message));
}

}  // namespace

FoxgloveSession::FoxgloveSession(boost::asio::ip::tcp::socket socket, Server& server, const std::string& address,
                                 FoxgloveRelay& relay)
    : WsPeer(std::move(socket), server, address, false), relay_(relay), open_count_(server.foxglove_clients()) {
  open_count_->fetch_add(1);
}

FoxgloveSession::~FoxgloveSession() { open_count_->fetch_sub(1); }

void FoxgloveSession::on_open() {
  const std::string& prefix = server_.gateway().prefix();
  send(text(foxglove::server_info(fmt::format("robstride-web {}", robstride::kVersion), prefix, server_.session_id())));
  send(text(foxglove::advertise(prefix)));
  if (!relay_.daemon_alive()) {
    daemon_alive(false);
  }
  close_unless(
      kIdleLimit, [this] { return subscribed_; },
      fmt::format("closed a Foxglove client from {}: in {} s it subscribed to no channel", ticket_.address(),
                  kIdleLimit.count()),
      "subscribe to a channel within 60 s of connecting");
}

void FoxgloveSession::on_message(const std::string& message, bool text_frame) {
  if (!text_frame) {
    send(text(foxglove::status(foxglove::Level::error,
                               "binary messages (client publishing, service calls) are not offered by robstride-web: "
                               "nothing was sent")));
    return;
  }
  std::visit([this](const auto& m) { on(m); }, foxglove::parse_client_message(message));
}

void FoxgloveSession::on(const foxglove::Subscribe& subscribe) {
  // All or nothing: a message with one unusable subscription changes none.
  std::set<std::uint32_t> ids;
  std::set<foxglove::Topic> topics;
  for (const auto& s : subscribe.subscriptions) {
    std::string problem;
    if (subscriptions_.contains(s.id) || !ids.insert(s.id).second) {
      problem = fmt::format("subscription id {} is in use", s.id);
    } else if (subscribed_to_.contains(s.topic) || !topics.insert(s.topic).second) {
      problem =
          fmt::format("channel {} is subscribed already (one subscription a channel)", foxglove::channel_id(s.topic));
    }
    if (!problem.empty()) {
      send(text(foxglove::status(foxglove::Level::error, "subscribe: " + problem + ": nothing was subscribed")));
      return;
    }
  }
  for (const auto& s : subscribe.subscriptions) {
    subscriptions_[s.id] = s.topic;
    subscribed_to_[s.topic] = s.id;
    subscribed_ = true;
    for (const auto& sample : relay_.history(s.topic)) {
      if (s.topic == foxglove::Topic::state) {
        hold_state(sample);
      } else {
        send_sample(s.id, *sample);
      }
    }
  }
  send_states();
}

void FoxgloveSession::on(const foxglove::Unsubscribe& unsubscribe) {
  for (const std::uint32_t id : unsubscribe.subscription_ids) {
    const auto it = subscriptions_.find(id);
    if (it == subscriptions_.end()) {
      send(text(foxglove::status(foxglove::Level::warning, fmt::format("unsubscribe: no subscription {}", id))));
      continue;
    }
    if (it->second == foxglove::Topic::state) {
      held_states_.clear();
    }
    subscribed_to_.erase(it->second);
    subscriptions_.erase(it);
  }
}

void FoxgloveSession::on(const foxglove::Refused& refused) {
  send(text(foxglove::status(foxglove::Level::error, refused.reason)));
}

void FoxgloveSession::deliver(const FoxgloveRelay::Sample& sample) {
  const auto it = subscribed_to_.find(sample->topic);
  if (closed() || it == subscribed_to_.end()) {
    return;
  }
  if (sample->topic == foxglove::Topic::state) {
    hold_state(sample);
    send_states();
  } else {
    send_sample(it->second, *sample);
  }
}

void FoxgloveSession::daemon_alive(bool alive) {
  if (closed() || alive != warned_) {
    return;
  }
  if (!alive) {
    send(text(foxglove::status(foxglove::Level::warning,
                               "robstrided is not publishing state (not started, stopped, hung or gone): the panels "
                               "show its last samples; check systemctl status robstrided",
                               kDaemonStatusId)));
  } else {
    send(text(foxglove::remove_status(kDaemonStatusId)));
    send(text(foxglove::status(foxglove::Level::info, "robstrided is publishing state again")));
  }
  warned_ = !alive;
}

void FoxgloveSession::send_sample(std::uint32_t subscription, const DaemonSample& sample) {
  send(text(foxglove::message_data(subscription, sample.written_ns, sample.cdr)), true);
}

void FoxgloveSession::hold_state(const FoxgloveRelay::Sample& sample) {
  if (held_states_.contains(sample->bus) || held_states_.size() < FoxgloveRelay::kMaxBuses) {
    held_states_[sample->bus] = sample;
  }
}

void FoxgloveSession::send_states() {
  const auto subscription = subscribed_to_.find(foxglove::Topic::state);
  if (closed() || subscription == subscribed_to_.end()) {
    return;
  }
  if (state_sent_.size() > FoxgloveRelay::kMaxBuses) {
    state_sent_.clear();  // buses the daemon no longer has
  }
  const auto now = std::chrono::steady_clock::now();
  for (auto it = held_states_.begin(); it != held_states_.end() && queue_empty();) {
    auto& sent = state_sent_[it->first];
    if (now - sent < kStateInterval) {
      ++it;
      continue;
    }
    sent = now;
    send_sample(subscription->second, *it->second);
    it = held_states_.erase(it);
  }
}

}  // namespace robstride_web
