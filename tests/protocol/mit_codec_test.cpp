// SPDX-License-Identifier: Apache-2.0
// The MIT protocol (reference §A12): the manual's examples, every message both ways, the bytes that
// tell overlapping special commands apart, and frames that are not MIT-protocol ones.
#include <catch2/catch.hpp>

#include <bit>

#include "robstride/protocol/codec.hpp"
#include "robstride/protocol/mit.hpp"
#include "robstride/protocol/scaling.hpp"

using namespace robstride::protocol;
namespace mit = robstride::protocol::mit;

namespace {

CanFrame standard(std::uint32_t id, std::array<std::uint8_t, 8> data) {
  CanFrame f;
  f.id = id;
  f.extended = false;
  f.data = data;
  return f;
}

constexpr std::array<std::uint8_t, 8> special(std::uint8_t byte6, std::uint8_t byte7) {
  return {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, byte6, byte7};
}

CanFrame encoded(const mit::Message& m, Model model = Model::rs02) {
  const auto result = mit::encode(m, manual_ranges(model));
  REQUIRE(result.ok());
  return result.value();
}

template <typename T>
T request(const CanFrame& f, Model model = Model::rs02) {
  const auto result = mit::decode_request(f, manual_ranges(model));
  REQUIRE(result.ok());
  REQUIRE(std::holds_alternative<T>(result.value()));
  return std::get<T>(result.value());
}

template <typename T>
T reply(const CanFrame& f, mit::StatusLayout layout = mit::StatusLayout::flags_and_temperature12,
        Model model = Model::rs02) {
  const auto result = mit::decode_reply(f, manual_ranges(model), kCommonHostIds, layout);
  REQUIRE(result.ok());
  REQUIRE(std::holds_alternative<T>(result.value()));
  return std::get<T>(result.value());
}

float f32(std::uint32_t bits) { return std::bit_cast<float>(bits); }

}  // namespace

TEST_CASE("MIT protocol: the manual's special commands, from their bytes and to them") {
  CHECK(request<mit::Enable>(standard(0x005, special(0xFF, 0xFC))).motor_id == 5);
  CHECK(request<mit::Stop>(standard(0x005, special(0xFF, 0xFD))).motor_id == 5);
  CHECK(request<mit::SetZero>(standard(0x005, special(0xFF, 0xFE))).motor_id == 5);
  CHECK(request<mit::ClearFault>(standard(0x005, special(0xFF, 0xFB))).motor_id == 5);
  CHECK(request<mit::ReadFault>(standard(0x005, special(0x00, 0xFB))).selector == 0);
  CHECK(request<mit::SetRunMode>(standard(0x005, special(0x02, 0xFC))).mode == mit::RunMode::velocity);
  CHECK(request<mit::SetCanId>(standard(0x005, special(0x09, 0xFA))).new_id == 9);
  CHECK(request<mit::SetHostId>(standard(0x005, special(0xAA, 0x01))).host_id == 0xAA);
  CHECK(request<mit::Save>(standard(0x005, special(0xFF, 0xF8))).motor_id == 5);
  CHECK(request<mit::SetActiveReport>(standard(0x005, special(0x01, 0xF9))).enable);
  CHECK(encoded(mit::Enable{5}) == standard(0x005, special(0xFF, 0xFC)));
  CHECK(encoded(mit::SetRunMode{5, mit::RunMode::position}) == standard(0x005, special(0x01, 0xFC)));
  CHECK(encoded(mit::SetProtocol{5, Protocol::mit}) == standard(0x005, special(0x02, 0xFD)));
}

