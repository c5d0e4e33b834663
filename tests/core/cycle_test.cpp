// SPDX-License-Identifier: Apache-2.0
#include <poll.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "robstride/can/forwarding_port.hpp"
#include "sim_rig.hpp"

using namespace robstride;

namespace {

// Whether the loop raised its cycle signal since the last call (and lowers it, as the publisher does).
bool cycle_completed(const core::BusOutbox& outbox) {
  pollfd fd{outbox.cycle_signal().fd(), POLLIN, 0};
  const bool raised = ::poll(&fd, 1, 0) == 1;
  outbox.cycle_signal().lower();
  return raised;
}

}  // namespace

TEST_CASE("a cycle completes once every motor sent to has answered, and its snapshot holds every reply") {
  rig::Rig r;
  REQUIRE(r.ready());
  cycle_completed(*r.outbox);
  int completions = 0;
  std::uint64_t last_replies = r.status(0).replies + r.status(1).replies;
  for (int i = 0; i < 2000; ++i) {  // 100 ms in 50 µs steps: 50 slots of each 500 Hz motor
    r.run(50'000);
    if (!cycle_completed(*r.outbox)) {
      continue;
    }
    ++completions;
    CHECK_FALSE(r.loop->channel(0).awaiting_reply());
    CHECK_FALSE(r.loop->channel(1).awaiting_reply());
    const core::BusSnapshot& s = r.snapshot();
    CHECK(s.motors[0].replies == r.status(0).replies);
    CHECK(s.motors[1].replies == r.status(1).replies);
    const std::uint64_t replies = s.motors[0].replies + s.motors[1].replies;
    CHECK(replies > last_replies);
    last_replies = replies;
  }
  // Every slot's replies came before the next slot: at least one completion per slot pair.
  CHECK(completions >= 50);
  CHECK(r.status(0).missed_replies == 0);
}

TEST_CASE("a silent motor does not hold the cycle: it completes at that motor's next slot, its reply missed") {
  rig::Rig r;
  REQUIRE(r.ready());
  r.bus.motor(2)->set_silent(true);
  cycle_completed(*r.outbox);
  int completions = 0;
  for (int i = 0; i < 2000; ++i) {
    r.run(50'000);
    completions += cycle_completed(*r.outbox) ? 1 : 0;
  }
  CHECK(completions >= 40);
  CHECK(r.status(1).missed_replies > 0);
  CHECK(r.status(0).missed_replies == 0);
}

TEST_CASE("on a spread bus whose round trip outlasts its slot spacing, each reply completes a cycle at once") {
  // Two motors at 1 kHz, spread 500 µs apart; a command, the motor's 250 µs and its reply take
  // about 530 µs, so the other motor's slot always comes before the reply.
  rig::Rig r({rig::motor("hip", 1, protocol::Model::rs00, 1000), rig::motor("knee", 2, protocol::Model::rs03, 1000)});
  REQUIRE(r.ready());
  cycle_completed(*r.outbox);
  int completions = 0;
  std::int64_t oldest_newest_reply = 0;  // the largest age, at a completion, of the newest reply
  for (int i = 0; i < 4000; ++i) {       // 200 ms in 50 µs steps: 400 slots
    r.run(50'000);
    if (!cycle_completed(*r.outbox)) {
      continue;
    }
    ++completions;
    const core::BusSnapshot& s = r.snapshot();
    const std::int64_t newest = std::max(s.motors[0].feedback_ns, s.motors[1].feedback_ns);
    oldest_newest_reply = std::max(oldest_newest_reply, r.now - newest);
  }
  CHECK(completions >= 390);
  CHECK(oldest_newest_reply <= 100'000);  // two 50 µs steps: the reply's own and the next
  CHECK(r.status(0).missed_replies == 0);
  CHECK(r.status(1).missed_replies == 0);
}

namespace {

// Whether `fd` is readable now.
bool readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) == 1;
}

// `count` rs-00 motors at ids 1.., each at `rate_hz`.
std::vector<core::MotorSettings> rs00_motors(std::uint8_t count, double rate_hz) {
  std::vector<core::MotorSettings> motors;
  for (std::uint8_t id = 1; id <= count; ++id) {
    motors.push_back(rig::motor("m" + std::to_string(id), id, protocol::Model::rs00, rate_hz));
  }
  return motors;
}

}  // namespace

TEST_CASE("grouped: a tick's replies are taken in one step once their round trip is learned") {
  rig::Rig r(rs00_motors(8, 250));
  r.settings.schedule = core::SchedulePlan::grouped;
  r.restart_loop();
  REQUIRE(r.ready());
  cycle_completed(*r.outbox);
  // Steps as the bus thread waits: until the step's deadline, woken by the wake signal, and by
  // the port unless the loop holds its replies to be taken together until then.
  constexpr std::int64_t kTickNs = 4'000'000;
  constexpr int kTicks = 250;
  std::int64_t wake_at = r.now;
  bool watch_port = true;
  int steps = 0;
  int completions = 0;
  const std::int64_t end = r.now + kTicks * kTickNs;
  while (r.now < end) {
    r.now += 10'000;
    r.bus.run_until(r.now);
    if (r.now < wake_at && !(watch_port && readable(r.port->wait_fd())) && !readable(r.loop->wake_signal().fd())) {
      continue;
    }
    const std::int64_t next = r.step();
    ++steps;
    completions += cycle_completed(*r.outbox) ? 1 : 0;
    const std::int64_t gather = r.loop->gather_until_ns();
    watch_port = gather <= r.now;
    wake_at = watch_port ? next : std::min(next, gather);
  }
  CHECK(completions >= kTicks - 1);
  // Woken for each of 8 replies, about 9 steps a tick; gathered, the tick's slot and its replies'.
  CHECK(steps <= kTicks * 5 / 2);
  for (std::size_t m = 0; m < r.loop->motor_count(); ++m) {
    CHECK(r.status(m).missed_replies == 0);
  }
}

namespace {

// Counts how the loop hands frames to the port: one at a time, or as a step's batch.
class CountingPort final : public can::ForwardingPort {
 public:
  using ForwardingPort::ForwardingPort;
  can::SendStatus send(const protocol::CanFrame& frame) noexcept override {
    ++single_sends;
    return inner().send(frame);
  }
  void send_batch(std::span<const protocol::CanFrame> frames, std::span<can::SendStatus> statuses) noexcept override {
    ++batches_by_size[std::min(frames.size(), batches_by_size.size() - 1)];
    inner().send_batch(frames, statuses);
  }

  int single_sends = 0;
  std::array<int, 8> batches_by_size{};
};

}  // namespace

TEST_CASE("grouped: a tick's slot frames go to the port in one call") {
  rig::Rig r(rs00_motors(4, 500));
  r.settings.schedule = core::SchedulePlan::grouped;
  auto counting = std::make_unique<CountingPort>(std::move(r.port));
  CountingPort& port = *counting;
  r.port = std::move(counting);
  r.restart_loop();
  REQUIRE(r.ready());
  port.single_sends = 0;  // from here on: the ticks alone
  port.batches_by_size = {};
  r.run(100 * rig::kMs);  // 50 ticks
  CHECK(port.batches_by_size[4] >= 49);
  CHECK(port.single_sends == 0);  // no admin operation runs: every frame is a slot's
  for (std::size_t m = 0; m < r.loop->motor_count(); ++m) {
    CHECK(r.status(m).missed_replies == 0);
  }
}
