// SPDX-License-Identifier: Apache-2.0
#include <poll.h>

#include <catch2/catch.hpp>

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
