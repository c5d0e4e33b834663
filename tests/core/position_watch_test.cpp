// SPDX-License-Identifier: Apache-2.0
// The position watch on its own: where a trusted position stands, when on_position_limit acts and
// when it may stop, and what is reported.
#include <catch2/catch.hpp>

#include <vector>

#include "robstride/core/position_watch.hpp"

using robstride::core::LimitSide;
using robstride::core::MotorLimits;
using robstride::core::PositionWatch;

namespace {

constexpr std::int64_t kMs = 1'000'000;

MotorLimits limits() {
  MotorLimits l;
  l.position_min = -1;
  l.position_max = 1;
  return l;
}

// Margin 0.2 rad, approach band 0.2 rad, 4 ms look-ahead.
PositionWatch watch() { return {0.2F, 0.2F, 0.004F}; }

}  // namespace

TEST_CASE("position watch: one trusted position, where it stands and what it asks for") {
  struct Row {
    const char* what;
    float position;
    float velocity;
    bool running;
    bool acting;
    LimitSide side;
    LimitSide approach;
    bool crossed;
    bool act;
    bool released;
  };
  const Row rows[] = {
      {"well inside", 0, 0, true, false, LimitSide::inside, LimitSide::inside, false, false, false},
      {"within the approach band", 0.9F, 0, true, false, LimitSide::inside, LimitSide::above, false, false, false},
      {"heading out fast enough to be in the band soon", 0.7F, 50, true, false, LimitSide::inside, LimitSide::above,
       false, false, false},
      {"heading in from near the limit", 0.7F, -50, true, false, LimitSide::inside, LimitSide::inside, false, false,
       false},
      {"just past, within the margin", 1.1F, 0, true, false, LimitSide::above, LimitSide::above, true, false, false},
      {"past the margin: act", 1.3F, 0, true, false, LimitSide::above, LimitSide::above, true, true, false},
      {"below, past the margin: act", -1.3F, 0, true, false, LimitSide::below, LimitSide::below, true, true, false},
      {"past the margin while already acting", 1.3F, 0, true, true, LimitSide::above, LimitSide::above, true, false,
       false},
      {"acting, back within half the margin: released", 1.05F, 0, true, true, LimitSide::above, LimitSide::above, true,
       false, true},
      {"acting, between half and the whole margin: still acting", 1.15F, 0, true, true, LimitSide::above,
       LimitSide::above, true, false, false},
      {"not running: seen, nothing acts", 1.3F, 0, false, false, LimitSide::above, LimitSide::above, false, false,
       false},
  };
  for (const Row& row : rows) {
    DYNAMIC_SECTION(row.what) {
      PositionWatch w = watch();
      const auto found = w.observe(limits(), row.position, row.velocity, 10 * kMs, row.running, row.acting);
      CHECK(w.side() == row.side);
      CHECK(w.approach() == row.approach);
      CHECK(found.crossed == row.crossed);
      CHECK(found.act == row.act);
      CHECK(found.released == row.released);
      if (row.act) {
        CHECK(found.limit == (row.position > 0 ? 1.0F : -1.0F));
      }
    }
  }
}

TEST_CASE("position watch: crossings are counted each time, reported at most once a second") {
  PositionWatch w = watch();
  std::vector<bool> reported;
  for (int i = 0; i < 5; ++i) {
    const std::int64_t t = std::int64_t{i} * 300 * kMs;
    const auto in = w.observe(limits(), 0.5F, 0, t, true, false);
    CHECK_FALSE(in.crossed);
    const auto out = w.observe(limits(), 1.1F, 0, t + kMs, true, false);
    CHECK(out.crossed);
    reported.push_back(out.report);
  }
  CHECK(reported == std::vector<bool>{true, false, false, false, true});  // crossings at 1, 301, 601, 901, 1201 ms
}

TEST_CASE("position watch: the pull ramps from the crossing, or from an enable past a limit") {
  PositionWatch w = watch();
  w.observe(limits(), 0.5F, 0, 0, true, false);
  w.observe(limits(), 1.1F, 0, 7 * kMs, true, false);
  CHECK(w.past_since_ns() == 7 * kMs);
  w.observe(limits(), 1.2F, 0, 9 * kMs, true, false);
  CHECK(w.past_since_ns() == 7 * kMs);  // still past: the ramp goes on
  w.restart_pull(20 * kMs);
  CHECK(w.past_since_ns() == 20 * kMs);
  w.observe(limits(), 1.2F, 0, 22 * kMs, false, false);
  CHECK(w.past_since_ns() == 20 * kMs);
}
