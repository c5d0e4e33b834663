// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "api.hpp"
#include "robstride/client/requester.hpp"

namespace robstride_web {

// The dashboard's parameter dump and load (docs/web.md, "Parameters"): one at a time, on a thread
// and requester of its own, since a backup asks the daemon one parameter after another and must
// not hold up the gateway's other operations (a stop never waits behind it). The files are those
// of `robstridectl param dump` (lib/param_backup). A load stops before its next write at an
// e-stop, a disable of its motor, or the gateway's end.
class Backups {
 public:
  using Done = std::function<void(nlohmann::json reply)>;

  // Makes the requester of one backup, on this object's thread, which alone uses it; it goes with
  // the backup, so an idle gateway keeps no DDS reader of the daemon's busy topics for it.
  using MakeRequester = std::function<std::unique_ptr<robstride::client::Requester>()>;
  explicit Backups(MakeRequester make_requester);
  Backups(const Backups&) = delete;
  Backups& operator=(const Backups&) = delete;
  Backups(Backups&&) = delete;
  Backups& operator=(Backups&&) = delete;
  ~Backups();

  // Starts `op` (param_dump or param_load) on `motor` (its name in the daemon's state, which stop()
  // matches); `done` gets its reply on this object's thread. While another runs, `done` gets a
  // "busy" reply at once.
  void start(Operation op, const std::string& motor, Done done);
  // Stops the running load before its next write: every motor's (`motor` empty) or `motor`'s.
  void stop(const std::string& motor, const std::string& why);

 private:
  struct Job {
    Operation op;
    Done done;
  };
  void work();
  [[nodiscard]] nlohmann::json carry_out(robstride::client::Requester& requester, const Operation& op);
  [[nodiscard]] std::optional<std::string> stop_reason();

  MakeRequester make_requester_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<Job> job_;           // under mutex_: waiting to start, or running
  std::string running_motor_;        // under mutex_
  std::optional<std::string> stop_;  // under mutex_: why the running load must stop
  bool ending_ = false;              // under mutex_
  std::thread thread_;
};

}  // namespace robstride_web
