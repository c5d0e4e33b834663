// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "robstride/can/frame_bits.hpp"

using namespace robstride::can;
using robstride::protocol::CanFrame;

TEST_CASE("a standard frame of zeros: 47 field bits plus 6 stuff bits") {
  // SOF, id, RTR, IDE, r0, DLC and the CRC of all-zero bits (0) are 34
  // dominant bits in a row: a stuff bit after every 5, 6 in all; then CRC
  // delimiter, ACK slot and delimiter, EOF and intermission add 13.
  CanFrame f;
  f.extended = false;
  f.id = 0;
  f.dlc = 0;
  CHECK(frame_bits(f) == 53);
}

TEST_CASE("extended 8-byte frames lie between the unstuffed length and the worst case") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> id(0, 0x1FFFFFFF);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 5000; ++i) {
    CanFrame f;
    f.id = id(rng);
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    const unsigned bits = frame_bits(f);
    CHECK(bits >= 131);
    CHECK(bits <= kWorstCaseExtendedFrameBits);
  }
}

TEST_CASE("standard 8-byte frames lie between the unstuffed length and their worst case") {
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::uint32_t> id(0, 0x7FF);
  std::uniform_int_distribution<int> byte(0, 255);
  unsigned most = 0;
  for (int i = 0; i < 5000; ++i) {
    CanFrame f;
    f.id = id(rng);
    f.extended = false;
    for (auto& b : f.data) {
      b = static_cast<std::uint8_t>(byte(rng));
    }
    most = std::max(most, frame_bits(f));
    CHECK(frame_bits(f) >= 111);
  }
  CHECK(most <= kWorstCaseStandardFrameBits);
  CanFrame zeros;  // all-dominant: a stuff bit after every four bits past the first five
  zeros.extended = false;
  CHECK(frame_bits(zeros) <= kWorstCaseStandardFrameBits);
  CHECK(frame_bits(zeros) > 125);
}

TEST_CASE("alternating bits need no stuffing") {
  // Extended id 0x0AAAAAAA with data 0x55…: runs stay short except where
  // fixed fields line up; the count must be the unstuffed 131 plus only a few.
  CanFrame f;
  f.id = 0x0AAAAAAA;
  f.data.fill(0x55);
  CHECK(frame_bits(f) < 140);
}

TEST_CASE("duration is bits over bitrate") {
  CanFrame f;
  f.extended = false;
  f.id = 0;
  f.dlc = 0;
  CHECK(frame_duration_ns(f, 1'000'000) == 53'000);
  CHECK(frame_duration_ns(f, 500'000) == 106'000);
}
