// SPDX-License-Identifier: Apache-2.0
#include "foxglove_relay.hpp"

#include <algorithm>

#include "foxglove_session.hpp"

namespace robstride_web {

namespace {

void keep_newest(std::map<std::string, FoxgloveRelay::Sample>& by_bus, const FoxgloveRelay::Sample& sample) {
  if (by_bus.contains(sample->bus) || by_bus.size() < FoxgloveRelay::kMaxBuses) {
    by_bus[sample->bus] = sample;
  }
}

}  // namespace

void FoxgloveRelay::add(const std::shared_ptr<FoxgloveSession>& session) {
  std::erase_if(sessions_, [](const auto& s) { return s.expired(); });
  sessions_.push_back(session);
}

void FoxgloveRelay::deliver(const Sample& sample) {
  switch (sample->topic) {
    case foxglove::Topic::state:
      keep_newest(states_, sample);
      break;
    case foxglove::Topic::diagnostics:
      keep_newest(diagnostics_, sample);
      break;
    case foxglove::Topic::events:
      events_.push_back(sample);
      if (events_.size() > kRecentEvents) {
        events_.pop_front();
      }
      break;
    case foxglove::Topic::parameters:
      parameters_ = sample;
      break;
  }
  std::erase_if(sessions_, [](const auto& s) { return s.expired(); });
  for (const auto& weak : sessions_) {
    if (auto session = weak.lock()) {
      session->deliver(sample);
    }
  }
}

void FoxgloveRelay::daemon_alive(bool alive) {
  daemon_alive_ = alive;
  for (const auto& weak : sessions_) {
    if (auto session = weak.lock()) {
      session->daemon_alive(alive);
    }
  }
}

std::vector<FoxgloveRelay::Sample> FoxgloveRelay::history(foxglove::Topic topic) const {
  std::vector<Sample> kept;
  const auto values = [&kept](const std::map<std::string, Sample>& by_bus) {
    for (const auto& entry : by_bus) {
      kept.push_back(entry.second);
    }
  };
  switch (topic) {
    case foxglove::Topic::state:
      values(states_);
      break;
    case foxglove::Topic::diagnostics:
      values(diagnostics_);
      break;
    case foxglove::Topic::events:
      kept.assign(events_.begin(), events_.end());
      break;
    case foxglove::Topic::parameters:
      if (parameters_) {
        kept.push_back(parameters_);
      }
      break;
  }
  return kept;
}

}  // namespace robstride_web
