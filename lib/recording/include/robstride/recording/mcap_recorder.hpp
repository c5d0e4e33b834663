// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/client/daemon_client.hpp"
#include "robstride/mcap/writer.hpp"

namespace robstride::recording {

using Recorded = client::DaemonClient::Recorded;

// "state", "events", "diagnostics", "parameters": the names --topics takes.
std::string_view topic_name(Recorded topic) noexcept;
// Every topic a recording can keep, in that order: what one keeps unless told otherwise.
std::vector<Recorded> all_topics();
std::optional<Recorded> topic_named(std::string_view name) noexcept;
// "state, events, diagnostics, parameters"
std::string topic_choices();
// The ROS 2 name of `topic` under the daemon's DDS topic prefix: rt/robstride/ gives
// /robstride/state, as ros2 topic list shows it.
std::string ros2_topic(std::string_view prefix, Recorded topic);

// The daemon's topics into one MCAP file: a channel per topic in CDR with its ros2msg schema
// (profile ros2), each sample as it came over the wire, logged at its arrival and published at the
// time the daemon wrote it. Chunks end every second or megabyte, so a recording that is killed
// keeps all but the last second.
class McapRecorder {
 public:
  static constexpr std::int64_t kChunkSeconds = 1;

  // `max_bytes` (0: none) bounds the whole file, summary and footer included.
  McapRecorder(std::ostream& out, std::string_view prefix, const std::vector<Recorded>& topics,
               std::uint64_t max_bytes);

  // Writes what `client` took of the recorded topics since the last call. False once the size
  // limit ended the recording: the sample that would have passed it is not written.
  bool record(client::DaemonClient& client);
  // Ends the file: summary, indexes and footer. Nothing is recorded after it.
  void close();

  [[nodiscard]] const std::map<Recorded, std::uint64_t>& counts() const noexcept { return counts_; }
  [[nodiscard]] std::uint64_t bytes() const noexcept { return writer_.bytes_written() + writer_.bytes_pending(); }
  [[nodiscard]] bool full() const noexcept { return full_; }
  [[nodiscard]] bool good() const { return writer_.good(); }

 private:
  mcap::Writer writer_;
  std::map<Recorded, std::uint16_t> channels_;
  std::map<Recorded, std::uint64_t> counts_;
  std::uint64_t max_bytes_;
  std::int64_t chunk_started_ns_ = 0;
  bool full_ = false;
};

}  // namespace robstride::recording
