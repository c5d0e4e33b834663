// SPDX-License-Identifier: Apache-2.0
// The simulated wire: frame timing, arbitration, bounded queues, injected faults.
#include <catch2/catch.hpp>

#include <poll.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "robstride/can/frame_bits.hpp"
#include "sim_harness.hpp"

using namespace sim_test;
using rp::Model;

namespace {

rp::CanFrame encoded(const rp::Message& m) { return rp::encode(m, rp::manual_ranges(Model::rs00)).value(); }

}  // namespace

TEST_CASE("a request and its reply take their frame times plus the reply latency") {
  Harness h;
  rs::MotorConfig config = rs::default_motor_config(Model::rs00, 1);
  config.quirks.announce_at_boot = false;
  h.add(config);
  const std::int64_t start = h.bus().now_ns();
  const rp::CanFrame ping = encoded(rp::GetDeviceId{kHost, 1});
  h.send_frame(ping);
  const auto frames = h.run(5 * kMs);
  REQUIRE(frames.size() == 1);
  const std::int64_t expected = start + robstride::can::frame_duration_ns(ping, 1'000'000) +
                                config.quirks.reply_latency_ns +
                                robstride::can::frame_duration_ns(frames[0].frame, 1'000'000);
  CHECK(frames[0].monotonic_ns == expected);
}

TEST_CASE("the bitrate sets the frame time") {
  rs::SimBusConfig slow;
  slow.bitrate = 125'000;
  Harness h(slow);
  rs::MotorConfig config = rs::default_motor_config(Model::rs00, 1);
  config.quirks.announce_at_boot = false;
  config.quirks.reply_latency_ns = 0;
  h.add(config);
  const std::int64_t start = h.bus().now_ns();
  const rp::CanFrame ping = encoded(rp::GetDeviceId{kHost, 1});
  h.send_frame(ping);
  const auto frames = h.run(10 * kMs);
  REQUIRE(frames.size() == 1);
  CHECK(frames[0].monotonic_ns - start ==
        robstride::can::frame_duration_ns(ping, 125'000) + robstride::can::frame_duration_ns(frames[0].frame, 125'000));
}

TEST_CASE("when frames are pending together the lowest id wins arbitration") {
  Harness h;
  auto high = h.bus().connect("high");
  auto low = h.bus().connect("low");
  robstride::can::Port& sniffer = h.port();
  // Sent in the opposite order of their priority, from two nodes at once.
  rp::CanFrame a = encoded(rp::GetDeviceId{kHost, 0x50});
  rp::CanFrame b = encoded(rp::GetDeviceId{kHost, 0x10});
  rp::CanFrame standard;
  standard.extended = false;
  standard.id = 0x7FF;
  REQUIRE(high->send(a) == robstride::can::SendStatus::sent);
  REQUIRE(high->send(standard) == robstride::can::SendStatus::sent);
  REQUIRE(low->send(b) == robstride::can::SendStatus::sent);
  static_cast<void>(sniffer);
  const auto frames = h.run(5 * kMs);
  REQUIRE(frames.size() == 3);
  CHECK(frames[0].frame.id == b.id);  // 0x0000FD10 beats 0x0000FD50
  CHECK(frames[1].frame.id == a.id);  // then the high node's queue, in order
  CHECK(frames[2].frame.id == 0x7FF);
  CHECK(frames[0].monotonic_ns < frames[1].monotonic_ns);
}

TEST_CASE("a standard id beats an extended id with the same base id") {
  Harness h;
  auto one = h.bus().connect("one");
  auto two = h.bus().connect("two");
  static_cast<void>(h.port());
  rp::CanFrame extended;
  extended.id = 0x123U << 18;
  rp::CanFrame standard;
  standard.extended = false;
  standard.id = 0x123;
  REQUIRE(one->send(extended) == robstride::can::SendStatus::sent);
  REQUIRE(two->send(standard) == robstride::can::SendStatus::sent);
  const auto frames = h.run(5 * kMs);
  REQUIRE(frames.size() == 2);
  CHECK_FALSE(frames[0].frame.extended);
}

