// SPDX-License-Identifier: Apache-2.0
// Wrong tokens cost time per address and in all: reconnecting buys no guesses, and nothing a
// guesser does makes the throttle forget or grow without bound.
#include <catch2/catch.hpp>

#include <string>

#include "auth_throttle.hpp"

using robstride_web::AuthThrottle;
using std::chrono::seconds;

namespace {

AuthThrottle::Clock::time_point at(int s) { return AuthThrottle::Clock::time_point(seconds(s)); }

}  // namespace

TEST_CASE("an address gets its free wrong tokens, then waits twice as long each time") {
  AuthThrottle throttle;
  for (int i = 0; i < AuthThrottle::kFreeFailures; ++i) {
    CHECK_FALSE(throttle.wait_for("10.0.0.9", at(100)));
    CHECK(throttle.failed("10.0.0.9", at(100)) == seconds(0));
  }
  CHECK(throttle.failed("10.0.0.9", at(100)) == seconds(1));
  CHECK(throttle.wait_for("10.0.0.9", at(100)) == seconds(1));
  CHECK_FALSE(throttle.wait_for("10.0.0.9", at(101)));
  CHECK(throttle.failed("10.0.0.9", at(101)) == seconds(2));
  CHECK(throttle.failed("10.0.0.9", at(103)) == seconds(4));
  CHECK_FALSE(throttle.wait_for("10.0.0.10", at(103)));  // another address is not held for it
}

TEST_CASE("the wait stops growing at the most, and the right token clears the address") {
  AuthThrottle throttle;
  seconds wait{0};
  for (int i = 0; i < 40; ++i) {
    wait = throttle.failed("10.0.0.9", at(i * 1000));
  }
  CHECK(wait == AuthThrottle::kMaxWait);
  throttle.succeeded("10.0.0.9");
  CHECK_FALSE(throttle.wait_for("10.0.0.9", at(40 * 1000)));
}

TEST_CASE("past the wrong tokens a minute allows in all, every address waits for the minute") {
  AuthThrottle throttle;
  for (int i = 0; i < AuthThrottle::kFailuresPerMinute; ++i) {
    throttle.failed("10.1." + std::to_string(i / 250) + "." + std::to_string(i % 250), at(10));
  }
  const auto wait = throttle.wait_for("192.168.0.2", at(20));
  REQUIRE(wait);
  CHECK(*wait == seconds(50));
  CHECK_FALSE(throttle.wait_for("192.168.0.2", at(70)));
}

TEST_CASE("a guesser from many addresses leaves at most kMaxAddresses remembered, the newest kept") {
  AuthThrottle throttle;
  const std::size_t many = AuthThrottle::kMaxAddresses + 10;
  for (std::size_t i = 0; i < many; ++i) {
    for (int k = 0; k <= AuthThrottle::kFreeFailures; ++k) {
      throttle.failed("addr" + std::to_string(i), at(static_cast<int>(i) * 400 + k));
    }
  }
  // The newest is still held; the first, forgotten, is not (it was the least recent).
  const int last = static_cast<int>(many - 1) * 400 + AuthThrottle::kFreeFailures;
  CHECK(throttle.wait_for("addr" + std::to_string(many - 1), at(last)));
  CHECK_FALSE(throttle.wait_for("addr0", at(last)));
}
