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

namespace robstride::dds {

// What the daemon's writers carry in their USER_DATA QoS, so that a client can
// tell the daemon's samples from anyone else's on the same topic:
// "robstrided pid=1234 prefix=rt/robstride/". Without DDS Security any process
// can claim it too; what this catches is a stray or buggy process answering,
// and two processes claiming at once is reported, never trusted.
std::string daemon_announcement(std::string_view prefix, long pid);

struct Announcement {
  long pid = 0;
  std::string prefix;
};
std::optional<Announcement> parse_announcement(std::string_view text);

// A client's view of who writes on one of the daemon's topics: samples count
// only from writers that announce the daemon for this prefix, and strangers are
// named once each.
class DaemonWriters {
 public:
  DaemonWriters(dds_entity_t reader, std::string topic, std::string prefix);

  // The sample's writer announces robstrided for this prefix, and it is the only participant that does.
  bool from_daemon(dds_instance_handle_t writer);
  // "another process answers on rt/robstride/reply: …" for each stranger not yet named, and a
  // second participant claiming to be the daemon.
  std::vector<std::string> take_warnings();
  // More than one participant claims to be robstrided for this prefix: nothing can be trusted.
  [[nodiscard]] bool contested() const noexcept { return daemon_participants_.size() > 1; }
  [[nodiscard]] std::string contest_message() const;

 private:
  struct Known {
    bool daemon = false;
    std::string participant;
  };
  const Known& learn(dds_instance_handle_t writer);

  dds_entity_t reader_;
  std::string topic_;
  std::string prefix_;
  std::map<dds_instance_handle_t, Known> known_;
  std::map<std::string, long> daemon_participants_;  // participant GUID → pid it announced
  std::vector<std::string> warnings_;
  std::set<std::string> named_;
};

}  // namespace robstride::dds
