// SPDX-License-Identifier: Apache-2.0
// dds.state_rate_hz's token bucket, on a clock of the test's own: a cap, never a grid, and
// credit spent once without a cycle is caught up.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>

#include "robstride/dds/state_rate_cap.hpp"

using robstride::dds::StateRateCap;

namespace {

constexpr std::int64_t kPeriodNs = 2'000'000;  // 500 Hz
constexpr std::int64_t kStartNs = 1'000'000'000;

// The publisher's part: a cycle that completed at `cycle_ns` goes out at once if the cap allows,
// else at the cap's due time. Returns when it went out.
std::int64_t publish_cycle(StateRateCap& cap, std::int64_t cycle_ns) {
  cap.accrue(cycle_ns);
  std::int64_t at = cycle_ns;
  if (!cap.allows()) {
    at = cap.due_ns();
    cap.accrue(at);
  }
  REQUIRE(cap.allows());
  cap.spend();
  return at;
}

}  // namespace

TEST_CASE("the state cap lets two samples through at once, then one a period") {
  StateRateCap cap(kPeriodNs);
  cap.accrue(kStartNs);
  REQUIRE(cap.allows());
  cap.spend();
  REQUIRE(cap.allows());
  cap.spend();
  CHECK_FALSE(cap.allows());
  CHECK(cap.due_ns() > kStartNs);
  CHECK(cap.due_ns() <= kStartNs + kPeriodNs);
}

TEST_CASE("the state cap's due time is the first nanosecond its credit allows a sample") {
  for (const std::int64_t period : {std::int64_t{1}, std::int64_t{7}, std::int64_t{20}, std::int64_t{21},
                                    std::int64_t{997}, std::int64_t{1'000'000}, kPeriodNs}) {
    for (std::int64_t spent_at = 0; spent_at < 50; ++spent_at) {
      StateRateCap cap(period);
      cap.accrue(kStartNs);
      cap.spend();
      cap.spend();
      cap.accrue(kStartNs + spent_at * period / 50);  // part of a period's credit back
      if (cap.allows()) {
        continue;
      }
      const std::int64_t due = cap.due_ns();
      StateRateCap early = cap;
      early.accrue(due - 1);
      CHECK_FALSE(early.allows());
      cap.accrue(due);
      CHECK(cap.allows());
    }
  }
}

TEST_CASE("credit spent once without a cycle is caught up, not a delay of every later cycle") {
  // Cycles come exactly at the cap (a grouped bus at its motors' rate, the default cap).
  StateRateCap cap(kPeriodNs);
  std::int64_t cycle = kStartNs;
  for (int i = 0; i < 50; ++i, cycle += kPeriodNs) {
    REQUIRE(publish_cycle(cap, cycle) == cycle);
  }
  // Two samples without a cycle: a flush, the burst after a host stall.
  cap.accrue(cycle - kPeriodNs / 2);
  cap.spend();
  cap.spend();
  const std::int64_t first_delay = publish_cycle(cap, cycle) - cycle;
  CHECK(first_delay > kPeriodNs / 4);
  int delayed = 0;
  for (int i = 0; i < 10 * StateRateCap::kCatchUp; ++i) {
    cycle += kPeriodNs;
    const std::int64_t delay = publish_cycle(cap, cycle) - cycle;
    CHECK(delay <= first_delay);
    delayed += delay > 0 ? 1 : 0;
  }
  // Each period catches up 1/kCatchUp of one.
  CHECK(delayed <= 2 * StateRateCap::kCatchUp);
  cycle += kPeriodNs;
  CHECK(publish_cycle(cap, cycle) == cycle);
}

TEST_CASE("cycles faster than the cap go out at most 5 % above it") {
  StateRateCap cap(kPeriodNs);
  constexpr int kPeriods = 1000;
  int published = 0;
  std::int64_t ready_at = kStartNs;  // a cycle is always pending; it goes out once allowed
  const std::int64_t end = kStartNs + kPeriods * kPeriodNs;
  while (ready_at < end) {
    ready_at = publish_cycle(cap, ready_at);
    ++published;
    ready_at += kPeriodNs / 4;  // the next cycle completes a quarter period later
  }
  CHECK(published >= kPeriods);
  CHECK(published <= kPeriods + kPeriods / StateRateCap::kCatchUp + 2);
}
