// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cstdint>
#include <thread>

#include "robstride/rt/triple_buffer.hpp"

using robstride::rt::TripleBuffer;

namespace {

// Shaped like a setpoint: a few numbers and the sequence that says which one it is.
struct Sample {
  float position = 0;
  float velocity = 0;
  std::uint64_t sequence = 0;
};

}  // namespace

TEST_CASE("the reader sees nothing until a value is published, then the newest") {
  TripleBuffer<Sample> box;
  CHECK_FALSE(box.update());
  Sample s;
  s.sequence = 1;
  box.write(s);
  s.sequence = 2;
  box.write(s);
  REQUIRE(box.update());
  CHECK(box.read_slot().sequence == 2);
  CHECK_FALSE(box.update());
  CHECK(box.read_slot().sequence == 2);
}

TEST_CASE("across threads every value read is whole and sequences never go back") {
  struct Pair {
    std::uint64_t a;
    std::uint64_t b;  // always equal to a when whole
  };
  TripleBuffer<Pair> box;
  constexpr std::uint64_t kWrites = 200000;
  std::thread writer([&box] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      box.write(Pair{i, i});
    }
  });
  std::uint64_t last = 0;
  bool whole = true;
  bool monotonic = true;
  while (last < kWrites) {
    if (box.update()) {
      const Pair p = box.read_slot();
      whole = whole && p.a == p.b;
      monotonic = monotonic && p.a > last;
      last = p.a;
    }
  }
  writer.join();
  CHECK(whole);
  CHECK(monotonic);
  CHECK(last == kWrites);
}
