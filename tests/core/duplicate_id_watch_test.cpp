// SPDX-License-Identifier: Apache-2.0
// The duplicate-id watch on its own: windows of requests, and the surplus of answers they tolerate.
#include <catch2/catch.hpp>

#include "robstride/core/duplicate_id_watch.hpp"

using robstride::core::DuplicateIdWatch;

TEST_CASE("duplicate-id watch: a window with more answers than requests plus the slack is reported") {
  struct Row {
    const char* what;
    std::uint32_t answers_per_window;
    bool reported;
  };
  const Row rows[] = {
      {"one answer per request", DuplicateIdWatch::kWindow, false},
      {"silence", 0, false},
      {"retransmissions within the slack", DuplicateIdWatch::kWindow + DuplicateIdWatch::kSlack, false},
      {"one more than the slack", DuplicateIdWatch::kWindow + DuplicateIdWatch::kSlack + 1, true},
      {"a second device answering every request", 2 * DuplicateIdWatch::kWindow, true},
  };
  for (const Row& row : rows) {
    DYNAMIC_SECTION(row.what) {
      DuplicateIdWatch watch;
      for (int window = 0; window < 3; ++window) {
        CAPTURE(window);
        for (std::uint32_t a = 0; a < row.answers_per_window; ++a) {
          watch.on_answer();
        }
        for (std::uint32_t r = 1; r < DuplicateIdWatch::kWindow; ++r) {
          REQUIRE_FALSE(watch.on_request());  // only the end of a window speaks
        }
        const auto surplus = watch.on_request();
        CHECK(surplus.has_value() == row.reported);
        if (surplus) {
          CHECK(surplus->answers == row.answers_per_window);
          CHECK(surplus->requests == DuplicateIdWatch::kWindow);
        }
      }
    }
  }
}
