// SPDX-License-Identifier: Apache-2.0
#include <poll.h>

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <optional>
#include <thread>

#include "robstride/clock/clock.hpp"
#include "robstride/core/bus_loop.hpp"
#include "robstride/core/bus_thread.hpp"
#include "robstride/core/limits.hpp"
#include "robstride/sim/sim_bus.hpp"
#include "sim_rig.hpp"

using namespace robstride;

namespace {

// One simulated motor on a bus thread, in real time.
struct LiveBus {
  explicit LiveBus(double rate_hz) : bus(sim::SimBusConfig{}, clock) {
    settings.name = "live";
    const core::MotorSettings m = rig::motor("m1", 1, protocol::Model::rs00, rate_hz);
    settings.motors.push_back(m);
    bus.add_motor(sim::default_motor_config(m.spec.model, m.id));
    port = bus.connect("robstrided");
    other_node = bus.connect("other-node");
    bus.start();
    loop = std::make_unique<core::BusLoop>(settings, *port, clock.now_ns());
    inbox.emplace(loop->take_inbox());
    outbox.emplace(loop->take_outbox());
    thread = std::make_unique<core::BusThread>(*loop);
    thread->start(core::RealtimeSettings{});
  }
  LiveBus(const LiveBus&) = delete;
  LiveBus& operator=(const LiveBus&) = delete;
  LiveBus(LiveBus&&) = delete;
  LiveBus& operator=(LiveBus&&) = delete;
  ~LiveBus() {
    thread->request_shutdown();
    thread->join();
    bus.stop();
  }

  // The newest snapshot once `ready` holds for it (polled; the bound only ends a failing run).
  template <typename Ready>
  core::BusSnapshot wait_for(Ready ready) {
    for (int i = 0; i < 60'000; ++i) {
      outbox->take_snapshot();
      if (const core::BusSnapshot& s = outbox->snapshot(); ready(s)) {
        return s;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    FAIL("the bus never reached the awaited state");
    return outbox->snapshot();
  }

  MonotonicClock clock;
  sim::SimBus bus;
  core::BusSettings settings;
  std::unique_ptr<can::Port> port;
  std::unique_ptr<can::Port> other_node;  // another node on the bus, for tests that flood it
  std::unique_ptr<core::BusLoop> loop;
  std::unique_ptr<core::BusThread> thread;
  std::optional<core::BusInbox> inbox;
  std::optional<core::BusOutbox> outbox;
};

}  // namespace

TEST_CASE("the bus thread takes each reply when it arrives, not at the motor's next slot") {
  LiveBus live(10.0);
  // Past start-up configuration: from here each slot sends one frame and gets one reply.
  const core::BusSnapshot first = live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].replies >= 10; });
  const core::BusSnapshot later = live.wait_for(
      [&first](const core::BusSnapshot& s) { return s.stats.frames_sent >= first.stats.frames_sent + 10; });
  const std::uint64_t frames = later.stats.frames_sent - first.stats.frames_sent;
  const std::uint64_t steps = later.stats.steps - first.stats.steps;
  // Waking only for slots, it would step once per frame; woken by each reply too, about twice.
  CHECK(steps >= frames + frames / 2);
}

TEST_CASE("an e-stop and a request raise the bus thread's wake signal, and its wait lowers it") {
  const auto raised = [](const core::BusLoop& loop) {
    pollfd fd{loop.wake_signal().fd(), POLLIN, 0};
    return ::poll(&fd, 1, 0) == 1;
  };
  LiveBus live(10.0);
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].configured; });
  live.loop->request_estop(true);
  // The wait that saw the raise lowered it before the step that applied the e-stop: a signal left
  // raised would keep every later wait from sleeping.
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].lifecycle == core::Lifecycle::estop; });
  CHECK_FALSE(raised(*live.loop));
  core::AdminRequest read;
  read.op = core::AdminOp::read_param;
  read.param = 0x7019;
  read.tag = 7;
  REQUIRE(live.inbox->submit(read));
  core::AdminResult result;
  for (int i = 0; i < 60'000 && !(live.outbox->take_result(result) && result.tag == 7 &&
                                  result.status != core::AdminStatus::progress);
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(result.tag == 7);
  CHECK_FALSE(raised(*live.loop));
}

namespace {

// Silences the simulated motor on the sim's own thread, and returns once it is silent.
void silence(LiveBus& live) {
  std::promise<void> done;
  live.bus.post([&done](sim::SimBus& bus, std::int64_t) {
    bus.motor(1)->set_silent(true);
    done.set_value();
  });
  done.get_future().wait();
}

}  // namespace

TEST_CASE("shutdown: a motor offline when the stop begins is reported offline, not as a failed stop") {
  LiveBus live(100.0);
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].configured; });
  silence(live);
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].lifecycle == core::Lifecycle::offline; });
  live.thread->request_shutdown();
  const core::ShutdownReport report = live.thread->join();
  CHECK(report.confirmed == 0);
  CHECK(report.offline == std::vector<std::string>{"m1"});
  CHECK(report.unconfirmed.empty());
}

TEST_CASE("shutdown: an online motor that does not answer the stop is reported unconfirmed") {
  LiveBus live(100.0);
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].configured; });
  silence(live);
  live.thread->request_shutdown();  // well within the 50 ms a motor needs to go offline
  const core::ShutdownReport report = live.thread->join();
  CHECK(report.confirmed == 0);
  CHECK(report.offline.empty());
  CHECK(report.unconfirmed == std::vector<std::string>{"m1"});
}

TEST_CASE("shutdown: an answering motor confirms its stop") {
  LiveBus live(100.0);
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].configured; });
  live.thread->request_shutdown();
  const core::ShutdownReport report = live.thread->join();
  CHECK(report.confirmed == 1);
  CHECK(report.offline.empty());
  CHECK(report.unconfirmed.empty());
}

TEST_CASE("a flood from ids no motor has wakes the bus thread a few times per slot, not once per frame") {
  LiveBus live(100.0);
  live.wait_for([](const core::BusSnapshot& s) { return s.motors[0].configured; });
  can::Port& flood = *live.other_node;
  std::atomic<bool> stop{false};
  std::thread flooder([&flood, &stop] {
    protocol::CanFrame frame;
    frame.id = 0x123;  // a standard frame: no RobStride motor's
    frame.extended = false;
    while (!stop.load()) {
      if (flood.send(frame) != can::SendStatus::sent) {
        std::this_thread::yield();
      }
    }
  });
  const core::BusSnapshot first =
      live.wait_for([](const core::BusSnapshot& s) { return s.stats.foreign_frames >= 100; });
  const core::BusSnapshot later = live.wait_for(
      [&first](const core::BusSnapshot& s) { return s.stats.foreign_frames >= first.stats.foreign_frames + 3000; });
  stop.store(true);
  flooder.join();
  const std::uint64_t slots = later.stats.frames_sent - first.stats.frames_sent;
  const std::uint64_t steps = later.stats.steps - first.stats.steps;
  CAPTURE(slots, steps, later.stats.foreign_frames - first.stats.foreign_frames);
  // Per slot: the slot itself, its reply, the flood's allowance, one more to notice it, and room for
  // other due times (read-backs, admin steps).
  CHECK(steps <= (slots + 1) * (core::BusThread::kIgnoredWakeupsPerSlot + 6));
}
