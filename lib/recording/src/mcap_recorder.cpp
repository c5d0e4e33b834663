// SPDX-License-Identifier: Apache-2.0
#include "robstride/recording/mcap_recorder.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>

#include "robstride/recording/ros2_schemas.hpp"
#include "robstride/version.hpp"

namespace robstride::recording {

namespace {

constexpr std::array<std::pair<Recorded, std::string_view>, 4> kTopics{{
    {Recorded::state, "state"},
    {Recorded::events, "events"},
    {Recorded::diagnostics, "diagnostics"},
    {Recorded::parameters, "parameters"},
}};

// What ros2 bag records of a topic's QoS (ros2 bag play offers it again): the daemon's state and
// diagnostics are best effort and volatile, its events (the newest 64) and parameters (the newest
// sample) reliable and transient local.
std::string offered_qos(Recorded topic) {
  const bool kept = topic == Recorded::events || topic == Recorded::parameters;
  const int depth = topic == Recorded::events ? 64 : 1;
  return fmt::format(
      "- history: 1\n  depth: {}\n  reliability: {}\n  durability: {}\n  deadline:\n    sec: 0\n    nsec: 0\n"
      "  lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n"
      "  avoid_ros_namespace_conventions: false\n",
      depth, kept ? 1 : 2, kept ? 1 : 2);
}

// Room kept for the summary and footer under a size limit: a few records per topic, one chunk
// index per chunk.
std::uint64_t summary_room(std::size_t chunks) { return 8192 + 160 * (static_cast<std::uint64_t>(chunks) + 1); }

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::string_view topic_name(Recorded topic) noexcept {
  for (const auto& [t, name] : kTopics) {
    if (t == topic) {
      return name;
    }
  }
  return "?";
}

std::vector<Recorded> all_topics() {
  std::vector<Recorded> topics;
  topics.reserve(kTopics.size());
  for (const auto& entry : kTopics) {
    topics.push_back(entry.first);
  }
  return topics;
}

std::optional<Recorded> topic_named(std::string_view name) noexcept {
  for (const auto& [t, n] : kTopics) {
    if (n == name) {
      return t;
    }
  }
  return std::nullopt;
}

std::string topic_choices() {
  std::string out;
  for (const auto& [t, name] : kTopics) {
    out += out.empty() ? "" : ", ";
    out += name;
  }
  return out;
}

std::string ros2_topic(std::string_view prefix, Recorded topic) {
  constexpr std::string_view dds_prefix = "rt/";  // ROS 2's prefix for topics in DDS
  if (prefix.starts_with(dds_prefix)) {
    prefix.remove_prefix(dds_prefix.size());
  }
  return fmt::format("/{}{}", prefix, topic_name(topic));
}

McapRecorder::McapRecorder(std::ostream& out, std::string_view prefix, const std::vector<Recorded>& topics,
                           std::uint64_t max_bytes)
    : writer_(out, {"ros2", fmt::format("robstrided {}", kVersion), std::size_t{1} << 20}), max_bytes_(max_bytes) {
  for (const Recorded topic : topics) {
    if (channels_.contains(topic)) {
      continue;
    }
    const Ros2Schema schema = ros2_schema(topic);
    const auto schema_id = writer_.add_schema(schema.name, "ros2msg", schema.definition);
    channels_[topic] = writer_.add_channel(schema_id, ros2_topic(prefix, topic), "cdr",
                                           {{"offered_qos_profiles", offered_qos(topic)}});
    counts_[topic] = 0;
  }
}

bool McapRecorder::record(client::DaemonClient& client) {
  if (full_) {
    return false;
  }
  const std::int64_t arrived = now_ns();
  if (chunk_started_ns_ == 0) {
    chunk_started_ns_ = arrived;
  }
  for (const auto& entry : channels_) {
    const Recorded topic = entry.first;
    const std::uint16_t channel = entry.second;
    client.take_serialized(topic, [&](std::span<const std::byte> cdr, std::int64_t written_ns) {
      // A message record is its data and 31 bytes; its index entry 16 more.
      const std::uint64_t needed = bytes() + cdr.size() + 47 + summary_room(writer_.chunks() + 1);
      if (full_ || (max_bytes_ > 0 && needed > max_bytes_)) {
        full_ = true;
        return;
      }
      writer_.write(channel, static_cast<std::uint64_t>(arrived), static_cast<std::uint64_t>(written_ns), cdr);
      ++counts_[topic];
    });
  }
  if (arrived - chunk_started_ns_ >= kChunkSeconds * 1'000'000'000) {
    writer_.end_chunk();
    chunk_started_ns_ = arrived;
  }
  return !full_;
}

void McapRecorder::close() { writer_.close(); }

}  // namespace robstride::recording
