// SPDX-License-Identifier: Apache-2.0
#pragma once

// Short C++ names for the types idlc generates from idl/robstride_msgs.idl,
// their topic descriptors, the topic names and the QoS of each topic.

#include <robstride_msgs.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/dds/entity.hpp"

namespace robstride::dds {

namespace msg {
using MotorState = robstride_msgs_msg_dds__MotorState_;
using BusState = robstride_msgs_msg_dds__BusState_;
using MotorSetpoint = robstride_msgs_msg_dds__MotorSetpoint_;
using Command = robstride_msgs_msg_dds__Command_;
using Request = robstride_msgs_msg_dds__Request_;
using FoundMotor = robstride_msgs_msg_dds__FoundMotor_;
using Reply = robstride_msgs_msg_dds__Reply_;
using ParameterValue = robstride_msgs_msg_dds__ParameterValue_;
using MotorParameters = robstride_msgs_msg_dds__MotorParameters_;
using Parameters = robstride_msgs_msg_dds__Parameters_;
using MotorDiagnostics = robstride_msgs_msg_dds__MotorDiagnostics_;
using BusDiagnostics = robstride_msgs_msg_dds__BusDiagnostics_;
using Event = robstride_msgs_msg_dds__Event_;
}  // namespace msg

// Topic names under a prefix such as "rt/robstride/".
struct TopicNames {
  explicit TopicNames(const std::string& prefix)
      : state(prefix + "state"),
        command(prefix + "command"),
        request(prefix + "request"),
        reply(prefix + "reply"),
        parameters(prefix + "parameters"),
        diagnostics(prefix + "diagnostics"),
        events(prefix + "events") {}
  std::string state, command, request, reply, parameters, diagnostics, events;
};

// The QoS of each topic (docs/dds-interface.md says why). Writers and readers
// of a topic use the same profile unless noted.
namespace qos {
// A writer's liveliness lease on the state topic: a daemon that stopped (SIGSTOP, a hung
// process) is seen as not alive by every state reader within this.
inline constexpr dds_duration_t kStateLease = DDS_SECS(1);
// Reliable keep-last 1: matches default (reliable) and sensor-data (best-effort) ROS 2 subscribers.
// Automatic liveliness with kStateLease on both sides (a reader may ask for a longer lease, not a shorter).
inline void state(Qos& q) { q.reliable().keep_last(1).automatic_liveliness(kStateLease); }
// The state deadline the daemon offers: ten state periods, at least 100 ms. A reader that asks
// for a deadline must ask for this or longer (the bridge logs the value at start).
inline dds_duration_t state_deadline(double state_rate_hz) {
  return std::max<dds_duration_t>(DDS_MSECS(100), static_cast<dds_duration_t>(10e9 / state_rate_hz));
}
// The daemon reads best-effort so that reliable and best-effort client writers both match,
// and keeps 32 so that samples from several clients between two takes are all seen.
inline void command_reader(Qos& q) { q.best_effort().keep_last(32); }
inline void command_writer(Qos& q) { q.reliable().keep_last(1); }
// Requests are volatile: a daemon that starts must never act on an old client's zero or set-id.
inline void request(Qos& q) { q.reliable().keep_last(32); }
// Replies are transient-local: discovery is not symmetric, so the daemon can answer before it has
// matched the asking client's reader; the reader still gets the reply once it matches.
inline void reply(Qos& q) { q.reliable().transient_local().keep_last(64); }
inline void parameters(Qos& q) { q.reliable().transient_local().keep_last(1); }
// Transient-local with room for 16 buses: a tool that starts sees every bus's latest at once.
inline void diagnostics(Qos& q) { q.reliable().transient_local().keep_last(16); }
inline void events(Qos& q) { q.reliable().transient_local().keep_last(64); }
}  // namespace qos

// Points a generated sequence at `items` (which must outlive the write).
template <typename Sequence, typename T>
void point_at(Sequence& sequence, std::vector<T>& items) noexcept {
  sequence._maximum = static_cast<std::uint32_t>(items.size());
  sequence._length = static_cast<std::uint32_t>(items.size());
  sequence._buffer = items.data();
  sequence._release = false;
}

// Copies `text` into a bounded string field of the IDL; text past the bound is cut and the cut
// marked with "...", so that a long message is shortened, never lost with its sample.
template <std::size_t N>
void set_text(char (&field)[N], std::string_view text) noexcept {
  static_assert(N > 4, "a bounded string field holds at least 4 characters");
  if (text.size() < N) {
    std::memcpy(field, text.data(), text.size());
    field[text.size()] = '\0';
    return;
  }
  std::memcpy(field, text.data(), N - 4);
  std::memcpy(field + N - 4, "...", 4);
}

// The text of a bounded string field (which deserialization terminates; strnlen all the same).
template <std::size_t N>
std::string_view text_of(const char (&field)[N]) noexcept {
  return {field, strnlen(field, N)};
}

}  // namespace robstride::dds