TEST_CASE("MIT protocol: byte 6 tells a stop from a protocol switch and an enable from a mode change") {
  // A stray `…00 FD` is the switch back to the private protocol, not a stop.
  CHECK(request<mit::SetProtocol>(standard(0x005, special(0x00, 0xFD))).protocol == Protocol::private_can);
  CHECK(request<mit::SetProtocol>(standard(0x005, special(0x01, 0xFD))).protocol == Protocol::canopen);
  CHECK(request<mit::SetRunMode>(standard(0x005, special(0x00, 0xFC))).mode == mit::RunMode::mit);
  for (const auto& [byte6, byte7] :
       {std::pair{0x03, 0xFC}, {0x03, 0xFD}, {0x00, 0xFE}, {0x00, 0xF8}, {0x02, 0xF9}, {0xFF, 0x42}}) {
    const auto result = mit::decode_request(
        standard(0x005, special(static_cast<std::uint8_t>(byte6), static_cast<std::uint8_t>(byte7))),
        manual_ranges(Model::rs02));
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().code == mit::ErrorCode::unknown_special);
    CHECK_THAT(mit::describe(result.error()), Catch::Contains("no MIT-protocol special command"));
  }
}

TEST_CASE("MIT protocol: the manual's position and velocity examples") {
  const auto position =
      request<mit::PositionCommand>(standard(0x105, {0x00, 0x00, 0xA0, 0x40, 0x00, 0x00, 0xA0, 0x40}));
  CHECK(position.motor_id == 5);
  CHECK(position.position == 5.0F);
  CHECK(position.speed == 5.0F);
  const auto velocity =
      request<mit::VelocityCommand>(standard(0x205, {0x00, 0x00, 0xA0, 0x40, 0x00, 0x00, 0x00, 0x40}));
  CHECK(velocity.velocity == 5.0F);
  CHECK(velocity.current_limit == 2.0F);
  CHECK(encoded(mit::PositionCommand{5, 5.0F, 5.0F}) ==
        standard(0x105, {0x00, 0x00, 0xA0, 0x40, 0x00, 0x00, 0xA0, 0x40}));
}

TEST_CASE("MIT protocol: command 3 packs 16/12/12/12/12 bits, all zero is the Mini-Cheetah zero frame") {
  CHECK(encoded(mit::Dynamic{5, 0, 0, 0, 0, 0}) == standard(0x005, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}));
  // Bytes 0–5 not all FF: command 3, however close to a special command it looks.
  const auto full = request<mit::Dynamic>(standard(0x005, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE, 0xFF, 0xFC}));
  CHECK(full.kp == Approx(500.0F));
  const auto r = manual_ranges(Model::rs03);
  const mit::Dynamic sent{7, 1.5F, -3.0F, 1200.0F, 20.0F, -25.0F};
  const auto frame = mit::encode(sent, r);
  REQUIRE(frame.ok());
  const auto back = mit::decode_request(frame.value(), r);
  REQUIRE(back.ok());
  const auto& got = std::get<mit::Dynamic>(back.value());
  CHECK(got.motor_id == 7);
  CHECK(got.position == Approx(1.5F).margin(scale_step(-r.position_max, r.position_max, 16)));
  CHECK(got.velocity == Approx(-3.0F).margin(scale_step(-r.velocity_max, r.velocity_max, 12)));
  CHECK(got.kp == Approx(1200.0F).margin(scale_step(0, r.kp_max, 12)));
  CHECK(got.kd == Approx(20.0F).margin(scale_step(0, r.kd_max, 12)));
  CHECK(got.torque == Approx(-25.0F).margin(scale_step(-r.torque_max, r.torque_max, 12)));
}

TEST_CASE("MIT protocol: command 3 clamps to the model's ranges and refuses NaN") {
  const auto r = manual_ranges(Model::rs00);
  const auto clamped =
      mit::decode_request(mit::encode(mit::Dynamic{1, 99.0F, -99.0F, 9e3F, -1.0F, 99.0F}, r).value(), r);
  const auto& got = std::get<mit::Dynamic>(clamped.value());
  CHECK(got.position == Approx(r.position_max));
  CHECK(got.velocity == Approx(-r.velocity_max));
  CHECK(got.kp == Approx(r.kp_max));
  CHECK(got.kd == 0.0F);
  CHECK(got.torque == Approx(r.torque_max));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const mit::Message& m :
       {mit::Message(mit::Dynamic{1, nan, 0, 0, 0, 0}), mit::Message(mit::PositionCommand{1, 0, nan}),
        mit::Message(mit::VelocityCommand{1, nan, 1})}) {
    const auto result = mit::encode(m, r);
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().code == mit::ErrorCode::non_finite_input);
  }
}

