// SPDX-License-Identifier: Apache-2.0
// The per-writer sequence table: bounded, forgetting, and never a lock-out.
#include <catch2/catch.hpp>

#include <vector>

#include "robstride/dds/writer_sequences.hpp"

using robstride::dds::WriterSequences;

TEST_CASE("a sequence that goes back is a restart of that writer only") {
  WriterSequences table;
  CHECK_FALSE(table.note(1, 10, 0).restarted);
  CHECK_FALSE(table.note(2, 5, 0).restarted);
  CHECK_FALSE(table.note(1, 11, 1).restarted);
  const auto back = table.note(1, 3, 2);
  CHECK(back.restarted);
  CHECK(back.previous == 11);
  CHECK_FALSE(table.note(1, 4, 3).restarted);  // counting on from the restart
  CHECK_FALSE(table.note(2, 6, 3).restarted);  // the other writer was never affected
  CHECK_FALSE(table.note(2, 6, 4).restarted);  // a repeat is not a restart
}

TEST_CASE("the table is bounded: the writer seen longest ago makes room") {
  WriterSequences table(4);
  for (std::uint64_t writer = 1; writer <= 100; ++writer) {
    table.note(writer, 1'000'000, static_cast<std::int64_t>(writer));
  }
  CHECK(table.size() == 4);
  // Writer 1 was evicted long ago: a low sequence from it is new, not a restart.
  CHECK_FALSE(table.note(1, 1, 200).restarted);
  CHECK(table.size() == 4);
}

TEST_CASE("writers no longer matched are forgotten") {
  WriterSequences table;
  table.note(1, 10, 0);
  table.note(2, 10, 0);
  table.note(3, 10, 0);
  const std::vector<std::uint64_t> present{2};
  table.keep_only(present);
  CHECK(table.size() == 1);
  CHECK(table.note(2, 1, 1).restarted);
  CHECK_FALSE(table.note(1, 1, 1).restarted);
}
