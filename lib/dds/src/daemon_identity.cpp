// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/daemon_identity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

#include "robstride/dds/entity.hpp"

namespace robstride::dds {

namespace {

constexpr std::string_view kTag = "robstrided";

// The text after "KEY=" up to the next space (all the rest for the last key), and what follows.
std::optional<std::string_view> take_field(std::string_view& text, std::string_view key, bool last = false) {
  const std::string_view start = " ";
  if (!text.starts_with(start) || !text.substr(1).starts_with(key) || text.size() < 2 + key.size() ||
      text[1 + key.size()] != '=') {
    return std::nullopt;
  }
  text.remove_prefix(2 + key.size());
  const std::size_t end = last ? text.size() : text.find(' ');
  const std::string_view value = text.substr(0, end);
  text.remove_prefix(end == std::string_view::npos ? text.size() : end);
  return value;
}

template <typename Number>
bool parse_number(std::string_view text, Number& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc{} && end == text.data() + text.size();
}

}  // namespace

std::string daemon_announcement(std::string_view prefix, const ProcessStamp& process) {
  return fmt::format("{} pid={} start={} boot={} pidns={} prefix={}", kTag, process.pid, process.start_ticks,
                     process.boot_id, process.pid_namespace, prefix);
}

std::optional<Announcement> parse_announcement(std::string_view text) {
  if (!text.starts_with(kTag)) {
    return std::nullopt;
  }
  text.remove_prefix(kTag.size());
  Announcement a;
  const auto pid = take_field(text, "pid");
  const auto start = take_field(text, "start");
  const auto boot = take_field(text, "boot");
  const auto pid_namespace = take_field(text, "pidns");
  const auto prefix = take_field(text, "prefix", true);
  if (!pid || !start || !boot || !pid_namespace || !prefix || !parse_number(*pid, a.process.pid) ||
      a.process.pid <= 0 || !parse_number(*start, a.process.start_ticks) || boot->empty()) {
    return std::nullopt;
  }
  a.process.boot_id = *boot;
  a.process.pid_namespace = *pid_namespace;
  a.prefix = *prefix;
  return a;
}

DaemonWriters::DaemonWriters(dds_entity_t reader, std::string topic, std::string prefix, ProcessStamp here)
    : reader_(reader), topic_(std::move(topic)), prefix_(std::move(prefix)), here_(std::move(here)) {}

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
  known.participant = info->participant_guid;
  const auto announced = parse_announcement(info->user_data);
  const bool claims = announced && announced->prefix == prefix_;
  const auto problem = claims ? claim_problem(announced->process, here_) : std::nullopt;
  known.daemon = claims && !problem;
  if (known.daemon) {
    known.process = announced->process;
    const bool first_of_participant =
        daemon_participants_.emplace(info->participant_guid, announced->process.pid).second;
    if (first_of_participant && daemon_participants_.size() == 2) {
      warnings_.push_back(contest_message());
    }
  } else if (named_.insert(info->participant_guid).second) {
    warnings_.push_back(
        problem ? fmt::format("another process answers on {}: participant {} claims to be robstrided for prefix {}, "
                              "but {}; its samples are ignored",
                              topic_, info->participant_guid, prefix_, *problem)
                : fmt::format("another process answers on {}: participant {} ({}) does not announce itself as "
                              "robstrided for prefix {}; its samples are ignored",
                              topic_, info->participant_guid,
                              info->user_data.empty() ? "no USER_DATA" : info->user_data, prefix_));
  }
  return known_.emplace(writer, known).first->second;
}

void DaemonWriters::refresh(std::int64_t now_ns) {
  if (now_ns < next_refresh_ns_) {
    return;
  }
  next_refresh_ns_ = now_ns + kRefreshNs;
  const std::vector<dds_instance_handle_t> matched = matched_publications(reader_);
  const bool was_contested = contested();
  std::erase_if(known_, [&](const auto& entry) {
    const auto& [writer, known] = entry;
    if (std::find(matched.begin(), matched.end(), writer) == matched.end()) {
      return true;
    }
    // A claimant on this host whose process has exited: forgotten now, not when its lease ends.
    return known.daemon && claim_problem(known.process, here_).has_value();
  });
  for (const dds_instance_handle_t writer : matched) {
    learn(writer);
  }
  count_claimants();
  if (was_contested && daemon_participants_.size() == 1) {
    const auto& [participant, pid] = *daemon_participants_.begin();
    warnings_.push_back(
        fmt::format("only one process claims to be robstrided for prefix {} now: pid {} "
                    "(participant {}); its samples count again",
                    prefix_, pid, participant));
  }
}

void DaemonWriters::count_claimants() {
  std::map<std::string, long> claimants;
  std::set<std::string> present;
  for (const auto& [writer, known] : known_) {
    present.insert(known.participant);
    if (known.daemon) {
      claimants.emplace(known.participant, known.process.pid);
    }
  }
  daemon_participants_ = std::move(claimants);
  // A stranger that left and comes back is named again; the set holds only who is here.
  std::erase_if(named_, [&](const std::string& participant) { return present.count(participant) == 0; });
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
