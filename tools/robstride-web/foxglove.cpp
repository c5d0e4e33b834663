// SPDX-License-Identifier: Apache-2.0
#include "foxglove.hpp"

#include <fmt/format.h>

#include <limits>
#include <nlohmann/json.hpp>

#include "robstride/recording/mcap_recorder.hpp"
#include "robstride/recording/ros2_schemas.hpp"

namespace robstride_web::foxglove {

using nlohmann::json;

namespace {

// A client subscribes each channel once; more entries than this in one message are not a client
// of this server.
constexpr std::size_t kMaxListEntries = 16;
// No bus, motor or topic name of the daemon is longer (the IDL bounds them at 63).
constexpr std::uint32_t kMaxLeadingString = 256;

std::optional<std::uint32_t> as_u32(const json& value) {
  if (!value.is_number_unsigned() || value.get<std::uint64_t>() > std::numeric_limits<std::uint32_t>::max()) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(value.get<std::uint64_t>());
}

ClientMessage parse_subscribe(const json& message) {
  const auto list = message.find("subscriptions");
  if (list == message.end() || !list->is_array() || list->size() > kMaxListEntries) {
    return Refused{
        fmt::format("subscribe: 'subscriptions' must be a list of at most {} {{id, channelId}}: nothing "
                    "was subscribed",
                    kMaxListEntries)};
  }
  Subscribe subscribe;
  for (const json& entry : *list) {
    const auto id = entry.is_object() && entry.contains("id") ? as_u32(entry["id"]) : std::nullopt;
    const auto channel = entry.is_object() && entry.contains("channelId") ? as_u32(entry["channelId"]) : std::nullopt;
    const auto topic = channel ? channel_topic(*channel) : std::nullopt;
    if (!id || !topic) {
      return Refused{
          fmt::format("subscribe: {} is not {{id, channelId}} with an id below 2^32 and an advertised "
                      "channel (1 to {}): nothing was subscribed",
                      entry.dump(), kTopics.size())};
    }
    subscribe.subscriptions.push_back({*id, *topic});
  }
  return subscribe;
}

ClientMessage parse_unsubscribe(const json& message) {
  const auto list = message.find("subscriptionIds");
  if (list == message.end() || !list->is_array() || list->size() > kMaxListEntries) {
    return Refused{fmt::format(
        "unsubscribe: 'subscriptionIds' must be a list of at most {} ids: nothing was unsubscribed", kMaxListEntries)};
  }
  Unsubscribe unsubscribe;
  for (const json& entry : *list) {
    const auto id = as_u32(entry);
    if (!id) {
      return Refused{fmt::format("unsubscribe: {} is not a subscription id: nothing was unsubscribed", entry.dump())};
    }
    unsubscribe.subscription_ids.push_back(*id);
  }
  return unsubscribe;
}

}  // namespace

std::uint32_t channel_id(Topic topic) noexcept {
  for (std::size_t i = 0; i < kTopics.size(); ++i) {
    if (kTopics[i] == topic) {
      return static_cast<std::uint32_t>(i + 1);
    }
  }
  return 0;
}

std::optional<Topic> channel_topic(std::uint64_t channel_id) noexcept {
  if (channel_id < 1 || channel_id > kTopics.size()) {
    return std::nullopt;
  }
  return kTopics[channel_id - 1];
}

ClientMessage parse_client_message(std::string_view text) {
  const json message = json::parse(text, nullptr, false);
  if (!message.is_object() || !message.contains("op") || !message["op"].is_string()) {
    return Refused{"a message must be a JSON object with an 'op' (subscribe or unsubscribe)"};
  }
  const auto& op = message["op"].get_ref<const std::string&>();
  if (op == "subscribe") {
    return parse_subscribe(message);
  }
  if (op == "unsubscribe") {
    return parse_unsubscribe(message);
  }
  if (op == "advertise" || op == "unadvertise") {
    return Refused{fmt::format(
        "{}: client publishing is not offered here: setpoints and parameter writes go through robstride-web's own "
        "API (robstride.v1) with its token; nothing was sent",
        op)};
  }
  if (op == "getParameters" || op == "setParameters" || op == "subscribeParameterUpdates" ||
      op == "unsubscribeParameterUpdates") {
    return Refused{
        fmt::format("{}: the parameters capability is not offered: the daemon's known parameter values are the channel "
                    "…/parameters; nothing was read or written",
                    op)};
  }
  return Refused{
      fmt::format("'{}' is not offered by robstride-web: it takes subscribe and unsubscribe only", op.substr(0, 64))};
}

std::string server_info(std::string_view name, std::string_view prefix, std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"metadata", {{"dds_topic_prefix", prefix}}},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(std::string_view prefix) {
  json channels = json::array();
  for (const Topic topic : kTopics) {
    const auto schema = robstride::recording::ros2_schema(topic);
    channels.push_back({{"id", channel_id(topic)},
                        {"topic", robstride::recording::ros2_topic(prefix, topic)},
                        {"encoding", "cdr"},
                        {"schemaName", schema.name},
                        {"schema", schema.definition},
                        {"schemaEncoding", "ros2msg"}});
  }
  return json{{"op", "advertise"}, {"channels", channels}}.dump();
}

std::string status(Level level, std::string_view message, std::string_view id) {
  json out{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
  if (!id.empty()) {
    out["id"] = id;
  }
  return out.dump();
}

std::string remove_status(std::string_view id) { return json{{"op", "removeStatus"}, {"statusIds", {id}}}.dump(); }

std::string message_data(std::uint32_t subscription_id, std::int64_t timestamp_ns, std::span<const std::byte> cdr) {
  std::string out;
  out.reserve(13 + cdr.size());
  out.push_back('\x01');
  for (int i = 0; i < 4; ++i) {
    out.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFFU));
  }
  const auto stamp = static_cast<std::uint64_t>(timestamp_ns);
  for (int i = 0; i < 8; ++i) {
    out.push_back(static_cast<char>((stamp >> (8 * i)) & 0xFFU));
  }
  out.append(reinterpret_cast<const char*>(cdr.data()), cdr.size());
  return out;
}

std::optional<std::string> leading_string(std::span<const std::byte> cdr) {
  // Encapsulation (2 bytes, its low bit set for little-endian), options (2), then the length
  // (4, counting the closing NUL) and the characters.
  if (cdr.size() < 9) {
    return std::nullopt;
  }
  const bool little = (std::to_integer<unsigned>(cdr[1]) & 1U) != 0;
  std::uint32_t length = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto byte = std::to_integer<std::uint32_t>(cdr[4 + (little ? i : 3 - i)]);
    length |= byte << (8 * i);
  }
  if (length < 1 || length > kMaxLeadingString || 8 + std::size_t{length} > cdr.size() ||
      cdr[8 + length - 1] != std::byte{0}) {
    return std::nullopt;
  }
  return std::string(reinterpret_cast<const char*>(cdr.data() + 8), length - 1);
}

}  // namespace robstride_web::foxglove
