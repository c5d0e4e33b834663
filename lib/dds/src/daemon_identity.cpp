// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/daemon_identity.hpp"

#include <fmt/format.h>

#include <charconv>

#include "robstride/dds/entity.hpp"

namespace robstride::dds {

namespace {
constexpr std::string_view kTag = "robstrided pid=";
constexpr std::string_view kPrefixKey = " prefix=";
}  // namespace

std::string daemon_announcement(std::string_view prefix, long pid) {
  return fmt::format("{}{}{}{}", kTag, pid, kPrefixKey, prefix);
}

std::optional<Announcement> parse_announcement(std::string_view text) {
  if (!text.starts_with(kTag)) {
    return std::nullopt;
  }
  text.remove_prefix(kTag.size());
  Announcement a;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), a.pid);
  const std::string_view rest(end, static_cast<std::size_t>(text.data() + text.size() - end));
  if (error != std::errc{} || a.pid <= 0 || !rest.starts_with(kPrefixKey)) {
    return std::nullopt;
  }
  a.prefix = rest.substr(kPrefixKey.size());
  return a;
}

DaemonWriters::DaemonWriters(dds_entity_t reader, std::string topic, std::string prefix)
    : reader_(reader), topic_(std::move(topic)), prefix_(std::move(prefix)) {}

const DaemonWriters::Known& DaemonWriters::learn(dds_instance_handle_t writer) {
  if (const auto it = known_.find(writer); it != known_.end()) {
    return it->second;
  }
  static const Known unmatched;
  const auto info = matched_publication(reader_, writer);
  if (!info) {
    return unmatched;  // gone already: asked again if it writes again
  }
  Known known;
  {
    known.participant = info->participant_guid;
    const auto announced = parse_announcement(info->user_data);
    known.daemon = announced && announced->prefix == prefix_;
    if (known.daemon) {
      daemon_participants_.emplace(info->participant_guid, announced->pid);
      if (daemon_participants_.size() == 2) {
        warnings_.push_back(contest_message());
      }
    } else if (named_.insert(info->participant_guid).second) {
      warnings_.push_back(fmt::format(
          "another process answers on {}: participant {} ({}) does not announce itself as robstrided for "
          "prefix {}; its samples are ignored",
          topic_, info->participant_guid, info->user_data.empty() ? "no USER_DATA" : info->user_data, prefix_));
    }
  }
  return known_.emplace(writer, known).first->second;
}

bool DaemonWriters::from_daemon(dds_instance_handle_t writer) { return learn(writer).daemon && !contested(); }

std::vector<std::string> DaemonWriters::take_warnings() { return std::exchange(warnings_, {}); }

std::string DaemonWriters::contest_message() const {
  std::string pids;
  for (const auto& [participant, pid] : daemon_participants_) {
    pids += fmt::format("{}{} (participant {})", pids.empty() ? "" : ", ", pid, participant);
  }
  return fmt::format(
      "more than one process claims to be robstrided for prefix {}: pids {}; none is trusted until only one "
      "is left (is a second daemon or an impostor running?)",
      prefix_, pids);
}

}  // namespace robstride::dds
