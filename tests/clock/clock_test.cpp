// SPDX-License-Identifier: Apache-2.0
#include "robstride/clock/clock.hpp"

#include <catch2/catch.hpp>
#include <thread>

using robstride::ManualClock;
using robstride::MonotonicClock;

TEST_CASE("a manual clock moves only when told, and every thread sees where it is") {
  ManualClock clock(1'000);
  CHECK(clock.now_ns() == 1'000);
  CHECK(clock.now_ns() == 1'000);
  clock.advance(250);
  CHECK(clock.now_ns() == 1'250);
  clock.set(7);
  CHECK(clock.now_ns() == 7);
  std::int64_t seen = 0;
  std::thread reader([&] { seen = clock.now_ns(); });
  reader.join();
  CHECK(seen == 7);
}

TEST_CASE("the monotonic clock never goes back") {
  const MonotonicClock clock;
  std::int64_t previous = clock.now_ns();
  CHECK(previous > 0);
  for (int i = 0; i < 10'000; ++i) {
    const std::int64_t now = clock.now_ns();
    REQUIRE(now >= previous);
    previous = now;
  }
}

TEST_CASE("sleep_until_ns returns no earlier than its deadline, and at once for a past one") {
  const MonotonicClock clock;
  const std::int64_t deadline = clock.now_ns() + 2'000'000;
  robstride::sleep_until_ns(deadline);
  CHECK(clock.now_ns() >= deadline);
  const std::int64_t before = clock.now_ns();
  robstride::sleep_until_ns(before - 1'000'000'000);  // a second ago: must not wait for anything
  CHECK(clock.now_ns() >= before);
}

TEST_CASE("the wall clock is the calendar's, not the monotonic clock's") {
  // 2020-01-01 in nanoseconds since the epoch: any real wall clock is past it.
  constexpr std::int64_t kYear2020Ns = 1'577'836'800'000'000'000;
  CHECK(robstride::wall_clock_ns() > kYear2020Ns);
}