TEST_CASE("MIT protocol: a status reply in both documented layouts") {
  // Motor 5 from host 0xFD: at zero, running, no fault, 25.0 °C (Chinese manual's bytes 6–7).
  const CanFrame frame = standard(0x0FD, {0x05, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x80, 0xFA});
  const auto status = reply<mit::Status>(frame);
  CHECK(status.host_id == 0xFD);
  CHECK(status.motor_id == 5);
  CHECK(status.position == Approx(0).margin(1e-3));
  CHECK(status.velocity == Approx(0).margin(0.03));
  CHECK(status.torque == Approx(0).margin(0.01));
  CHECK(status.has_flags);
  CHECK(status.mode == MotorMode::run);
  CHECK_FALSE(status.fault);
  CHECK_FALSE(status.warning);
  CHECK(status.temperature == Approx(25.0F));
  CHECK(encoded(status) == frame);
  // English manual, vendor sample: bytes 6–7 are one 16-bit temperature × 10, no flags.
  const auto plain = reply<mit::Status>(standard(0x0FD, {0x05, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x01, 0x0E}),
                                        mit::StatusLayout::temperature16);
  CHECK_FALSE(plain.has_flags);
  CHECK(plain.temperature == Approx(27.0F));
  const auto flagged = reply<mit::Status>(standard(0x0FD, {0x05, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x30, 0x10}));
  CHECK(flagged.fault);
  CHECK(flagged.warning);
  CHECK(flagged.mode == MotorMode::reset);
  const auto undefined = mit::decode_reply(standard(0x0FD, {0x05, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0xC0, 0x10}),
                                           manual_ranges(Model::rs02), kCommonHostIds);
  REQUIRE_FALSE(undefined.ok());
  CHECK(undefined.error().code == mit::ErrorCode::bad_mode_state);
}

