// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/protocol/identifier.hpp"

using namespace robstride::protocol;

TEST_CASE("request ids put the host in bits 15..8 and the motor in 7..0") {
  CHECK(request_id(CommType::param_write, 0, 0xFD, 0x01) == 0x1200FD01);
  CHECK(request_id(CommType::param_read, 0, 0xFD, 0x7F) == 0x1100FD7F);
  CHECK(request_id(CommType::set_can_id, 0x0B, 0xFD, 0x01) == 0x070BFD01);
}

TEST_CASE("reply ids swap host and motor") {
  CHECK(reply_id(CommType::param_read, 0, 0x7F, 0xFD) == 0x11007FFD);
  CHECK(reply_id(CommType::get_device_id, 0, 0x7F, kDeviceIdReplyMarker) == 0x00007FFE);
  CHECK(reply_id(CommType::param_read, 0x01, 0x15, 0xFD) == 0x110115FD);
}

TEST_CASE("unpack_id splits the 29-bit identifier and ignores bits above 28") {
  const FrameId id = unpack_id(0x020015FD);
  CHECK(id.type == 2);
  CHECK(id.bits23_16() == 0x00);
  CHECK(id.bits15_8() == 0x15);
  CHECK(id.low8 == 0xFD);
  CHECK(unpack_id(0xE2AB15FD).type == 2);
  CHECK(pack_id(unpack_id(0x1FABCDEF)) == 0x1FABCDEF);
}

TEST_CASE("only documented communication types are recognised") {
  for (int value = 0; value < 32; ++value) {
    const bool documented =
        value <= 4 || value == 6 || value == 7 || value == 17 || value == 18 || (value >= 21 && value <= 25);
    CHECK(comm_type_from_int(static_cast<std::uint8_t>(value)).has_value() == documented);
  }
}
