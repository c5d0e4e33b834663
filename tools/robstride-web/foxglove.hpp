// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "robstride/client/daemon_client.hpp"

// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1) as robstride-web speaks it
// (docs/web.md, "Foxglove"): one channel per daemon topic, each sample relayed as the daemon wrote
// it (ROS 2 CDR) with the ros2msg schema of the shipped .msg files, the same as in a recording.
// Read-only: no capability is offered, so nothing a Foxglove client sends can reach a motor.
namespace robstride_web::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

using Topic = robstride::client::DaemonClient::Recorded;

// The channels, in the order of their ids (1, 2, …).
inline constexpr std::array<Topic, 4> kTopics{Topic::state, Topic::events, Topic::diagnostics, Topic::parameters};
std::uint32_t channel_id(Topic topic) noexcept;
std::optional<Topic> channel_topic(std::uint64_t channel_id) noexcept;

struct Subscription {
  std::uint32_t id = 0;
  Topic topic = Topic::state;
};
struct Subscribe {
  std::vector<Subscription> subscriptions;
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
// Anything else: what to tell the client in a status message, and nothing done.
struct Refused {
  std::string reason;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, Refused>;

// One text message of a client. Never throws: what cannot be used is Refused with the reason.
ClientMessage parse_client_message(std::string_view text);

enum class Level : std::uint8_t { info = 0, warning = 1, error = 2 };

// Server messages: text (JSON) ones, and the binary Message Data of one sample.
std::string server_info(std::string_view name, std::string_view prefix, std::string_view session_id);
std::string advertise(std::string_view prefix);
// With an `id`, a later remove_status(id) takes it away again.
std::string status(Level level, std::string_view message, std::string_view id = {});
std::string remove_status(std::string_view id);
std::string message_data(std::uint32_t subscription_id, std::int64_t timestamp_ns, std::span<const std::byte> cdr);

// The first member of a CDR sample when it is a string (the bus of a BusState, BusDiagnostics or
// Event), or nothing when the bytes do not hold one.
std::optional<std::string> leading_string(std::span<const std::byte> cdr);

}  // namespace robstride_web::foxglove
