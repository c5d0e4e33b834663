// SPDX-License-Identifier: Apache-2.0
// A client that never reads its warnings keeps at most a fixed number of them.
#include <catch2/catch.hpp>

#include <string>

#include "robstride/client/warning_log.hpp"

using robstride::client::WarningLog;

TEST_CASE("the warning log keeps what fits, in order, and counts the rest in one line") {
  WarningLog log(3);
  for (int i = 0; i < 10; ++i) {
    log.add("stranger " + std::to_string(i));
  }
  const auto taken = log.take();
  REQUIRE(taken.size() == 4);
  CHECK(taken[0] == "stranger 0");
  CHECK(taken[2] == "stranger 2");
  CHECK_THAT(taken[3], Catch::StartsWith("7 more warning(s) dropped") && Catch::Contains("only 3 are kept"));
  CHECK(log.take().empty());
}

TEST_CASE("after a take the log has room again") {
  WarningLog log(2);
  log.add("a");
  log.add("b");
  log.add("c");
  CHECK(log.take().size() == 3);
  log.add("d");
  const auto taken = log.take();
  REQUIRE(taken.size() == 1);
  CHECK(taken[0] == "d");
}
