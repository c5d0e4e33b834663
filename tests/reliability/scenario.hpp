// SPDX-License-Identifier: Apache-2.0
// A bus loop driving enabled motors along a sine on simulated time, with the
// bookkeeping that says afterwards what the daemon lost: slots it did not
// serve, setpoints that never reached a frame, events and results it dropped.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "sim_rig.hpp"

namespace reliability {

using namespace robstride;
using rig::kMs;

struct Losses {
  std::uint64_t slots_missed = 0;       // schedule slots the loop did not serve
  std::uint64_t setpoints_lost = 0;     // motors whose newest setpoint never went out
  std::uint64_t daemon_drops = 0;       // events, results, port events dropped by the loop
  std::uint64_t unexpected_events = 0;  // state changes of motors nothing was done to
};

class Scenario {
 public:
  explicit Scenario(std::vector<core::MotorSettings> motors) : rig_(std::move(motors)) {
    REQUIRE(rig_.ready());
    for (std::size_t m = 0; m < rig_.loop->motor_count(); ++m) {
      REQUIRE(rig_.simple(core::AdminOp::enable, static_cast<std::uint8_t>(m))->status == core::AdminStatus::ok);
    }
    written_.assign(rig_.loop->motor_count(), 0);
    rig_.events.clear();
    base_ = stats();
  }

  // Streams a fresh setpoint to every enabled motor each millisecond.
  void drive(std::int64_t ns) {
    for (std::int64_t t = 0; t < ns; t += kMs) {
      const auto phase = static_cast<float>(static_cast<double>(rig_.now) * 1e-9 * 2 * M_PI);
      for (std::size_t m = 0; m < written_.size(); ++m) {
        if (rig_.status(m).lifecycle == core::Lifecycle::enabled) {
          rig_.setpoint(m, rig::mit(0.5F * std::sin(phase), 20.0F, 1.0F, ++sequence_));
          written_[m] = sequence_;
        }
      }
      rig_.run(kMs);
    }
  }

  // Submits `request` and keeps driving until its final result (or 5 s).
  std::optional<core::AdminResult> request(core::AdminRequest request) {
    request.tag = ++rig_.last_tag;
    if (!rig_.inbox->submit(request)) {
      return std::nullopt;
    }
    for (int i = 0; i < 5000; ++i) {
      drive(kMs);
      for (const auto& r : rig_.results) {
        if (r.tag == request.tag && r.status != core::AdminStatus::progress) {
          return r;
        }
      }
    }
    return std::nullopt;
  }

  // Ten milliseconds without a new setpoint (less than the command timeout),
  // so every motor's newest one has had its slot.
  void settle() { rig_.run(10 * kMs); }

  [[nodiscard]] core::BusLoopStats stats() { return rig_.snapshot().stats; }

  // What the daemon lost since the scenario started; `touched` lists the
  // motors the fault was injected on (their events are expected).
  [[nodiscard]] Losses losses(const std::vector<std::size_t>& touched) {
    Losses l;
    const core::BusLoopStats now = stats();
    l.slots_missed = now.overruns - base_.overruns;
    l.daemon_drops = (now.events_dropped - base_.events_dropped) + (now.results_dropped - base_.results_dropped) +
                     (now.port_events_dropped - base_.port_events_dropped);
    for (std::size_t m = 0; m < written_.size(); ++m) {
      const bool was_touched = std::find(touched.begin(), touched.end(), m) != touched.end();
      if (!was_touched && rig_.status(m).applied_sequence != written_[m]) {
        ++l.setpoints_lost;
      }
    }
    for (const auto& e : rig_.events) {
      if (std::find(touched.begin(), touched.end(), e.motor) == touched.end()) {
        ++l.unexpected_events;
        std::cout << "  unexpected event of motor " << int(e.motor) << ": " << core::describe(e.event) << "\n";
      }
    }
    return l;
  }

  rig::Rig& rig() { return rig_; }

 private:
  rig::Rig rig_;
  std::vector<std::uint64_t> written_;
  std::uint64_t sequence_ = 0;
  core::BusLoopStats base_;
};

inline void report(const std::string& scenario, const std::string& injected, const Losses& l) {
  std::cout << scenario << "\n  injected: " << injected << "\n  lost: " << l.slots_missed << " slots, "
            << l.setpoints_lost << " setpoints, " << l.daemon_drops << " events/results, " << l.unexpected_events
            << " state changes of untouched motors\n";
}

inline void require_nothing_lost(const Losses& l) {
  CHECK(l.slots_missed == 0);
  CHECK(l.setpoints_lost == 0);
  CHECK(l.daemon_drops == 0);
  CHECK(l.unexpected_events == 0);
}

inline std::vector<core::MotorSettings> three_motors(double rate_hz = 500) {
  return {rig::motor("hip", 1, protocol::Model::rs00, rate_hz), rig::motor("knee", 2, protocol::Model::rs03, rate_hz),
          rig::motor("ankle", 3, protocol::Model::rs02, rate_hz)};
}

}  // namespace reliability
