// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robstride/client/daemon_client.hpp"
#include "robstride/recording/mcap_recorder.hpp"

namespace robstride_web {

struct RecordingsOptions {
  std::filesystem::path directory;  // empty: no recorder
  std::uint64_t max_directory_bytes = std::uint64_t{1} << 30;
  double max_seconds = 3600;  // the longest one recording may run
};

// The dashboard's recorder (docs/web.md, "Recordings"): one MCAP recording of the daemon's topics
// at a time (lib/recording) into the configured directory, named with the UTC time it began, on a
// thread and DDS client of its own. Each is bounded in time, and every recording ends before the
// directory's files together pass their size limit: nothing fills the disk, and nothing is deleted.
class Recordings {
 public:
  using MakeClient = std::function<std::unique_ptr<robstride::client::DaemonClient>()>;

  // `make_client` is called on this object's thread for each recording.
  Recordings(RecordingsOptions options, MakeClient make_client);
  Recordings(const Recordings&) = delete;
  Recordings& operator=(const Recordings&) = delete;
  Recordings(Recordings&&) = delete;
  Recordings& operator=(Recordings&&) = delete;
  ~Recordings();

  // Starts a recording of `seconds` (at most max_seconds) of `topics` (empty: all); the name of its
  // file, or why not.
  struct Started {
    bool ok = false;
    std::string message;
  };
  Started start(double seconds, const std::vector<robstride::recording::Recorded>& topics);
  // Ends the running recording, if any; says which.
  std::string stop();
  // The recording now, the newest kListed files in the directory (newest first) and the room
  // left: the `recordings` message.
  static constexpr std::size_t kListed = 100;
  [[nodiscard]] nlohmann::json status() const;
  // The path of the finished recording `name`, if it is one of this directory's (never the one
  // being written, nor anything but a plain name of this recorder's pattern).
  [[nodiscard]] std::optional<std::filesystem::path> finished(const std::string& name) const;
  [[nodiscard]] bool enabled() const noexcept { return !options_.directory.empty(); }

 private:
  struct Job {
    std::filesystem::path path;
    std::chrono::steady_clock::time_point until;
    std::vector<robstride::recording::Recorded> topics;
    std::uint64_t max_bytes = 0;
  };
  void work();
  void run(const Job& job);
  [[nodiscard]] std::uint64_t directory_bytes() const;

  RecordingsOptions options_;
  MakeClient make_client_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> job_;           // under mutex_: waiting to start, or running
  std::string running_;              // under mutex_: the running recording's file name
  std::uint64_t running_bytes_ = 0;  // under mutex_
  std::string last_result_;          // under mutex_: how the newest recording ended
  bool stop_ = false;                // under mutex_: end the running recording
  bool ending_ = false;              // under mutex_
  std::thread thread_;
};

// A recording's file name: robstride-YYYYMMDDTHHMMSSZ.mcap, the UTC time it began.
bool is_recording_name(const std::string& name);

}  // namespace robstride_web
