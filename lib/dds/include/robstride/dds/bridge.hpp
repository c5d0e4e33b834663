// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robstride/core/bus_loop.hpp"
#include "robstride/core/thread_death.hpp"
#include "robstride/dds/security_files.hpp"

namespace robstride::dds {

struct BridgeSettings {
  int domain = 0;
  std::string topic_prefix = "rt/robstride/";
  double state_rate_hz = 500;  // state samples per bus per second
  double diagnostics_rate_hz = 1;
  // DDS Security: the daemon's identity. Requests are then taken only from role partitions
  // and checked against the sender's role (access_policy.hpp).
  std::optional<SecurityFiles> security;
  // An exception that ends the intake or the publisher thread goes here (core/thread_death.hpp).
  core::ThreadDeathHandler on_thread_death;
};

// What the bridge takes off each bus, passed on (for the log) after it is published. Every
// method is called from the bridge's publisher thread only (the intake hands its refusals and
// audits over), so an observer needs no lock of its own.
class BusObserver {
 public:
  BusObserver() = default;
  BusObserver(const BusObserver&) = delete;
  BusObserver& operator=(const BusObserver&) = delete;
  BusObserver(BusObserver&&) = delete;
  BusObserver& operator=(BusObserver&&) = delete;
  virtual ~BusObserver() = default;
  virtual void on_event(std::size_t bus, const core::BusMotorEvent& event) = 0;
  virtual void on_port_event(std::size_t bus, const can::BusEvent& event) = 0;
  virtual void on_result(std::size_t bus, const core::AdminResult& result) = 0;
  virtual void on_snapshot(std::size_t bus, const core::BusSnapshot& snapshot) = 0;
  // A command or request from a client that was refused before reaching a bus.
  virtual void on_refused(const std::string& what) = 0;
  // A safety-relevant request (enable, zero, store, set-id, e-stop, parameter writes) and who sent
  // it, as it arrived.
  virtual void on_audit(const std::string& what) = 0;
};

struct BridgeStats {
  std::uint64_t commands = 0;           // command samples taken
  std::uint64_t setpoints = 0;          // setpoints handed to a motor's mailbox
  std::uint64_t refused_setpoints = 0;  // unknown motor, bad mode, non-finite, unused field, stale sequence
  std::uint64_t requests = 0;
  std::uint64_t refused_requests = 0;  // answered without reaching a bus (unknown motor, busy, …)
  std::uint64_t replies = 0;
  std::uint64_t state_samples = 0;
  std::uint64_t write_failures = 0;
};

// Robstrided's DDS side: the topics under the prefix, an intake thread
// ("dds-intake": the readers and each bus's BusInbox) that checks and posts
// setpoints and queues requests, and a publisher thread ("dds-publish": every
// writer, each bus's BusOutbox, the observer, the parameter cache) that
// publishes snapshots, events and results. The real-time bus threads never see
// DDS; the intake hands the publisher its replies and log lines over an SPSC
// queue, and the publisher hands back which requests finished.
class Bridge {
 public:
  // `buses` outlive the bridge; `observer` may be null.
  Bridge(const BridgeSettings& settings, std::vector<core::BusLoop*> buses, BusObserver* observer);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;
  Bridge(Bridge&&) = delete;
  Bridge& operator=(Bridge&&) = delete;

  void start();
  // Publishes what is left, then ends both threads.
  void stop();
  [[nodiscard]] BridgeStats stats() const;
  // The daemon's own request (a reload's set_limits), from any thread: the intake thread,
  // the buses' only request producer, hands it on, and keeps it while the bus's queue is full
  // (a newer one for the same motor replaces it). Its result goes to the observer.
  void submit_own(std::size_t bus, const core::AdminRequest& request);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robstride::dds
