// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "robstride/dds/process_stamp.hpp"

namespace robstride::dds {

// What the daemon's writers carry in their USER_DATA QoS, so that a client can
// tell the daemon's samples from anyone else's on the same topic:
// "robstrided pid=1234 start=5678 boot=UUID pidns=pid:[N] prefix=rt/robstride/".
// Without DDS Security any process can claim it too; what this catches is a
// stray or buggy process answering, an announcement of a daemon that is gone (a
// client on the same host checks the pid's start time and name, see
// process_stamp.hpp), and two processes claiming at once, reported and never
// trusted.
std::string daemon_announcement(std::string_view prefix, const ProcessStamp& process);

struct Announcement {
  ProcessStamp process;
  std::string prefix;
};
std::optional<Announcement> parse_announcement(std::string_view text);

// A client's view of who writes on one of the daemon's topics: samples count
// only from writers that announce the daemon for this prefix (and, on this host,
// are it), and strangers are named once each. Follows a restarted daemon: a
// claimant whose writers are gone, or whose process on this host has exited, is
// forgotten at the next refresh().
class DaemonWriters {
 public:
  // `here`: this process, which tells whether a claimant runs on the same host.
  DaemonWriters(dds_entity_t reader, std::string topic, std::string prefix,
                ProcessStamp here = ProcessStamp::of_self());

  // The sample's writer announces robstrided for this prefix, and it is the only participant that does.
  bool from_daemon(dds_instance_handle_t writer);
  // Forgets writers no longer matched and claimants no longer running, and learns the writers
  // matched since: a second claimant is seen before it writes. Cheap enough for every poll; does
  // its work at most every kRefreshNs.
  void refresh(std::int64_t now_ns);
  static constexpr std::int64_t kRefreshNs = 50'000'000;
  // "another process answers on rt/robstride/reply: …" for each stranger not yet named, and a
  // second participant claiming to be the daemon.
  std::vector<std::string> take_warnings();
  // More than one participant claims to be robstrided for this prefix: nothing can be trusted.
  [[nodiscard]] bool contested() const noexcept { return daemon_participants_.size() > 1; }
  // Exactly one participant claims to be robstrided, and nothing says it is not.
  [[nodiscard]] bool one_daemon() const noexcept { return daemon_participants_.size() == 1; }
  [[nodiscard]] std::string contest_message() const;

 private:
  struct Known {
    bool daemon = false;
    std::string participant;
    ProcessStamp process;  // what a daemon writer's participant announced
  };
  const Known& learn(dds_instance_handle_t writer);
  void count_claimants();

  dds_entity_t reader_;
  std::string topic_;
  std::string prefix_;
  ProcessStamp here_;
  std::int64_t next_refresh_ns_ = 0;
  std::map<dds_instance_handle_t, Known> known_;     // matched writers only, after a refresh
  std::map<std::string, long> daemon_participants_;  // participant GUID → pid it announced
  std::vector<std::string> warnings_;
  std::set<std::string> named_;  // strangers' participants already named
};

}  // namespace robstride::dds
