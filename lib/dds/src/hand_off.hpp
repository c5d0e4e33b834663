// SPDX-License-Identifier: Apache-2.0
// What the bridge's intake thread hands its publisher thread, and back. The intake never
// writes a DDS sample or calls the observer: its replies, events and log lines cross here, so
// that every writer and the observer belong to the publisher thread alone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

#include "robstride/core/admin.hpp"
#include "robstride/dds/event_kinds.hpp"
#include "robstride/rt/spsc_queue.hpp"
#include "robstride/rt/wake_signal.hpp"

namespace robstride::dds {

struct IntakeNote {
  enum class Kind : std::uint8_t {
    reply,     // answer client_id's request_id with status and message (and stop awaiting `tag`)
    event,     // publish an event (bus, motor, kind, message)
    awaiting,  // request `tag` went to a bus: its result is answered to client_id's request_id
  };
  // What the log is told besides, for an event.
  enum class Log : std::uint8_t { none, refused, audit };

  Kind kind = Kind::event;
  Log log = Log::none;
  std::string client_id;
  std::uint64_t request_id = 0;
  std::uint8_t status = 0;
  std::string bus;
  std::string motor;
  EventKind event_kind = EventKind::state;
  std::string message;
  std::uint64_t tag = 0;
  core::AdminRequest request;  // awaiting: what was asked (a write's value for the parameter cache)
};

// Intake → publisher: lossless while the publisher keeps up; if it falls behind, notes wait in
// an overflow on the intake side (bounded: the oldest beyond kOverflowLimit are dropped and
// counted). A raise of ready() wakes the publisher.
class NoteChannel {
 public:
  static constexpr unsigned kQueueCapacity = 256;
  static constexpr std::size_t kOverflowLimit = 4096;

  // Intake thread.
  void send(IntakeNote note);
  // Intake thread: moves what waited in the overflow into the queue.
  void flush();
  // Publisher thread.
  bool take(IntakeNote& out) noexcept { return queue_.try_pop(out); }
  [[nodiscard]] const rt::WakeSignal& ready() const noexcept { return ready_; }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  rt::FixedSpscQueue<IntakeNote, kQueueCapacity> queue_;
  std::deque<IntakeNote> overflow_;
  std::uint64_t dropped_ = 0;  // intake-side count, read by the intake (stats)
  rt::WakeSignal ready_;
};

// Publisher → intake: tags of requests whose final result was answered, so the intake frees
// their room in the per-writer limits and the bus scheduler.
using FinishedTags = rt::FixedSpscQueue<std::uint64_t, 1024>;

}  // namespace robstride::dds
