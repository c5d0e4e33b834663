// SPDX-License-Identifier: Apache-2.0
#include "robstride/core/reply_gather.hpp"

#include <catch2/catch.hpp>

using robstride::core::ReplyGather;

TEST_CASE("reply gather: no deadline for one member, or before a round trip is learned") {
  ReplyGather gather;
  CHECK(gather.deadline_ns(8, 1'000) == 0);
  gather.completed(1, 500'000, true);
  CHECK(gather.deadline_ns(1, 1'000) == 0);
  gather.completed(8, 2'200'000, true);
  CHECK(gather.deadline_ns(8, 1'000) == 1'000 + 2'200'000);
  CHECK(gather.deadline_ns(4, 1'000) == 0);  // each cycle size learns its own
}

TEST_CASE("reply gather: a cycle complete at its deadline tries earlier, by steps that double") {
  ReplyGather gather;
  gather.completed(2, 512'000, true);
  gather.completed(2, 512'000, false);  // 1/256 earlier
  CHECK(gather.deadline_ns(2, 0) == 510'000);
  gather.completed(2, 510'000, false);  // 1/128
  CHECK(gather.deadline_ns(2, 0) == 510'000 - 3'984);
  for (int i = 0; i < 20; ++i) {
    const std::int64_t before = gather.deadline_ns(2, 0);
    gather.completed(2, before, false);
    CHECK(gather.deadline_ns(2, 0) >= before - before / 8);  // never more than 1/8 at once
    CHECK(gather.deadline_ns(2, 0) < before);
  }
}

TEST_CASE("reply gather: a cycle still waiting at its deadline sets it to its whole round trip") {
  ReplyGather gather;
  gather.completed(8, 2'000'000, true);
  gather.completed(8, 2'000'000, false);
  gather.completed(8, 2'100'000, true);
  CHECK(gather.deadline_ns(8, 0) == 2'100'000);
  gather.completed(8, 1'500'000, false);  // done before its deadline (a step for something else)
  CHECK(gather.deadline_ns(8, 0) < 1'500'000);
}
