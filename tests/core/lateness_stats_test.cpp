// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/core/lateness_stats.hpp"

using robstride::core::LatenessStats;

TEST_CASE("lateness percentiles are exact to 1 us, and the max stays exact beyond the buckets") {
  LatenessStats stats;
  for (std::int64_t us = 1; us <= 100; ++us) {
    stats.add(us * 1000 - 500);  // 0.5, 1.5, … 99.5 us
  }
  auto s = stats.summary();
  CHECK(s.count == 100);
  CHECK(s.min_ns == 500);
  CHECK(s.p50_ns == 50'000);
  CHECK(s.p99_ns == 99'000);
  CHECK(s.max_ns == 99'500);
  stats.add(7'000'000);  // beyond the last bucket
  s = stats.summary();
  CHECK(s.max_ns == 7'000'000);
  CHECK(s.p50_ns == 51'000);
}

TEST_CASE("early slots count as on time, and an empty window reports zeros") {
  LatenessStats stats;
  CHECK(stats.summary().count == 0);
  CHECK(stats.summary().p99_ns == 0);
  stats.add(-2000);
  CHECK(stats.summary().max_ns == 0);
  CHECK(stats.summary().p50_ns == 0);
}
