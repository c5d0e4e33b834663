// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <poll.h>
#include <sys/eventfd.h>

#include <thread>

#include "robstride/can/memory_bus.hpp"

using namespace robstride::can;
using robstride::ManualClock;
using robstride::protocol::CanFrame;

namespace {

CanFrame frame(std::uint32_t id, std::uint8_t first = 0) {
  CanFrame f;
  f.id = id;
  f.data[0] = first;
  return f;
}

bool readable(const Port& port) {
  pollfd p{port.wait_fd(), POLLIN, 0};
  return poll(&p, 1, 0) == 1;
}

}  // namespace

TEST_CASE("a frame reaches every other endpoint, stamped with the bus clock, and not its sender") {
  ManualClock clock(1000);
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("daemon");
  auto b = bus.attach("motors");
  auto c = bus.attach("sniffer");
  CHECK_FALSE(readable(*b));
  clock.advance(500);
  CHECK(a->send(frame(0x0300FD01)) == SendStatus::sent);
  std::array<ReceivedFrame, 4> got{};
  CHECK(readable(*b));
  REQUIRE(b->receive(got) == 1);
  CHECK(got[0].frame == frame(0x0300FD01));
  CHECK(got[0].monotonic_ns == 1500);
  CHECK(c->receive(got) == 1);
  CHECK(a->receive(got) == 0);
  CHECK_FALSE(readable(*b));
  CHECK(a->stats().frames_sent == 1);
  CHECK(b->stats().frames_received == 1);
}

TEST_CASE("frames arrive in order and a short receive span leaves the port readable") {
  ManualClock clock;
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("a");
  auto b = bus.attach("b");
  for (std::uint8_t i = 0; i < 10; ++i) {
    REQUIRE(a->send(frame(0x02000AFD, i)) == SendStatus::sent);
  }
  std::array<ReceivedFrame, 4> got{};
  std::vector<std::uint8_t> order;
  while (readable(*b)) {
    const std::size_t n = b->receive(got);
    for (std::size_t i = 0; i < n; ++i) {
      order.push_back(got[i].frame.data[0]);
    }
  }
  CHECK(order == std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
}

TEST_CASE("a batch reaches each peer in order with one wake-up, and says each frame's outcome") {
  ManualClock clock;
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("a");
  auto b = bus.attach("b");
  const std::array<CanFrame, 3> frames{frame(0x0100017F, 1), frame(0x0100027F, 2), frame(0x0100037F, 3)};
  std::array<SendStatus, 3> statuses{SendStatus::failed, SendStatus::failed, SendStatus::failed};
  a->send_batch(frames, statuses);
  CHECK(statuses == std::array<SendStatus, 3>{SendStatus::sent, SendStatus::sent, SendStatus::sent});
  eventfd_t wakes = 0;
  REQUIRE(eventfd_read(b->wait_fd(), &wakes) == 0);
  CHECK(wakes == 1);  // sent one by one, the peer's wake-up counter would read 3
  std::array<ReceivedFrame, 8> got{};
  REQUIRE(b->receive(got) == 3);
  CHECK(got[0].frame.data[0] == 1);
  CHECK(got[2].frame.data[0] == 3);
  bus.set_down(true);
  a->send_batch(frames, statuses);
  CHECK(statuses[0] == SendStatus::bus_down);
  CHECK(statuses[2] == SendStatus::bus_down);
}

TEST_CASE("a peer that stops reading fills the queue: send says so without blocking and counts it") {
  ManualClock clock;
  MemoryBus bus("sim0", clock, 4);
  auto a = bus.attach("a");
  auto b = bus.attach("b");
  int sent = 0;
  int full = 0;
  for (int i = 0; i < 20; ++i) {
    (a->send(frame(0x1)) == SendStatus::sent ? sent : full)++;
  }
  CHECK(full > 0);
  CHECK(sent >= 4);
  CHECK(a->stats().tx_queue_full == static_cast<std::uint64_t>(full));
  std::array<ReceivedFrame, 64> got{};
  CHECK(b->receive(got) == static_cast<std::size_t>(sent));
  CHECK(a->send(frame(0x1)) == SendStatus::sent);
}

TEST_CASE("filters pass only matching frames") {
  ManualClock clock;
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("a");
  auto b = bus.attach("b");
  const std::array<CanFilter, 1> motor10{CanFilter{0x0A00, 0xFF00, true}};
  REQUIRE(b->set_filters(motor10));
  a->send(frame(0x02000BFD));
  a->send(frame(0x02000AFD));
  CanFrame standard = frame(0x0A00);
  standard.extended = false;
  a->send(standard);
  std::array<ReceivedFrame, 8> got{};
  REQUIRE(b->receive(got) == 1);
  CHECK(got[0].frame.id == 0x02000AFD);
}

TEST_CASE("taking the bus down fails sends and reports events, bringing it back restores traffic") {
  ManualClock clock;
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("a");
  auto b = bus.attach("b");
  bus.set_down(true);
  CHECK(a->state() == BusState::down);
  CHECK(a->send(frame(0x1)) == SendStatus::bus_down);
  std::array<BusEvent, 8> events{};
  REQUIRE(a->take_events(events) == 1);
  CHECK(events[0].kind == BusEventKind::interface_down);
  bus.set_down(false);
  CHECK(a->send(frame(0x1)) == SendStatus::sent);
  REQUIRE(b->take_events(events) == 2);
  CHECK(events[1].kind == BusEventKind::interface_up);
}

TEST_CASE("an injected bus-off changes the state every endpoint reports") {
  ManualClock clock;
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("a");
  bus.inject_event(BusEventKind::state_changed, static_cast<std::uint32_t>(BusState::bus_off));
  CHECK(readable(*a));
  std::array<BusEvent, 4> events{};
  REQUIRE(a->take_events(events) == 1);
  CHECK(a->state() == BusState::bus_off);
}

TEST_CASE("endpoints cannot be attached once traffic has started") {
  ManualClock clock;
  MemoryBus bus("sim0", clock);
  auto a = bus.attach("a");
  a->send(frame(0x1));
  CHECK_THROWS_WITH(bus.attach("late"), Catch::Contains("after traffic started"));
}

TEST_CASE("two threads exchange frames without losing one") {
  ManualClock clock;
  MemoryBus bus("sim0", clock, 256);
  auto a = bus.attach("a");
  auto b = bus.attach("b");
  constexpr int kFrames = 20000;
  std::thread producer([&a] {
    for (int i = 0; i < kFrames;) {
      if (a->send(frame(static_cast<std::uint32_t>(i))) == SendStatus::sent) {
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
  });
  int received = 0;
  std::uint32_t expected = 0;
  bool in_order = true;
  std::array<ReceivedFrame, 32> got{};
  while (received < kFrames) {
    pollfd p{b->wait_fd(), POLLIN, 1000};
    REQUIRE(poll(&p, 1, 1000) == 1);
    const std::size_t n = b->receive(got);
    for (std::size_t i = 0; i < n; ++i) {
      in_order = in_order && got[i].frame.id == expected++;
    }
    received += static_cast<int>(n);
  }
  producer.join();
  CHECK(received == kFrames);
  CHECK(in_order);
}
