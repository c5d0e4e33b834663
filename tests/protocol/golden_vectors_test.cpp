// SPDX-License-Identifier: Apache-2.0
// Worked examples from the manuals and hardware captures (reference §A10).
#include <catch2/catch.hpp>

#include "robstride/protocol/codec.hpp"

using namespace robstride::protocol;

namespace {

CanFrame frame(std::uint32_t id, std::array<std::uint8_t, 8> data) {
  CanFrame f;
  f.id = id;
  f.data = data;
  return f;
}

CanFrame encoded(const Message& m, Model model = Model::rs00) {
  const auto result = encode(m, manual_ranges(model));
  REQUIRE(result.ok());
  return result.value();
}

template <typename T>
T decoded_reply(const CanFrame& f, Model model = Model::rs00) {
  const auto result = decode_reply(f, model_spec(model));
  REQUIRE(result.ok());
  REQUIRE(std::holds_alternative<T>(result.value()));
  return std::get<T>(result.value());
}

}  // namespace

TEST_CASE("write run_mode = 1 to motor 1 from host 0xFD") {
  const auto bytes = pack_param_value(ParamType::u8, 1).value();
  CHECK(encoded(ParamWrite{0xFD, 1, 0x7005, bytes}) == frame(0x1200FD01, {0x05, 0x70, 0, 0, 0x01, 0, 0, 0}));
}

TEST_CASE("write run_mode = 1 to motor 2 from host 0xAA") {
  const auto bytes = pack_param_value(ParamType::u8, 1).value();
  CHECK(encoded(ParamWrite{0xAA, 2, 0x7005, bytes}) == frame(0x1200AA02, {0x05, 0x70, 0, 0, 0x01, 0, 0, 0}));
}

TEST_CASE("read loc_kp from motor 0x7F and its reply of 30.0") {
  CHECK(encoded(ParamRead{0xFD, 0x7F, 0x701E}) == frame(0x1100FD7F, {0x1E, 0x70, 0, 0, 0, 0, 0, 0}));
  const auto reply = decoded_reply<ParamReadReply>(frame(0x11007FFD, {0x1E, 0x70, 0, 0, 0, 0, 0xF0, 0x41}));
  CHECK(reply.motor_id == 0x7F);
  CHECK(reply.host_id == 0xFD);
  CHECK(reply.index == 0x701E);
  CHECK(reply.ok());
  CHECK(unpack_param_value(ParamType::f32, reply.value) == 30.0);
}

TEST_CASE("MotorStudio stop to motor 10") { CHECK(encoded(Stop{0xFD, 10}) == frame(0x0400FD0A, {})); }

TEST_CASE("status reply from an RS03, motor 10, reset mode, no fault") {
  const auto fb =
      decoded_reply<Feedback>(frame(0x02000AFD, {0xA6, 0xD4, 0x80, 0x8C, 0x7F, 0xFF, 0x01, 0x40}), Model::rs03);
  CHECK(fb.motor_id == 10);
  CHECK(fb.host_id == 0xFD);
  CHECK(fb.mode == MotorMode::reset);
  CHECK(fb.faults == 0);
  CHECK(fb.position == Approx(3.81).margin(0.01));
  CHECK(fb.velocity == Approx(0.086).margin(0.005));
  CHECK(fb.torque == Approx(0.0).margin(0.002));
  CHECK(fb.temperature == Approx(32.0));
  CHECK_FALSE(fb.active_report);
}

TEST_CASE("version reply from an RS03, motor 21, firmware 0.3.1.41") {
  const auto v = decoded_reply<VersionReply>(frame(0x020015FD, {0x00, 0xC4, 0x56, 0x00, 0x03, 0x01, 0x29, 0x07}));
  CHECK(v.motor_id == 21);
  CHECK(v.version == FirmwareVersion{{0, 3, 1, 41}});
  CHECK(encoded(VersionQuery{0xFD, 21}) == frame(0x0400FD15, {0x00, 0xC4, 0, 0, 0, 0, 0, 0}));
}

TEST_CASE("failed read of index 0x1003 from motor 0x15") {
  const auto reply = decoded_reply<ParamReadReply>(frame(0x110115FD, {0x03, 0x10, 0, 0, 0, 0, 0, 0}), Model::rs03);
  CHECK(reply.motor_id == 0x15);
  CHECK_FALSE(reply.ok());
  CHECK(reply.status == 0x01);
}

TEST_CASE("set id 1 to 11 from host 0xFD") { CHECK(encoded(SetCanId{0xFD, 1, 11, {}}).id == 0x070BFD01); }

TEST_CASE("device id reply from motor 0x7F goes to 0xFE with the uid") {
  const Uid uid{1, 2, 3, 4, 5, 6, 7, 8};
  const CanFrame f = encoded(DeviceIdReply{0x7F, uid});
  CHECK(f.id == 0x00007FFE);
  CHECK(decoded_reply<DeviceIdReply>(f).uid == uid);
}

TEST_CASE("a zero torque in a type-1 id is 0x7FFF in bits 23..8") {
  const CanFrame f = encoded(MitCommand{1, 0, 0, 0, 0, 0});
  CHECK(f.id == 0x017FFF01);
  CHECK(f.data == std::array<std::uint8_t, 8>{0x7F, 0xFF, 0x7F, 0xFF, 0, 0, 0, 0});
}

TEST_CASE("save, active report and protocol frames use their fixed payloads") {
  CHECK(encoded(Save{0xFD, 1}) == frame(0x1600FD01, {1, 2, 3, 4, 5, 6, 7, 8}));
  CHECK(encoded(SetActiveReport{0xFD, 1, true}) == frame(0x1800FD01, {1, 2, 3, 4, 5, 6, 1, 8}));
  CHECK(encoded(SetBaud{0xFD, 1, Baud::b500k, false}) == frame(0x1700FD01, {1, 2, 3, 4, 5, 6, 2, 8}));
  CHECK(encoded(SetProtocol{0xFD, 1, Protocol::mit}) == frame(0x1900FD01, {1, 2, 3, 4, 5, 6, 2, 8}));
  CHECK(encoded(SetBaud{0xFD, 1, Baud::b250k, true}, Model::cybergear) == frame(0x1600FD01, {3, 0, 0, 0, 0, 0, 0, 0}));
  CHECK(encoded(ClearFault{0xFD, 1}) == frame(0x0400FD01, {1, 0, 0, 0, 0, 0, 0, 0}));
  CHECK(encoded(SetZero{0xFD, 1}) == frame(0x0600FD01, {1, 0, 0, 0, 0, 0, 0, 0}));
  CHECK(encoded(Enable{0xFD, 1}) == frame(0x0300FD01, {}));
  CHECK(encoded(GetDeviceId{0xFD, 1}) == frame(0x0000FD01, {}));
}
