// SPDX-License-Identifier: Apache-2.0
#include "record_mcap.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <ostream>
#include <thread>

#include "exit_codes.hpp"
#include "robstride/recording/mcap_recorder.hpp"
#include "stop_signals.hpp"

namespace robstridectl {

namespace recording = robstride::recording;
using Clock = std::chrono::steady_clock;

namespace {

std::string counts_text(const recording::McapRecorder& recorder) {
  std::string text;
  for (const auto& [topic, count] : recorder.counts()) {
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", count, recording::topic_name(topic));
  }
  return text;
}

}  // namespace

int run_record_mcap(DaemonClient& client, const McapRecordOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<recording::Recorded> topics;
  for (const auto& name : o.topics) {
    const auto topic = recording::topic_named(name);
    if (!topic) {
      err << fmt::format("robstridectl: record --topics {}: use {}\n", name, recording::topic_choices());
      return kExitUsage;
    }
    topics.push_back(*topic);
  }
  if (topics.empty()) {
    topics = recording::all_topics();
  }
  if (o.file == "-") {
    err << "robstridectl: record --format mcap needs a file (-o FILE): MCAP is binary and ends with an index\n";
    return kExitUsage;
  }
  const auto max_bytes = static_cast<std::uint64_t>(std::llround(o.max_mib * 1024 * 1024));
  if (o.max_mib > 0 && max_bytes < std::uint64_t{64} * 1024) {
    err << fmt::format("robstridectl: record --max-mib {}: give at least 0.0625 (64 KiB)\n", o.max_mib);
    return kExitUsage;
  }
  if (client.buses().empty()) {
    err << "robstridectl: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  std::ofstream file(o.file, std::ios::binary | std::ios::trunc);
  if (!file) {
    err << fmt::format("robstridectl: cannot write {}; check the directory and permissions\n", o.file);
    return kExitUsage;
  }
  recording::McapRecorder recorder(file, client.prefix(), topics, max_bytes);
  const auto start = Clock::now();
  const StopSignals signals;  // Ctrl-C closes the file properly, index and all
  while (Clock::now() - start < std::chrono::duration<double>(o.duration_s) && stop_signal_received() == 0 &&
         recorder.record(client) && recorder.good()) {
    print_warnings(client, err);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  recorder.close();
  file.close();
  if (!recorder.good() || !file) {
    err << fmt::format("robstridectl: writing {} failed (disk full?): it holds what was written before\n", o.file);
    return kExitMotorError;
  }
  const std::string what = fmt::format("{} written to {} ({:.1f} KiB)", counts_text(recorder), o.file,
                                       static_cast<double>(recorder.bytes()) / 1024.0);
  if (const int signal_number = stop_signal_received(); signal_number != 0) {
    out << fmt::format("{}; interrupted ({})\n", what, stop_signal_name(signal_number));
    return kExitInterrupted;
  }
  if (recorder.full()) {
    out << fmt::format("{}; stopped at the size limit (--max-mib {})\n", what, o.max_mib);
    return kExitOk;
  }
  std::uint64_t total = 0;
  for (const auto& entry : recorder.counts()) {
    total += entry.second;
  }
  if (total == 0) {
    err << "robstridectl: nothing recorded: " << client.unreachable_message() << '\n';
    return kExitNoDaemon;
  }
  out << what << '\n';
  return kExitOk;
}

}  // namespace robstridectl
