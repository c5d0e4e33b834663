// SPDX-License-Identifier: Apache-2.0
// Faults injected while motors move, on simulated time: each scenario prints
// what it injected and what the daemon lost, and the loss must be nothing —
// no slot skipped, no newest setpoint left unsent, no event dropped, and no
// motor other than the one hurt changing state.
#include <catch2/catch.hpp>

#include <algorithm>

#include <fmt/format.h>

#include <cstdlib>

#include "robstride/can/forwarding_port.hpp"
#include "scenario.hpp"

using namespace robstride;
using core::AdminOp;
using core::AdminStatus;
using core::Lifecycle;
using reliability::Scenario;
using rig::kMs;

namespace {

// Refuses every frame with queue_full while `choked`, like a SocketCAN queue
// answering ENOBUFS; otherwise passes everything through.
class ChokingPort final : public can::ForwardingPort {
 public:
  using ForwardingPort::ForwardingPort;
  can::SendStatus send(const protocol::CanFrame& frame) noexcept override {
    if (choked) {
      ++refused;
      return can::SendStatus::queue_full;
    }
    return inner().send(frame);
  }

  bool choked = false;
  std::uint64_t refused = 0;
};

bool saw(const std::vector<core::BusMotorEvent>& events, std::uint8_t motor, Lifecycle to) {
  return std::any_of(events.begin(), events.end(),
                     [&](const core::BusMotorEvent& e) { return e.motor == motor && e.event.to == to; });
}

}  // namespace

TEST_CASE("a motor silent for 200 ms mid-motion goes offline and returns disabled, the others lose nothing") {
  Scenario s(reliability::three_motors());
  s.drive(200 * kMs);
  s.rig().bus.motor(2)->set_silent(true);
  s.drive(200 * kMs);
  s.rig().bus.motor(2)->set_silent(false);
  s.drive(300 * kMs);
  s.settle();
  const auto lost = s.losses({1});
  reliability::report("silent motor", "knee (id 2) silent for 200 ms while all three follow a sine", lost);
  reliability::require_nothing_lost(lost);
  CHECK(saw(s.rig().events, 1, Lifecycle::offline));
  CHECK(s.rig().status(1).lifecycle == Lifecycle::disabled);  // back, but never re-enabled by itself
  CHECK(s.rig().status(1).configured);                        // and configured again: it may have rebooted
  CHECK_FALSE(s.rig().bus.motor(2)->enabled());
  CHECK(s.rig().status(0).lifecycle == Lifecycle::enabled);
  CHECK(s.rig().status(2).lifecycle == Lifecycle::enabled);
}

TEST_CASE("a motor that faults mid-motion stops and reports it, cleared, it moves again, the others lose nothing") {
  Scenario s(reliability::three_motors());
  s.drive(200 * kMs);
  s.rig().bus.post([](sim::SimBus& b, std::int64_t t) { b.motor(1)->inject_fault(sim::InjectedFault::encoder, t); });
  s.drive(100 * kMs);
  CHECK(s.rig().status(0).lifecycle == Lifecycle::fault);
  CHECK(s.rig().status(0).fault_word != 0);
  const auto faulted = std::find_if(s.rig().events.begin(), s.rig().events.end(), [](const core::BusMotorEvent& e) {
    return e.motor == 0 && e.event.reason == core::Reason::fault_reported;
  });
  REQUIRE(faulted != s.rig().events.end());
  // The sim reports an encoder fault as fault-word bit 9, the manual's position-initialisation fault.
  CHECK_THAT(core::describe(faulted->event),
             Catch::Contains("(position_init; type-2 bits 0x00, fault word 0x00000200)"));
  CHECK_FALSE(s.rig().bus.motor(1)->enabled());
  REQUIRE(s.rig().simple(AdminOp::clear_fault, 0)->status == AdminStatus::ok);
  REQUIRE(s.rig().simple(AdminOp::enable, 0)->status == AdminStatus::ok);
  s.drive(200 * kMs);
  s.settle();
  const auto lost = s.losses({0});
  reliability::report("fault mid-motion", "encoder fault on hip (id 1) while all three follow a sine", lost);
  reliability::require_nothing_lost(lost);
  CHECK(s.rig().status(0).lifecycle == Lifecycle::enabled);
  CHECK(s.rig().bus.motor(1)->enabled());
}

TEST_CASE("1 % of frames lost, 1 % corrupted, 1 % doubled for 20 s: no motor drops out, no answer is lost") {
  Scenario s(reliability::three_motors(1000));
  s.rig().bus.set_wire_faults(sim::WireFaults{0.01, 0.01, 0.01, 0, 0});
  std::size_t reads = 0;
  std::size_t reads_ok = 0;
  for (int round = 0; round < 100; ++round) {
    s.drive(200 * kMs);
    core::AdminRequest read;
    read.op = AdminOp::read_param;
    read.motor = static_cast<std::uint8_t>(round % 3);
    read.param = protocol::param_index::limit_spd;
    ++reads;
    const auto answer = s.request(read);
    reads_ok += answer && answer->status == AdminStatus::ok ? 1U : 0U;
  }
  s.settle();
  const auto wire = s.rig().bus.stats();
  const auto lost = s.losses({});
  std::uint64_t missed = 0;
  for (std::size_t m = 0; m < 3; ++m) {
    missed += s.rig().status(m).missed_replies;
  }
  reliability::report(
      "1 % wire faults",
      fmt::format("{} frames dropped, {} corrupted, {} doubled of {} on the wire; {} replies missed, "
                  "{} of {} parameter reads answered (retried as needed)",
                  wire.dropped, wire.corrupted, wire.duplicated, wire.frames_on_wire, missed, reads_ok, reads),
      lost);
  CHECK(wire.dropped > 0);
  CHECK(wire.corrupted > 0);
  CHECK(wire.duplicated > 0);
  reliability::require_nothing_lost(lost);
  CHECK(reads_ok == reads);
  CHECK(missed <= wire.dropped + wire.corrupted);
}