TEST_CASE("a node's transmit queue is bounded and overflow is counted") {
  rs::SimBusConfig config;
  config.tx_queue_frames = 8;
  Harness h(config);
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  for (int i = 0; i < 20; ++i) {
    h.send(rp::GetDeviceId{kHost, 1});
  }
  const auto replies = h.replies(50 * kMs);
  CHECK(h.bus().stats().tx_overflow == 12);
  CHECK(replies.size() == 8);
}

TEST_CASE("bus load: the wire is busy for the sum of the frame times") {
  Harness h;
  rs::MotorConfig config = rs::default_motor_config(Model::rs00, 1);
  config.quirks.announce_at_boot = false;
  h.add(config);
  std::int64_t expected = 0;
  for (int i = 0; i < 10; ++i) {
    const rp::CanFrame ping = encoded(rp::GetDeviceId{kHost, 1});
    h.send_frame(ping);
    for (const auto& f : h.run(2 * kMs)) {
      expected += robstride::can::frame_duration_ns(f.frame, 1'000'000);
    }
    expected += robstride::can::frame_duration_ns(ping, 1'000'000);
  }
  CHECK(h.bus().stats().busy_ns == expected);
  CHECK(h.bus().stats().frames_on_wire == 20);
}

TEST_CASE("injected wire faults: drop, duplicate, corrupt, delay") {
  SECTION("drop") {
    Harness h;
    h.add(Model::rs00, 1);
    h.run(1 * kMs);
    h.bus().set_wire_faults(rs::WireFaults{1.0, 0, 0, 0, 0});
    h.send(rp::GetDeviceId{kHost, 1});
    CHECK(h.run(5 * kMs).empty());
    CHECK(h.bus().stats().dropped == 1);
  }
  SECTION("duplicate") {
    Harness h;
    h.add(Model::rs00, 1);
    h.run(1 * kMs);
    h.bus().set_wire_faults(rs::WireFaults{0, 0, 1.0, 0, 0});
    h.send(rp::GetDeviceId{kHost, 1});
    // The ping arrives twice, so the motor answers twice, and each answer arrives twice.
    CHECK(h.replies_of<rp::DeviceIdReply>(5 * kMs).size() == 4);
  }
  SECTION("corrupt") {
    Harness h;
    h.add(Model::rs00, 1);
    h.run(1 * kMs);
    h.bus().set_wire_faults(rs::WireFaults{0, 1.0, 0, 0, 0});
    const rp::CanFrame frame = encoded(rp::ParamRead{kHost, 1, 0x701E});
    h.send_frame(frame);
    h.run(5 * kMs);
    CHECK(h.bus().stats().corrupted >= 1);
  }
  SECTION("delay") {
    Harness h;
    rs::MotorConfig config = rs::default_motor_config(Model::rs00, 1);
    config.quirks.announce_at_boot = false;
    h.add(config);
    h.bus().set_wire_faults(rs::WireFaults{0, 0, 0, 1.0, 3 * kMs});
    const std::int64_t start = h.bus().now_ns();
    h.send(rp::GetDeviceId{kHost, 1});
    const auto frames = h.run(20 * kMs);
    REQUIRE(frames.size() == 1);
    CHECK(frames[0].monotonic_ns - start > 6 * kMs);
  }
}

TEST_CASE("one motor's wire faults touch only the frames it sends") {
  Harness h;
  h.add(Model::rs00, 1);
  h.add(Model::rs00, 2);
  h.run(1 * kMs);
  REQUIRE(h.bus().set_motor_wire_faults(2, rs::WireFaults{1.0, 0, 0, 0, 0}));
  CHECK_FALSE(h.bus().set_motor_wire_faults(9, rs::WireFaults{}));
  h.send(rp::GetDeviceId{kHost, 1});
  h.send(rp::GetDeviceId{kHost, 2});
  const auto replies = h.replies_of<rp::DeviceIdReply>(5 * kMs);
  REQUIRE(replies.size() == 1);
  CHECK(replies[0].motor_id == 1);
  CHECK(h.bus().stats().dropped == 1);
}

