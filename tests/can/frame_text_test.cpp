// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/can/frame_text.hpp"

using robstride::can::format_cansend;
using robstride::can::parse_frame_text;
using robstride::protocol::CanFrame;

namespace {

const std::array<std::uint8_t, 8> kStatus{0xA6, 0xD4, 0x80, 0x8C, 0x7F, 0xFF, 0x01, 0x40};

std::string error_of(std::string_view line) {
  const auto r = parse_frame_text(line);
  REQUIRE_FALSE(r.ok());
  return r.error();
}

}  // namespace

TEST_CASE("candump default form") {
  const auto r = parse_frame_text("  can0  02000AFD   [8]  A6 D4 80 8C 7F FF 01 40");
  REQUIRE(r.ok());
  CHECK(r->interface == "can0");
  CHECK(r->frame.id == 0x02000AFD);
  CHECK(r->frame.extended);
  CHECK(r->frame.dlc == 8);
  CHECK(r->frame.data == kStatus);
  CHECK_FALSE(r->timestamp.has_value());
}

TEST_CASE("candump default form with a timestamp, -x direction flags and -a ascii") {
  const auto r =
      parse_frame_text(" (1700000000.250000)  vcan0  RX - -  02000AFD   [8]  A6 D4 80 8C 7F FF 01 40   '....'");
  REQUIRE(r.ok());
  CHECK(r->interface == "vcan0");
  CHECK(*r->timestamp == Approx(1700000000.25));
  CHECK(r->frame.data == kStatus);
}

TEST_CASE("candump log form") {
  const auto r = parse_frame_text("(1700000000.000000) can0 02000AFD#A6D4808C7FFF0140");
  REQUIRE(r.ok());
  CHECK(r->interface == "can0");
  CHECK(*r->timestamp == Approx(1700000000.0));
  CHECK(r->frame.data == kStatus);
}

TEST_CASE("cansend form, standard ids, dots and remote frames") {
  auto r = parse_frame_text("02000AFD#A6D4808C7FFF0140");
  REQUIRE(r.ok());
  CHECK(r->interface.empty());
  CHECK(r->frame.data == kStatus);

  r = parse_frame_text("123#11.22.33");
  REQUIRE(r.ok());
  CHECK_FALSE(r->frame.extended);
  CHECK(r->frame.id == 0x123);
  CHECK(r->frame.dlc == 3);

  r = parse_frame_text("1FFFFFFF#R");
  REQUIRE(r.ok());
  CHECK(r->frame.remote);

  r = parse_frame_text("00000001#");
  REQUIRE(r.ok());
  CHECK(r->frame.dlc == 0);
}

TEST_CASE("short frames keep their DLC so the decoder can refuse them") {
  const auto r = parse_frame_text("  can0  0600FD01   [1]  01");
  REQUIRE(r.ok());
  CHECK(r->frame.dlc == 1);
}

TEST_CASE("error frames are flagged") {
  const auto r = parse_frame_text("(1.0) can0 20000004#0000000000000000");
  REQUIRE(r.ok());
  CHECK(r->error_frame);
  CHECK(r->frame.id == 0x4);
}

TEST_CASE("malformed lines say what is wrong") {
  CHECK(error_of("") == "empty line");
  CHECK(error_of("02000AF#00").find("3 hex digits") != std::string::npos);
  CHECK(error_of("800#00").find("above 7FF") != std::string::npos);
  CHECK(error_of("02000AFD#A6D4808C7FFF014011").find("at most 8 bytes") != std::string::npos);
  CHECK(error_of("02000AFD#A6D4808C7FFF014").find("two hex digits") != std::string::npos);
  CHECK(error_of("02000AFD##1A6").find("CAN FD") != std::string::npos);
  CHECK(error_of("  can0  02000AFD   [8]  A6 D4").find("only 2 data bytes") != std::string::npos);
  CHECK(error_of("  can0  02000AFD   [9]  A6").find("0 to 8") != std::string::npos);
  CHECK(error_of("  can0  02000AFD   [2]  A6 D4 99").find("unexpected '99'") != std::string::npos);
  CHECK(error_of("(abc) can0 02000AFD#00").find("timestamp") != std::string::npos);
  CHECK(error_of("hello").find("not a CAN frame") != std::string::npos);
}

TEST_CASE("format_cansend writes what parse_frame_text reads") {
  CanFrame f;
  f.id = 0x02000AFD;
  f.data = kStatus;
  CHECK(format_cansend(f) == "02000AFD#A6D4808C7FFF0140");
  CHECK(parse_frame_text(format_cansend(f))->frame == f);
  CanFrame standard;
  standard.id = 0x7F;
  standard.extended = false;
  standard.dlc = 2;
  standard.data[0] = 0xAB;
  CHECK(format_cansend(standard) == "07F#AB00");
}
