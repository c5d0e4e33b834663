// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>

#include "robstride/core/admin.hpp"
#include "robstride/core/admin_plan.hpp"
#include "robstride/protocol/messages.hpp"

namespace robstride::core {

// Where scan probes go: frames to ids without a slot, counted and timed like
// every other frame of the bus.
class ProbeSink {
 public:
  virtual bool send_probe(const protocol::Message& message) noexcept = 0;
  // `message` bridged to the MIT protocol (an 11-bit frame).
  virtual bool send_mit_probe(const protocol::Message& message) noexcept = 0;

 protected:
  ProbeSink() = default;
  ProbeSink(const ProbeSink&) = default;
  ProbeSink& operator=(const ProbeSink&) = default;
  virtual ~ProbeSink() = default;
};

// The MIT-protocol probe: a read of run_mode (0x300 | id). It needs no host id to be answered
// (the reply comes on the request's identifier) and changes nothing. Another vendor's 11-bit
// device at that identifier may read it as a command: scan with private_only on such a bus.
protocol::Message mit_scan_probe(std::uint8_t host_id, std::uint8_t motor_id) noexcept;
// Its answer, bridged back (mit_bridge.hpp): a read reply for run_mode.
bool is_mit_scan_answer(const protocol::Message& reply) noexcept;

// One scan on the bus thread: to each id a type-0 probe per host id, then the MIT-protocol
// probe, paced to the bus's spare room; the next id as soon as one answers. A late answer
// (after its probe timed out) still counts: the host waited too little, not the motor.
class ScanRun {
 public:
  static constexpr std::int64_t kProbeTimeoutNs = 5'000'000;

  explicit ScanRun(std::int64_t probe_interval_ns) noexcept : probe_interval_ns_(probe_interval_ns) {}

  // The ids lie in 1..127, first ≤ last, and 1..8 host ids are named.
  [[nodiscard]] static bool valid(const AdminRequest& request) noexcept;
  void start(const AdminRequest& request, AdminResult& result, std::int64_t now_ns) noexcept;

  enum class Tick : std::uint8_t { waiting, progress, done };
  // progress: `result` is worth reporting as a progress result; done: it is the scan's result.
  Tick step(std::int64_t now_ns, ProbeSink& probes, AdminResult& result) noexcept;
  void on_reply(std::uint8_t can_id, const protocol::Message& reply, std::int64_t now_ns, AdminResult& result) noexcept;
  // An 11-bit answer (bridged) from `can_id`.
  void on_mit_reply(std::uint8_t can_id, const protocol::Message& reply, std::int64_t now_ns,
                    AdminResult& result) noexcept;
  [[nodiscard]] bool probes_mit() const noexcept { return op_.scan_protocols != ScanProtocols::private_only; }

  [[nodiscard]] bool listens_for_host(std::uint8_t host_id) const noexcept;
  [[nodiscard]] std::int64_t next_due_ns() const noexcept { return waiting_ ? deadline_ns_ : next_probe_ns_; }
  [[nodiscard]] std::uint64_t probes_sent() const noexcept { return probes_sent_; }

 private:
  // The probes of one id: 0 .. host_id_count-1 the type-0 ones (unless mit_only), host_id_count the MIT one.
  [[nodiscard]] std::size_t first_probe() const noexcept;
  [[nodiscard]] std::size_t last_probe() const noexcept;
  void next_id(std::int64_t now_ns) noexcept;
  void found(const ScanFound& motor, std::int64_t now_ns, AdminResult& result) noexcept;

  std::int64_t probe_interval_ns_;
  AdminRequest op_;
  ScanTally tally_{1, 127};
  std::uint8_t scan_id_ = 0;
  std::size_t scan_host_ = 0;
  bool waiting_ = false;
  std::int64_t deadline_ns_ = 0;
  std::int64_t next_probe_ns_ = 0;
  std::uint64_t probes_sent_ = 0;
};

}  // namespace robstride::core