TEST_CASE("bus-off: frames are lost and the host sees bus_off, then restarted") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  h.bus().post([](rs::SimBus& bus, std::int64_t) { bus.bus_off(10 * kMs); });
  h.run(1 * kMs);
  h.send(rp::GetDeviceId{kHost, 1});
  CHECK(h.run(5 * kMs).empty());
  CHECK(h.bus().stats().lost_in_bus_off >= 1);
  CHECK(h.port().state() == robstride::can::BusState::bus_off);
  h.run(10 * kMs);
  std::array<robstride::can::BusEvent, 8> events{};
  const std::size_t n = h.port().take_events(events);
  REQUIRE(n >= 2);
  CHECK(h.port().state() == robstride::can::BusState::error_active);
  h.send(rp::GetDeviceId{kHost, 1});
  CHECK(h.replies_of<rp::DeviceIdReply>(5 * kMs).size() == 1);
}

TEST_CASE("scheduled commands inject faults at a given time") {
  Harness h;
  h.add(Model::rs00, 1);
  h.run(1 * kMs);
  const std::int64_t at = h.bus().now_ns() + 50 * kMs;
  h.bus().post([](rs::SimBus& bus, std::int64_t now) { bus.motor(1)->inject_fault(rs::InjectedFault::encoder, now); },
               at);
  CHECK(h.replies_of<rp::FaultReport>(40 * kMs).empty());
  CHECK(h.replies_of<rp::FaultReport>(20 * kMs).size() == 1);
}

TEST_CASE("in real time, a thread runs the bus against the monotonic clock") {
  robstride::MonotonicClock clock;
  rs::SimBus bus(rs::SimBusConfig{}, clock);
  bus.add_motor(rs::default_motor_config(Model::rs00, 1));
  auto port = bus.connect("host");
  bus.start();
  REQUIRE(port->send(encoded(rp::GetDeviceId{kHost, 1})) == robstride::can::SendStatus::sent);
  bool answered = false;
  std::array<robstride::can::ReceivedFrame, 8> got{};
  for (int i = 0; i < 100 && !answered; ++i) {
    pollfd p{port->wait_fd(), POLLIN, 0};
    poll(&p, 1, 50);
    const std::size_t n = port->receive(got);
    for (std::size_t k = 0; k < n; ++k) {
      const auto m = rp::decode_reply(got[k].frame, rp::model_spec(Model::rs00));
      answered = answered || (m.ok() && std::holds_alternative<rp::DeviceIdReply>(m.value()) &&
                              got[k].frame.id == 0x000001FE && bus.now_ns() > 0);
    }
  }
  bus.stop();
  CHECK(answered);
}

TEST_CASE("in real time, a frame sent after a quiet spell takes its whole frame time from its send") {
  robstride::MonotonicClock clock;
  rs::SimBus bus(rs::SimBusConfig{}, clock);
  std::atomic<std::int64_t> ended_ns{0};
  bus.set_frame_observer([&ended_ns](const rp::CanFrame&, std::int64_t end_ns) { ended_ns.store(end_ns); });
  auto port = bus.connect("host");
  bus.start();
  const rp::CanFrame probe = encoded(rp::GetDeviceId{kHost, 9});  // nobody at 9: nothing answers
  const std::int64_t frame_ns = robstride::can::frame_duration_ns(probe, 1'000'000);
  // Bounded only to end a failing run: a stuck bus thread fails here, not at ctest's timeout.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const auto spin_until = [&give_up](const auto& done) {
    while (!done()) {
      if (std::chrono::steady_clock::now() > give_up) {
        return false;
      }
      std::this_thread::yield();
    }
    return true;
  };
  for (int i = 0; i < 10; ++i) {
    // A quiet spell: the bus thread's last step is well behind the send below.
    const std::int64_t quiet_until = clock.now_ns() + 2 * kMs;
    REQUIRE(spin_until([&] { return bus.now_ns() >= quiet_until; }));
    ended_ns.store(0);
    const std::int64_t sent_ns = clock.now_ns();
    REQUIRE(port->send(probe) == robstride::can::SendStatus::sent);
    REQUIRE(spin_until([&] { return ended_ns.load() != 0; }));
    CAPTURE(i, sent_ns, ended_ns.load(), frame_ns);
    CHECK(ended_ns.load() >= sent_ns + frame_ns);
  }
  bus.stop();
}
