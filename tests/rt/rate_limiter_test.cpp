// SPDX-License-Identifier: Apache-2.0
#include "robstride/rt/rate_limiter.hpp"

#include <catch2/catch.hpp>

using robstride::rt::RateLimiter;

TEST_CASE("a rate limiter passes its burst, then counts what it holds back for the next that passes") {
  RateLimiter limiter(10.0, 3.0);  // 10 a second, 3 at once
  std::uint64_t held_back = 99;
  const std::int64_t t0 = 1'000'000'000;
  CHECK(limiter.allow(t0, held_back));
  CHECK(held_back == 0);
  CHECK(limiter.allow(t0, held_back));
  CHECK(limiter.allow(t0, held_back));
  CHECK_FALSE(limiter.allow(t0, held_back));
  CHECK_FALSE(limiter.allow(t0, held_back));
  // 100 ms later one token has come back: it passes and reports the two held back.
  CHECK(limiter.allow(t0 + 100'000'000, held_back));
  CHECK(held_back == 2);
  CHECK_FALSE(limiter.allow(t0 + 100'000'000, held_back));
}

TEST_CASE("a rate limiter's tokens never pile up beyond its burst") {
  RateLimiter limiter(10.0, 2.0);
  std::uint64_t held_back = 0;
  const std::int64_t t0 = 5'000'000'000;
  CHECK(limiter.allow(t0, held_back));
  const std::int64_t much_later = t0 + 3'600'000'000'000;  // an hour of quiet
  int passed = 0;
  while (limiter.allow(much_later, held_back)) {
    ++passed;
  }
  CHECK(passed == 2);
}
