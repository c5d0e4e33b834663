// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include "robstride/core/schedule.hpp"
#include "robstride/core/settings.hpp"

namespace core = robstride::core;
using robstride::core::Schedule;

namespace {

std::vector<std::size_t> due_at(Schedule& s, std::int64_t now) {
  std::vector<std::size_t> out;
  s.take_due(now, [&out](std::size_t motor, std::int64_t) { out.push_back(motor); });
  return out;
}

}  // namespace

TEST_CASE("equal rates are spread evenly over the period") {
  const std::vector<double> rates{500, 500, 500, 500};
  Schedule s(rates, 1'000'000);
  CHECK(s.period_ns(0) == 2'000'000);
  CHECK(s.offset_ns(0) == 0);
  CHECK(s.offset_ns(1) == 500'000);
  CHECK(s.offset_ns(2) == 1'000'000);
  CHECK(s.offset_ns(3) == 1'500'000);
  CHECK(due_at(s, 1'000'000) == std::vector<std::size_t>{0});
  CHECK(due_at(s, 1'499'999).empty());
  CHECK(due_at(s, 1'500'000) == std::vector<std::size_t>{1});
  CHECK(s.next_due_ns() == 2'000'000);
}

TEST_CASE("over one second each motor is served exactly at its rate") {
  const std::vector<double> rates{1000, 500, 250, 100};
  Schedule s(rates, 0);
  std::vector<int> served(4, 0);
  for (std::int64_t t = 0; t < 1'000'000'000; t += 50'000) {
    s.take_due(t, [&served](std::size_t motor, std::int64_t lateness) {
      ++served[motor];
      CHECK(lateness < 50'000);
    });
  }
  CHECK(served == std::vector<int>{1000, 500, 250, 100});
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(s.overruns(i) == 0);
  }
}

TEST_CASE("a late thread serves each motor once, counts the missed slots, and stays on the grid") {
  const std::vector<double> rates{1000, 1000};
  Schedule s(rates, 0);
  due_at(s, 0);
  // 10.2 ms late: motor 1 (due at 0.5 ms) comes first, then motor 0 (due at 1 ms);
  // each missed the nine slots after that.
  const auto late = due_at(s, 10'200'000);
  CHECK(late == std::vector<std::size_t>{1, 0});
  CHECK(s.overruns(0) == 9);
  CHECK(s.overruns(1) == 9);
  CHECK(s.due_ns(0) == 11'000'000);
  CHECK(s.due_ns(1) == 10'500'000);
}

TEST_CASE("schedules begun at other times share one grid, each bus at its phase of the spacing") {
  const std::array<double, 2> rates{1000.0, 1000.0};  // spread: a slot every 500 µs
  core::Schedule first(rates, 0);
  core::Schedule second(rates, 0);
  REQUIRE(first.spacing_ns() == 500'000);
  first.start_on_grid(123'456'789, 0.0);
  second.start_on_grid(987'654'321, 0.5);
  CHECK(first.due_ns(0) >= 123'456'789);
  CHECK(first.due_ns(0) - 123'456'789 < 500'000);
  CHECK(first.due_ns(0) % 500'000 == 0);
  CHECK(second.due_ns(0) >= 987'654'321);
  CHECK(second.due_ns(0) % 500'000 == 250'000);
  CHECK(second.due_ns(1) - second.due_ns(0) == 500'000);
  std::array<core::BusSettings, 4> buses{};
  core::stagger_buses(buses);
  CHECK(buses[0].phase == 0.0);
  CHECK(buses[3].phase == 0.75);
}

TEST_CASE("a grouped schedule's spacing is its shortest period") {
  const std::array<core::SlotTiming, 3> timings{{{1000, 1000}, {500, 500}, {250, 250}}};
  const core::Schedule grouped(timings, 0, core::SchedulePlan::grouped);
  CHECK(grouped.spacing_ns() == 1'000'000);
}