TEST_CASE("MIT protocol: fault, uid and parameter replies") {
  const auto fault = reply<mit::FaultStatus>(standard(0x0FD, {0x05, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
  CHECK(fault.motor_id == 5);
  CHECK(fault.faults == 0x04);  // bit 2: under-voltage
  const auto uid = reply<mit::UidReply>(standard(0x005, {1, 2, 3, 4, 5, 6, 7, 8}));
  CHECK(uid.motor_id == 5);
  CHECK(uid.uid == Uid{1, 2, 3, 4, 5, 6, 7, 8});
  CHECK(request<mit::ParamRead>(standard(0x305, {0x1E, 0x70, 0, 0, 0, 0, 0, 0})).index == 0x701E);
  const auto read = reply<mit::ParamReply>(standard(0x305, {0x1E, 0x70, 0, 0, 0x00, 0x00, 0xF0, 0x41}));
  CHECK(read.index == 0x701E);
  CHECK_FALSE(read.write_echo);
  CHECK(unpack_param_value(ParamType::f32, read.value) == 30.0);
  const auto bytes = pack_param_value(ParamType::f32, 4.5).value();
  const CanFrame write = encoded(mit::ParamWrite{5, 0x7017, bytes});
  CHECK(write.id == 0x405);
  CHECK(reply<mit::ParamReply>(write).write_echo);
  CHECK(f32(0x40900000) == 4.5F);
  CHECK(std::equal(bytes.begin(), bytes.end(), write.data.begin() + 4));
}

TEST_CASE("MIT protocol: every message encodes and decodes back to itself") {
  const auto r = manual_ranges(Model::rs04);
  const auto bytes = pack_param_value(ParamType::f32, -1.25).value();
  const std::vector<mit::Message> requests{mit::Enable{3},
                                           mit::Stop{3},
                                           mit::SetZero{3},
                                           mit::ClearFault{3},
                                           mit::ReadFault{3, 0},
                                           mit::SetRunMode{3, mit::RunMode::position},
                                           mit::SetCanId{3, 12},
                                           mit::SetProtocol{3, Protocol::private_can},
                                           mit::SetHostId{3, 0xFD},
                                           mit::PositionCommand{3, -2.5F, 1.0F},
                                           mit::VelocityCommand{3, 4.0F, 8.0F},
                                           mit::Save{3},
                                           mit::SetActiveReport{3, false},
                                           mit::ParamRead{3, 0x7005},
                                           mit::ParamWrite{3, 0x700A, bytes}};
  for (const auto& m : requests) {
    const auto frame = mit::encode(m, r);
    REQUIRE(frame.ok());
    CHECK_FALSE(frame.value().extended);
    const auto back = mit::decode_request(frame.value(), r);
    REQUIRE(back.ok());
    CHECK(back.value() == m);
  }
  const std::vector<mit::Message> replies{mit::UidReply{3, Uid{9, 8, 7, 6, 5, 4, 3, 2}},
                                          mit::FaultStatus{0xFD, 3, 0x80}, mit::ParamReply{3, 0x7005, bytes, false},
                                          mit::ParamReply{3, 0x7005, bytes, true}};
  for (const auto& m : replies) {
    const auto back = mit::decode_reply(mit::encode(m, r).value(), r, kCommonHostIds);
    REQUIRE(back.ok());
    CHECK(back.value() == m);
  }
}

TEST_CASE("MIT protocol: frames of the private protocol, RTR, short or of an unknown kind are refused, said why") {
  const auto r = manual_ranges(Model::rs02);
  CanFrame extended = standard(0x005, special(0xFF, 0xFC));
  extended.extended = true;
  CanFrame remote = standard(0x005, special(0xFF, 0xFC));
  remote.remote = true;
  CanFrame short_frame = standard(0x005, special(0xFF, 0xFC));
  short_frame.dlc = 7;
  const CanFrame kind5 = standard(0x505, special(0xFF, 0xFC));
  for (const auto& [frame, code] : {std::pair{extended, mit::ErrorCode::extended_id},
                                    {remote, mit::ErrorCode::remote_frame},
                                    {short_frame, mit::ErrorCode::wrong_dlc},
                                    {kind5, mit::ErrorCode::unknown_id_kind}}) {
    const auto as_request = mit::decode_request(frame, r);
    const auto as_reply = mit::decode_reply(frame, r, kCommonHostIds);
    REQUIRE_FALSE(as_request.ok());
    REQUIRE_FALSE(as_reply.ok());
    CHECK(as_request.error().code == code);
    CHECK(as_reply.error().code == code);
    CHECK_FALSE(mit::describe(as_request.error()).empty());
  }
  const auto nan_position = mit::decode_request(standard(0x105, {0x00, 0x00, 0xC0, 0x7F, 0, 0, 0, 0}), r);
  REQUIRE_FALSE(nan_position.ok());
  CHECK(nan_position.error().code == mit::ErrorCode::non_finite_input);
  const auto position_as_reply = mit::decode_reply(standard(0x105, {}), r, kCommonHostIds);
  REQUIRE_FALSE(position_as_reply.ok());
  CHECK(position_as_reply.error().code == mit::ErrorCode::not_a_reply);
  CHECK(mit::encode(mit::ReadFault{1, 0xFF}, r).error_or({}).code == mit::ErrorCode::bad_argument);
  CHECK(mit::encode(mit::SetRunMode{1, static_cast<mit::RunMode>(3)}, r).error_or({}).code ==
        mit::ErrorCode::bad_argument);
}
