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

TEST_CASE("lateness beyond 5 ms keeps its percentiles within 1.6 %, not capped at the fine buckets' end") {
  LatenessStats stats;
  for (int i = 0; i < 98; ++i) {
    stats.add(10'000'000);  // a host stalled by 10 ms
  }
  stats.add(300'000'000);
  stats.add(2'000'000'000);
  const auto s = stats.summary();
  CHECK(s.p50_ns >= 10'000'000);
  CHECK(s.p50_ns <= 10'160'000);
  CHECK(s.p99_ns >= 300'000'000);
  CHECK(s.p99_ns <= 304'800'000);
  CHECK(s.max_ns == 2'000'000'000);
  CHECK(s.avg_ns == (98LL * 10'000'000 + 300'000'000 + 2'000'000'000) / 100);
}

TEST_CASE("a lateness of days keeps an exact max") {
  LatenessStats stats;
  constexpr std::int64_t kTwoDaysNs = 2LL * 86'400 * 1'000'000'000;
  stats.add(kTwoDaysNs);
  CHECK(stats.summary().max_ns == kTwoDaysNs);
  CHECK(stats.summary().p99_ns == kTwoDaysNs);
}
