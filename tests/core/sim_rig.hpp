// SPDX-License-Identifier: Apache-2.0
// A bus loop against simulated motors, stepped on simulated time, with a
// sniffer on the same bus: the test fixture of the control core.
#pragma once

#include <poll.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/reply_filters.hpp"
#include "robstride/protocol/codec.hpp"
#include "robstride/sim/sim_bus.hpp"

namespace rig {

using namespace robstride;

inline constexpr std::int64_t kMs = 1'000'000;

inline core::MotorSettings motor(std::string name, std::uint8_t id, protocol::Model model, double rate_hz = 500) {
  core::MotorSettings m;
  m.name = std::move(name);
  m.id = id;
  m.spec = protocol::model_spec(model);
  m.rate_hz = rate_hz;
  m.limits = core::limits_from_ranges(m.spec.ranges);
  m.hold = core::default_hold_gains(m.spec.ranges);
  m.command_timeout_ms = 20;
  return m;
}

inline core::MotorSettings mit_protocol_motor(std::string name, std::uint8_t id, protocol::Model model) {
  core::MotorSettings m = motor(std::move(name), id, model);
  m.protocol = protocol::Protocol::mit;
  return m;
}

inline core::Setpoint mit(float position, float kp, float kd, std::uint64_t sequence) {
  core::Setpoint s;
  s.mode = core::ControlMode::mit;
  s.position = position;
  s.kp = kp;
  s.kd = kd;
  s.sequence = sequence;
  return s;
}

inline core::Setpoint position(float target, std::uint64_t sequence) {
  core::Setpoint s;
  s.mode = core::ControlMode::position;
  s.position = target;
  s.sequence = sequence;
  return s;
}

inline core::Setpoint velocity(float target, std::uint64_t sequence) {
  core::Setpoint s;
  s.mode = core::ControlMode::velocity;
  s.velocity = target;
  s.sequence = sequence;
  return s;
}

struct Rig {
  // Two motors, hip (id 1, rs-00) and knee (id 2, rs-03), unless `motors` says otherwise.
  explicit Rig(std::vector<core::MotorSettings> motors = {motor("hip", 1, protocol::Model::rs00),
                                                          motor("knee", 2, protocol::Model::rs03)},
               const std::function<void(sim::MotorConfig&)>& tweak = {}) {
    settings.name = "leg";
    settings.motors = std::move(motors);
    for (const auto& m : settings.motors) {
      sim::MotorConfig config = sim::default_motor_config(m.spec.model, m.id);
      config.quirks.announce_at_boot = false;
      config.protocol = m.protocol;
      if (tweak) {
        tweak(config);
      }
      bus.add_motor(config);
    }
    port = bus.connect("daemon");
    port->set_filters(core::reply_filters(settings));  // as the daemon opens its port
    sniffer = bus.connect("sniffer");
    restart_loop();
  }

  void restart_loop() {
    inbox.reset();
    outbox.reset();
    loop = std::make_unique<core::BusLoop>(settings, *port, now);
    inbox.emplace(loop->take_inbox());
    outbox.emplace(loop->take_outbox());
  }
  // The newest snapshot the loop published (after a step), or the last one taken.
  const core::BusSnapshot& snapshot() {
    outbox->take_snapshot();
    return outbox->snapshot();
  }

  // A step at `now`, after lowering the wake signal when raised, as the bus thread's wait does;
  // the step's next deadline.
  std::int64_t step() {
    pollfd raised{loop->wake_signal().fd(), POLLIN, 0};
    if (::poll(&raised, 1, 0) == 1) {
      loop->wake_signal().lower();
    }
    return loop->step(now);
  }

  // Runs both sides in 50 µs steps for `ns` of simulated time.
  void run(std::int64_t ns) {
    const std::int64_t end = now + ns;
    while (now < end) {
      now += 50'000;
      bus.run_until(now);
      step();
      collect();
      if (on_step) {
        on_step();
      }
    }
  }

  // Runs until every motor has its start-up configuration (or 1 s passes).
  bool ready() {
    for (int i = 0; i < 1000; ++i) {
      bool all = true;
      for (std::size_t m = 0; m < loop->motor_count(); ++m) {
        all = all && status(m).configured;
      }
      if (all) {
        return true;
      }
      run(kMs);
    }
    return false;
  }

  // Submits `request` and runs until its final result arrives (or 5 s pass).
  std::optional<core::AdminResult> request(core::AdminRequest request) {
    request.tag = ++last_tag;
    if (!inbox->submit(request)) {
      return std::nullopt;
    }
    for (int i = 0; i < 5000; ++i) {
      run(kMs);
      for (const auto& r : results) {
        if (r.tag == request.tag && r.status != core::AdminStatus::progress) {
          return r;
        }
      }
    }
    return std::nullopt;
  }

  std::optional<core::AdminResult> simple(core::AdminOp op, std::uint8_t motor_index) {
    core::AdminRequest r;
    r.op = op;
    r.motor = motor_index;
    return request(r);
  }

  // A set-id of motor `motor_index` to `new_id`, not yet submitted (tests that watch the bus
  // while it runs submit it themselves).
  static core::AdminRequest set_id_request(std::uint8_t motor_index, std::uint8_t new_id) {
    core::AdminRequest r;
    r.op = core::AdminOp::set_id;
    r.motor = motor_index;
    r.new_id = new_id;
    return r;
  }

  void collect() {
    core::AdminResult r;
    while (outbox->take_result(r)) {
      results.push_back(r);
    }
    core::BusMotorEvent e;
    while (outbox->take_event(e)) {
      events.push_back(e);
    }
  }

  [[nodiscard]] const core::MotorStatus& status(std::size_t i) const { return loop->channel(i).status(); }

  // What the daemon sent since the last call, decoded.
  [[nodiscard]] std::vector<protocol::Message> sniffed_requests() const {
    std::vector<protocol::Message> out;
    std::array<can::ReceivedFrame, 64> got{};
    for (std::size_t n = sniffer->receive(got); n > 0; n = sniffer->receive(got)) {
      for (std::size_t k = 0; k < n; ++k) {
        if (protocol::guess_direction(got[k].frame, protocol::kCommonHostIds) == protocol::Direction::to_motor) {
          const auto m = protocol::decode_request(got[k].frame, protocol::model_spec(protocol::Model::rs00));
          if (m.ok()) {
            out.push_back(m.value());
          }
        }
      }
    }
    return out;
  }

  void setpoint(std::size_t motor_index, const core::Setpoint& s) { inbox->post(motor_index, s); }

  // Called after every 50 µs step (a trace recorder reads the sniffer there).
  std::function<void()> on_step;
  ManualClock clock;
  sim::SimBus bus{sim::SimBusConfig{}, clock};
  core::BusSettings settings;
  std::unique_ptr<can::Port> port;
  std::unique_ptr<can::Port> sniffer;
  std::unique_ptr<core::BusLoop> loop;
  std::optional<core::BusInbox> inbox;
  std::optional<core::BusOutbox> outbox;
  std::int64_t now = 0;
  std::uint64_t last_tag = 0;
  std::vector<core::AdminResult> results;
  std::vector<core::BusMotorEvent> events;
};

template <typename T>
std::size_t count_of(const std::vector<protocol::Message>& messages) {
  return static_cast<std::size_t>(std::count_if(
      messages.begin(), messages.end(), [](const protocol::Message& m) { return std::holds_alternative<T>(m); }));
}

}  // namespace rig
