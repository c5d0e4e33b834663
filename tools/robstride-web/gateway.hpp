// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "api.hpp"
#include "backups.hpp"
#include "jog.hpp"
#include "recordings.hpp"
#include "robstride/client/daemon_client.hpp"
#include "robstride/security/identity.hpp"

namespace robstride_web {

struct GatewayOptions {
  int domain = 0;
  std::string prefix = "rt/robstride/";
  double request_timeout_s = 5.0;
  std::optional<robstride::security::Identity> identity;  // DDS Security: the gateway's own identity and role
  RecordingsOptions recordings;                           // the dashboard's recorder; no directory: none
};

// What the gateway hands to the web side. Called from the gateway's threads: implementations
// post to their own.
class GatewaySink {
 public:
  virtual void on_event(std::shared_ptr<const std::string> event) = 0;
  virtual void on_diagnostics(std::shared_ptr<const std::string> diagnostics) = 0;
  virtual void on_parameters(std::shared_ptr<const std::string> parameters) = 0;
  // Each sample of the daemon's topics as it came over DDS, for relays that pass samples on as
  // they are (the Foxglove protocol).
  virtual void on_sample(robstride::client::DaemonClient::Recorded topic, std::span<const std::byte> cdr,
                         std::int64_t written_ns) = 0;
  // The daemon's state writer came alive, or its liveliness was lost (stopped, hung, gone).
  virtual void on_daemon_alive(bool alive) = 0;
  // Whether anyone takes on_sample()'s samples now: while nobody does, they stay in the DDS
  // reader's history (the newest of each, as its QoS keeps them) and cost no copy.
  [[nodiscard]] virtual bool wants_samples() const = 0;

 protected:
  GatewaySink() = default;
  GatewaySink(const GatewaySink&) = default;
  GatewaySink& operator=(const GatewaySink&) = default;
  virtual ~GatewaySink() = default;
};

// robstride-web's side of the daemon's DDS topics: one thread follows state, events and
// diagnostics (keeping only the newest state, so memory stays flat whatever the rate), and hands
// every sample on as it came (on_sample); another
// sends operations the moment they come, in the order they came, and matches the replies as
// they arrive. So a disable sent after an enable is never overtaken by it, and a stop never
// waits behind a slow parameter store. The queue and the operations open are bounded.
class Gateway {
 public:
  static constexpr std::size_t kQueueCapacity = 64;  // operations waiting to be sent, or for their reply
  static constexpr std::size_t kRecentEvents = 64;
  using Done = std::function<void(nlohmann::json reply)>;

  Gateway(const GatewayOptions& options, GatewaySink& sink);
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;
  Gateway(Gateway&&) = delete;
  Gateway& operator=(Gateway&&) = delete;
  ~Gateway();

  // The newest state as a JSON text (nothing before the first sample), and the motors it lists.
  [[nodiscard]] std::shared_ptr<const std::string> latest_state() const;
  [[nodiscard]] std::vector<robstride::client::BusView> layout() const;
  // The daemon's newest known parameter values as a JSON text (nothing before its first sample).
  [[nodiscard]] std::shared_ptr<const std::string> latest_parameters() const;
  // The newest events, oldest first, for a client that just subscribed.
  [[nodiscard]] std::vector<std::shared_ptr<const std::string>> recent_events() const;
  // The model of `motor` (a name or BUS:ID) as the daemon's state says, if it knows the motor.
  [[nodiscard]] std::optional<std::string> model_of(const std::string& motor) const;

  // Queues `op`; `done` gets the daemon's reply (or why there was none) on a gateway thread.
  // False, without calling `done`, when the queue is full. A disable ends the motor's jog stream
  // and stops its parameter load, an e-stop every one, before the operation is queued: no stream
  // or load outlives a stop. A backup (param_dump, param_load) goes to Backups instead, and the
  // recorder's operations (record_start, record_stop) are answered at once.
  bool submit(Operation op, Done done);

  // Starts or updates `session`'s jog stream (its motor already checked against the state), which
  // the request thread sends every kJogPeriod until a stop (JogStreams). `notify` is called on a
  // gateway thread.
  JogStreams::Outcome jog(std::uint64_t session, const Jog& jog, JogStreams::Notify notify);
  void stop_jog(const std::string& motor, const std::string& why);
  void stop_jogs_of(std::uint64_t session, const std::string& why);
  // The name of `motor` (a name or BUS:ID) in the daemon's state, if it lists it.
  [[nodiscard]] std::optional<std::string> motor_named(const std::string& motor) const;
  // Whether this gateway's identity may publish setpoints (an observer may not), and why not.
  [[nodiscard]] bool can_command() const noexcept;
  [[nodiscard]] const Recordings& recordings() const noexcept { return recordings_; }
  // The daemon's DDS topic prefix (rt/robstride/).
  [[nodiscard]] const std::string& prefix() const noexcept { return prefix_; }
  static constexpr std::chrono::milliseconds kJogPeriod{10};

 private:
  struct Job {
    Operation op;
    Done done;
  };
  struct Open {
    std::uint64_t request_id = 0;
    Job job;
    std::chrono::steady_clock::time_point deadline;
  };

  void follow();
  void carry_out();
  // Under mutex_: the motor of the state that `motor` (a name or BUS:ID) names, or null.
  [[nodiscard]] const robstride::client::MotorView* find_motor(const std::string& motor) const;
  void finish(Open& open, const nlohmann::json& reply);

  GatewaySink& sink_;
  std::string prefix_;
  double request_timeout_s_;
  robstride::client::DaemonClient telemetry_;
  // The same topics again as CDR, for on_sample(): a reader takes a sample either way, not both.
  robstride::client::DaemonClient relay_;
  robstride::client::DaemonClient requester_;
  mutable std::mutex mutex_;
  std::shared_ptr<const std::string> state_;
  std::shared_ptr<const std::string> parameters_;
  std::vector<robstride::client::BusView> buses_;
  std::deque<std::shared_ptr<const std::string>> recent_events_;
  std::mutex jobs_mutex_;
  std::condition_variable jobs_ready_;
  std::deque<Job> jobs_;
  std::size_t open_count_ = 0;  // under jobs_mutex_: operations sent, reply not yet in
  JogStreams jogs_;             // under jobs_mutex_
  std::chrono::steady_clock::time_point next_jog_{};
  Backups backups_;
  Recordings recordings_;
  std::atomic<bool> stopping_{false};
  std::thread follower_;
  std::thread requests_;
};

}  // namespace robstride_web
