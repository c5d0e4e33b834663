// SPDX-License-Identifier: Apache-2.0
// Feedback trust on its own: which positions a motor can have reached, and when jumps make a fault.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "robstride/core/feedback_trust.hpp"

using robstride::core::FeedbackTrust;
using Verdict = FeedbackTrust::Verdict;

namespace {

constexpr std::int64_t kMs = 1'000'000;
// An rs-03 at 500 Hz: 20 rad/s at most, positions wrap at ±4π.
FeedbackTrust rs03() { return {20.0, 4 * M_PI, 500.0}; }

struct Reply {
  float position;
  std::int64_t at_ns;
  Verdict expected;
};

// Replies in order; each is judged against the last trusted position.
void judge_all(FeedbackTrust& trust, const std::vector<Reply>& replies) {
  float last = 0;
  for (std::size_t i = 0; i < replies.size(); ++i) {
    CAPTURE(i, replies[i].position, replies[i].at_ns);
    const Verdict v = trust.judge(replies[i].position, last, replies[i].at_ns);
    CHECK(v == replies[i].expected);
    if (v == Verdict::trusted) {
      last = replies[i].position;
    }
  }
}

}  // namespace

TEST_CASE("feedback trust: a track of reachable positions, single jumps dropped, three in a row a fault") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    const char* what;
    std::vector<Reply> replies;
  };
  // Reach in 2 ms: 20 rad/s × (2 ms + two 2 ms periods) + 0.05 = 0.17 rad.
  const Case cases[] = {
      {"the first finite position starts the track, wherever it is", {{3.0F, 0, Verdict::trusted}}},
      {"a first position that is not a number is dropped",
       {{nan, 0, Verdict::dropped}, {1.0F, 2 * kMs, Verdict::trusted}}},
      {"a step within reach is trusted", {{0, 0, Verdict::trusted}, {0.16F, 2 * kMs, Verdict::trusted}}},
      {"a step beyond reach is dropped, and the track stays",
       {{0, 0, Verdict::trusted}, {0.5F, 2 * kMs, Verdict::dropped}, {0.1F, 4 * kMs, Verdict::trusted}}},
      {"reach grows with the time since the last trusted reply",
       {{0, 0, Verdict::trusted}, {0.5F, 2 * kMs, Verdict::dropped}, {0.5F, 20 * kMs, Verdict::trusted}}},
      {"a wrap from +4π to -4π is no jump", {{12.5F, 0, Verdict::trusted}, {-12.5F, 2 * kMs, Verdict::trusted}}},
      {"three jumps in a row are a fault, and the next position starts a new track",
       {{0, 0, Verdict::trusted},
        {2.0F, 2 * kMs, Verdict::dropped},
        {2.0F, 4 * kMs, Verdict::dropped},
        {2.0F, 6 * kMs, Verdict::fault},
        {2.0F, 8 * kMs, Verdict::trusted}}},
      {"a trusted reply between jumps resets the count",
       {{0, 0, Verdict::trusted},
        {2.0F, 2 * kMs, Verdict::dropped},
        {2.0F, 4 * kMs, Verdict::dropped},
        {0.0F, 6 * kMs, Verdict::trusted},
        {2.0F, 8 * kMs, Verdict::dropped},
        {2.0F, 10 * kMs, Verdict::dropped}}},
      {"not a number on a track is a jump", {{0, 0, Verdict::trusted}, {nan, 2 * kMs, Verdict::dropped}}},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.what) {
      FeedbackTrust trust = rs03();
      judge_all(trust, c.replies);
    }
  }
}

TEST_CASE("feedback trust: forget() starts a new track and a new count") {
  FeedbackTrust trust = rs03();
  REQUIRE(trust.judge(0, 0, 0) == Verdict::trusted);
  REQUIRE(trust.judge(3.0F, 0, 2 * kMs) == Verdict::dropped);
  REQUIRE(trust.judge(3.0F, 0, 4 * kMs) == Verdict::dropped);
  trust.forget();
  CHECK_FALSE(trust.trusted());
  // Two jumps before it do not count: a third bad reply after it is dropped, not a fault.
  CHECK(trust.judge(std::numeric_limits<float>::quiet_NaN(), 0, 5 * kMs) == Verdict::dropped);
  CHECK(trust.judge(3.0F, 0, 6 * kMs) == Verdict::trusted);  // the zero moved: 3 rad is the new track
  CHECK(trust.judge(9.0F, 3.0F, 8 * kMs) == Verdict::dropped);
  CHECK(trust.judge(9.0F, 3.0F, 10 * kMs) == Verdict::dropped);
  CHECK(trust.judge(9.0F, 3.0F, 12 * kMs) == Verdict::fault);
}

TEST_CASE(
    "feedback trust: after the daemon's own zero, replies in flight stay on the old track, the jump starts the new") {
  FeedbackTrust trust = rs03();
  REQUIRE(trust.judge(2.0F, 2.0F, 0) == Verdict::trusted);
  trust.expect_jump();
  CHECK(trust.judge(2.0F, 2.0F, 2 * kMs) == Verdict::trusted);  // sent before the zero, answered after
  CHECK(trust.judge(2.0F, 2.0F, 4 * kMs) == Verdict::trusted);
  CHECK(trust.judge(0.0F, 2.0F, 6 * kMs) == Verdict::trusted);  // the zero's own: the new track
  // Expected once: the next jump is judged as any other.
  CHECK(trust.judge(2.0F, 0.0F, 8 * kMs) == Verdict::dropped);
  CHECK(trust.judge(2.0F, 0.0F, 10 * kMs) == Verdict::dropped);
  CHECK(trust.judge(2.0F, 0.0F, 12 * kMs) == Verdict::fault);
}

TEST_CASE("feedback trust: an expected jump that never comes is not expected forever") {
  FeedbackTrust trust = rs03();
  REQUIRE(trust.judge(2.0F, 2.0F, 0) == Verdict::trusted);
  trust.expect_jump();
  std::int64_t t = 0;
  for (std::uint32_t i = 0; i < FeedbackTrust::kJumpWindowReplies; ++i) {
    t += 2 * kMs;
    REQUIRE(trust.judge(2.0F, 2.0F, t) == Verdict::trusted);
  }
  CHECK(trust.judge(7.0F, 2.0F, t + 2 * kMs) == Verdict::dropped);
}

TEST_CASE("feedback trust: a forged reply in a zero's window starts a track the real replies then fault") {
  FeedbackTrust trust = rs03();
  REQUIRE(trust.judge(2.0F, 2.0F, 0) == Verdict::trusted);
  trust.expect_jump();
  REQUIRE(trust.judge(9.0F, 2.0F, 1 * kMs) == Verdict::trusted);  // the forger's, taken as the zero's
  CHECK(trust.judge(0.0F, 9.0F, 2 * kMs) == Verdict::dropped);
  CHECK(trust.judge(0.0F, 9.0F, 4 * kMs) == Verdict::dropped);
  CHECK(trust.judge(0.0F, 9.0F, 6 * kMs) == Verdict::fault);
}