TEST_CASE("bus-off for 100 ms mid-motion: the schedule goes on, every motor returns disabled and configured") {
  Scenario s(reliability::three_motors());
  s.drive(100 * kMs);
  const std::uint64_t sent_before = s.stats().frames_sent;
  s.rig().bus.post([](sim::SimBus& b, std::int64_t) { b.bus_off(100 * kMs); });
  s.drive(300 * kMs);
  s.settle();
  const auto lost = s.losses({0, 1, 2});
  reliability::report(
      "bus-off", fmt::format("100 ms bus-off; {} frames lost on the wire", s.rig().bus.stats().lost_in_bus_off), lost);
  reliability::require_nothing_lost(lost);
  // Three motors at 500 Hz for 310 ms: every slot had its frame, bus-off or not.
  CHECK(s.stats().frames_sent - sent_before >= 3 * 155 - 3);
  CHECK(s.stats().bus_state == can::BusState::error_active);
  for (std::size_t m = 0; m < 3; ++m) {
    CHECK(saw(s.rig().events, static_cast<std::uint8_t>(m), Lifecycle::offline));
    CHECK(s.rig().status(m).lifecycle == Lifecycle::disabled);
    CHECK(s.rig().status(m).configured);
  }
}

TEST_CASE("a transmit queue refusing frames for 30 ms: nothing blocks, each refusal is counted, nothing is lost") {
  rig::Rig base(reliability::three_motors());
  std::unique_ptr<can::Port> inner = std::move(base.port);
  base.port = std::make_unique<ChokingPort>(*inner);
  auto& port = static_cast<ChokingPort&>(*base.port);
  base.restart_loop();
  REQUIRE(base.ready());
  for (std::uint8_t m = 0; m < 3; ++m) {
    REQUIRE(base.simple(AdminOp::enable, m)->status == AdminStatus::ok);
  }
  base.events.clear();
  std::uint64_t sequence = 0;
  const auto stream = [&](std::int64_t ns) {
    for (std::int64_t t = 0; t < ns; t += kMs) {
      for (std::size_t m = 0; m < 3; ++m) {
        base.setpoint(m, rig::mit(0.2F, 20.0F, 1.0F, ++sequence));
      }
      base.run(kMs);
    }
  };
  stream(50 * kMs);
  port.choked = true;
  stream(30 * kMs);
  port.choked = false;
  stream(50 * kMs);
  base.run(10 * kMs);
  const core::BusLoopStats stats = base.snapshot().stats;
  std::cout << "full transmit queue\n  injected: queue_full on every send for 30 ms (" << port.refused
            << " frames refused)\n  counted by the loop: " << stats.send_queue_full << "; lost: " << stats.overruns
            << " slots, " << base.events.size() << " state changes\n";
  CHECK(port.refused >= 3 * 15 - 3);
  CHECK(stats.send_queue_full == port.refused);
  CHECK(stats.overruns == 0);
  CHECK(base.events.empty());  // 30 ms is a hiccup, not an outage: nobody went offline
  for (std::size_t m = 0; m < 3; ++m) {
    CHECK(base.status(m).lifecycle == Lifecycle::enabled);
    CHECK(base.status(m).applied_sequence >= sequence - 2);  // the newest setpoints went out again
  }
}

TEST_CASE("a soak at 80 % bus load loses no frame (ROBSTRIDE_SOAK_SECONDS of bus time, default 10)") {
  const char* env = std::getenv("ROBSTRIDE_SOAK_SECONDS");  // NOLINT(concurrency-mt-unsafe): read before any thread
  const int seconds = env != nullptr ? std::max(1, std::atoi(env)) : 10;
  std::vector<core::MotorSettings> motors;
  for (std::uint8_t id = 1; id <= 5; ++id) {
    motors.push_back(rig::motor(fmt::format("m{}", id), id, protocol::Model::rs00, 500));
  }
  Scenario s(motors);
  double max_load = 0;
  for (int second = 0; second < seconds; ++second) {
    s.drive(1000 * kMs);
    max_load = std::max(max_load, s.stats().bus_load);
  }
  s.settle();
  const auto lost = s.losses({});
  std::uint64_t missed = 0;
  for (std::size_t m = 0; m < motors.size(); ++m) {
    missed += s.rig().status(m).missed_replies;
  }
  reliability::report("soak",
                      fmt::format("{} s of bus time, 5 motors at 500 Hz, bus load up to {:.1f} %; {} replies missed",
                                  seconds, 100 * max_load, missed),
                      lost);
  reliability::require_nothing_lost(lost);
  CHECK(missed == 0);
  CHECK(max_load > 0.6);
}
