// SPDX-License-Identifier: Apache-2.0
// The bridge's publishing thread: it owns every writer, the buses' outboxes, the observer and
// the parameter cache. It writes each bus's state when a cycle completes (at most
// state_rate_hz), events, results as replies, diagnostics and parameters, and what the intake
// thread hands it (replies, events, log lines).
#pragma once

#include <poll.h>

#include <atomic>
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "hand_off.hpp"
#include "parameter_cache.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/lateness_stats.hpp"
#include "robstride/dds/bridge.hpp"
#include "robstride/dds/entity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/state_rate_cap.hpp"
#include "robstride/rt/wake_signal.hpp"

namespace robstride::dds {

struct PublisherTopics {
  const Topic& state;
  const Topic& reply;
  const Topic& parameters;
  const Topic& diagnostics;
  const Topic& events;
};

// The publisher thread's name (top -H, the log of its death).
inline constexpr std::string_view kPublisherThread = "dds-publish";

class Publisher {
 public:
  Publisher(const BridgeSettings& settings, Participant& participant, const PublisherTopics& topics,
            const std::string& announcement, std::vector<core::BusOutbox> outboxes, BusObserver* observer,
            NoteChannel& notes, FinishedTags& finished, GuardCondition& wake_intake);

  // The thread's body: until stop(), then publishes what is left.
  void run();
  // Any thread.
  void stop() noexcept {
    stopping_.store(true, std::memory_order_release);
    stop_signal_.raise();
  }

  [[nodiscard]] std::uint64_t replies() const noexcept { return replies_.load(); }
  [[nodiscard]] std::uint64_t state_samples() const noexcept { return state_samples_.load(); }
  [[nodiscard]] std::uint64_t write_failures() const noexcept { return write_failures_.load(); }

 private:
  struct Awaiting {
    std::string client_id;
    std::uint64_t request_id = 0;
    core::AdminRequest request;
    std::int64_t since_ns = 0;
  };

  // Waits until a bus completes a cycle, the intake sends notes, a capped or quiet bus's state is
  // due, diagnostics are due (`next_diagnostics_ns`) or stop() is called.
  void wait(std::int64_t next_diagnostics_ns);
  void take_notes(std::int64_t now_ns);
  void on_note(IntakeNote& note, std::int64_t now_ns);
  // Events, results and parameters of every bus; the state of each bus whose cycle completed
  // (at most state_rate_hz), or that has been quiet for half the state deadline; `flush`: every one.
  void publish_once(bool diagnostics_due, std::int64_t now_ns, bool flush);
  void take_results(std::size_t bus, std::int64_t now_ns);
  void publish_state(std::size_t bus, std::int64_t now_ns);
  void write_event(const std::string& bus, const std::string& motor, EventKind kind, const std::string& message);
  void write_reply(const std::string& client_id, std::uint64_t request_id, const core::AdminResult* result,
                   std::uint8_t status, const std::string& message);
  [[nodiscard]] const std::string& motor_name(std::size_t bus, std::size_t motor) const {
    return outboxes_[bus].settings().motors[motor].name;
  }
  template <typename Sample>
  void count_write(Writer<Sample>& writer, const Sample& sample) {
    if (!writer.write(sample)) {
      ++write_failures_;
    }
  }

  Writer<msg::BusState> state_writer_;
  Writer<msg::Reply> reply_writer_;
  Writer<msg::Parameters> parameters_writer_;
  Writer<msg::BusDiagnostics> diagnostics_writer_;
  Writer<msg::Event> events_writer_;
  std::vector<core::BusOutbox> outboxes_;
  BusObserver* observer_;
  NoteChannel& notes_;
  FinishedTags& finished_;
  GuardCondition& wake_intake_;
  ParameterCache parameters_;
  std::unordered_map<std::uint64_t, Awaiting> awaiting_;  // by request tag

  const std::int64_t diagnostics_period_ns_;
  const std::int64_t state_quiet_ns_;  // half the state deadline: published then even without a cycle
  std::vector<std::uint64_t> state_sequence_;
  std::vector<std::int64_t> last_state_ns_;
  std::vector<bool> cycle_pending_;      // a completed cycle not yet published
  std::vector<StateRateCap> state_cap_;  // state_rate_hz
  // Each bus's state age at its write, over the current diagnostics window.
  std::vector<core::LatenessStats> state_age_;
  std::vector<pollfd> fds_;  // each bus's cycle signal, the intake's notes, the stop signal
  std::vector<msg::MotorState> state_motors_;
  std::vector<msg::MotorDiagnostics> diagnostics_motors_;

  rt::WakeSignal stop_signal_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> replies_{0}, state_samples_{0}, write_failures_{0};
};

}  // namespace robstride::dds
